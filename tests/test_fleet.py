"""A fleet of cells learning into one knowledge (issue 18): the fleet description expands
into cells in namespaces of their own around one set of knowledge nodes, and two cells
learning at once both learn the shared learners, each with its own trail."""

import os
import threading

import pytest

from grasp_bringup import cell_description, fleet
from grasp_bringup.testing import ROOT, call_idempotent, leave_graph, spin_until

CELL = os.path.join(ROOT, 'src', 'grasp_bringup', 'config', 'cell.yaml')
FLEET = os.path.join(ROOT, 'src', 'grasp_bringup', 'config', 'fleet.yaml')


def test_a_fleet_is_its_knowledge_once_and_every_other_node_once_per_cell():
    description = fleet.load(FLEET, cells=3)
    cell = cell_description.load(CELL)
    shared = [n for n in description.nodes if n.namespace == '/']
    assert sorted(n.name for n in shared) == sorted(fleet.KNOWLEDGE_SERVICES)
    others = [n.name for n in cell.nodes if n.name not in fleet.KNOWLEDGE_SERVICES]
    for k in range(3):
        mine = [n for n in description.nodes if n.namespace == f'/cell_{k}']
        assert [n.name for n in mine] == others
        for node in mine:
            arguments = node.ros_arguments(description.namespace)
            assert f'__ns:=/cell_{k}' in arguments
            assert f'/clock:=/cell_{k}/clock' in arguments  # each cell's simulator its own
            assert 'orientation_learner/learn:=/orientation_learner/learn' in arguments
    assert all('__ns:=' not in ' '.join(n.ros_arguments('')) for n in shared)
    assert len({n.label for n in description.nodes}) == len(description.nodes)


def test_a_fleet_splits_into_the_parts_each_machine_runs():
    description = fleet.load(FLEET, cells=2)
    parts = {name: fleet.part(description, name) for name in ('knowledge', 'cell_0', 'cell_1')}
    assert sorted(n.name for n in parts['knowledge'].nodes) == sorted(fleet.KNOWLEDGE_SERVICES)
    assert all(n.namespace == '/cell_1' for n in parts['cell_1'].nodes)
    # every node of the fleet in exactly one part
    labels = sorted(n.label for p in parts.values() for n in p.nodes)
    assert labels == sorted(n.label for n in description.nodes)
    with pytest.raises(cell_description.CellDescriptionError, match="no part 'cell_2'.*cell_1"):
        fleet.part(description, 'cell_2')


@pytest.mark.parametrize(
    'cells, knowledge, message',
    [
        (0, None, "'cells' must be a whole number"),
        (2, ['sim'], 'are not among'),
        (True, None, "'cells' must be a whole number"),
    ],
)
def test_a_bad_fleet_is_a_clear_error(cells, knowledge, message):
    cell = cell_description.load(CELL)
    with pytest.raises(cell_description.CellDescriptionError, match=message):
        fleet.expand(cell, cells, knowledge or tuple(fleet.KNOWLEDGE_SERVICES))


def test_a_bad_fleet_file_is_a_clear_error(tmp_path):
    path = tmp_path / 'fleet.yaml'
    path.write_text('cells: 2\nrobots: 3\n')
    with pytest.raises(cell_description.CellDescriptionError, match='unknown keys'):
        fleet.load(str(path))


@pytest.fixture(scope='module')
def knowledge_store(tmp_path_factory):
    """The fleet's store: PostgreSQL where it is here (the backend of a fleet across
    machines; .ci/run requires it), else a SQLite file."""
    from grasp_common.postgres_server import PostgresUnavailable, TemporaryPostgres

    try:
        server = TemporaryPostgres().start()
    except PostgresUnavailable:
        if os.environ.get('CELL_REQUIRE_POSTGRES') == '1':
            raise
        yield str(tmp_path_factory.mktemp('fleet') / 'cell.db')
        return
    yield server.create_database('fleet')
    server.stop()


@pytest.mark.slow
def test_two_cells_learn_into_one_knowledge_at_once(ros_node, knowledge_store):
    from rclpy.action import ActionClient

    from grasp_bringup import runner
    from grasp_common.store import Store
    from grasp_msgs.action import LearnGrasp
    from grasp_msgs.srv import SpawnObject

    description = fleet.load(FLEET, cells=2)
    cell = runner.Cell(description, env=dict(os.environ, CELL_STORE=knowledge_store))
    thread = threading.Thread(target=cell.run, daemon=True)
    thread.start()
    objects = {'/cell_0': 'ledge_3', '/cell_1': 'ledge_5'}
    try:
        results = {}
        for namespace, name in objects.items():
            spawn = ros_node.create_client(SpawnObject, f'{namespace}/sim/spawn_object')
            spawned = call_idempotent(
                ros_node, spawn, SpawnObject.Request(name=name, random_pose=True), attempts=12
            )
            assert spawned.success, spawned.message
        for namespace, name in objects.items():  # both goals run at the same time
            client = ActionClient(ros_node, LearnGrasp, f'{namespace}/learn_grasp')
            assert client.wait_for_server(timeout_sec=60.0)
            goal = LearnGrasp.Goal(object_name=name, strategy='zhang', steps_max=2)
            sent = client.send_goal_async(goal)
            assert spin_until(ros_node, sent.done, 30.0) and sent.result().accepted
            results[namespace] = sent.result().get_result_async()
        assert spin_until(ros_node, lambda: all(r.done() for r in results.values()), 400.0)
        for namespace, result in results.items():
            answer = result.result().result
            assert answer.trials >= 1 and answer.best_trial >= 1, (namespace, answer.message)
        # the shared nodes, and only they, serve the knowledge services
        services = {name for name, _ in ros_node.get_service_names_and_types()}
        for node, offered in fleet.KNOWLEDGE_SERVICES.items():
            assert {f'/{node}/{s}' for s in offered} <= services
            assert not any(s.startswith(f'/cell_0/{node}/') for s in services)
        assert all(c.process.poll() is None for c in cell.children)
    finally:
        leave_graph(ros_node)  # before the fleet's nodes leave (testing.leave_graph)
        cell.request_stop('test over')
        thread.join(60.0)
    store = Store(knowledge_store)
    # both cells learned the one orientation learner, each on its own trail
    for namespace in objects:
        assert store.load_traces('orientation', f'{namespace}/grasp_supervisor') is not None
    assert {t['object_name'] for t in store.trials()} == set(objects.values())
    assert len(store.learner_ids('position')) >= 2  # one per object, in the shared store
