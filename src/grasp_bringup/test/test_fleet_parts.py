"""The pure parts of a fleet: how a cell's monitor finds its nodes, and how the learn job
deals the presentations out to the cells."""

from grasp_bringup.cell_monitor import present, watched
from grasp_bringup.learn_job import fleet_plans

FLEET = {'/cell_0/sim', '/cell_0/grasp_supervisor', '/cell_1/sim', '/orientation_learner'}


def test_a_cell_finds_its_own_nodes_and_the_shared_ones_not_another_cells():
    assert present('sim', FLEET, '/cell_0')
    assert present('orientation_learner', FLEET, '/cell_1')  # in the root, above it
    assert not present('grasp_supervisor', FLEET, '/cell_1')  # only cell_0 has one
    assert present('/cell_1/sim', FLEET, '/cell_0') and not present('/sim', FLEET, '/cell_0')
    assert present('sim', {'/sim'}, '') and not present('sim', {'/robot/sim'}, '')


def test_a_cell_answers_for_its_own_and_the_shared_nodes_only():
    assert watched('/cell_0/sim', '/cell_0') and watched('/orientation_learner', '/cell_0')
    assert not watched('/cell_1/sim', '/cell_0')
    assert not watched('/cell_01/sim', '/cell_0')  # a prefix of the name is not the namespace
    assert watched('/robot/sim', '') and watched('/sim', '')  # a lone cell: everything


def test_each_object_stays_with_one_cell_its_presentations_in_order():
    plans = fleet_plans(['a', 'b', 'c'], 2, 2)
    assert plans == [[(1, 'a'), (1, 'c'), (2, 'a'), (2, 'c')], [(1, 'b'), (2, 'b')]]
    assert fleet_plans(['a', 'b'], 1, 1) == [[(1, 'a'), (1, 'b')]]
