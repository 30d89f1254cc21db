"""The learn job's handling of a goal's end, with stand-ins for the action client."""

import os
import types

import pytest
import yaml
from action_msgs.msg import GoalStatus
from rclpy.task import Future

from grasp_bringup import learn_job, presentations
from grasp_msgs.action import LearnGrasp


def done(value):
    future = Future()
    future.set_result(value)
    return future


class Client:
    """An action client whose goal is accepted and ends with ``status``."""

    def __init__(self, status, message):
        result = LearnGrasp.Result(success=False, message=message, trials=0)
        self.response = types.SimpleNamespace(status=status, result=result)

    def send_goal_async(self, goal, feedback_callback=None):
        handle = types.SimpleNamespace(accepted=True, get_result_async=lambda: done(self.response))
        return done(handle)


def test_an_aborted_goal_stops_the_session_with_its_reason():
    client = Client(GoalStatus.STATUS_ABORTED, 'no observation after three triggers')
    with pytest.raises(learn_job.GoalAborted, match='ledge_5 aborted: no observation'):
        learn_job.learn_object(None, client, 'ledge_5', 3, {}, bar=False)


def test_a_goal_that_ends_without_an_optimal_grasp_is_a_result():
    client = Client(GoalStatus.STATUS_SUCCEEDED, 'no optimal grasp in 3 steps')
    result = learn_job.learn_object(None, client, 'ledge_5', 3, {}, bar=False)
    assert result.message == 'no optimal grasp in 3 steps' and not result.success


def test_each_cells_trials_are_counted_where_its_objects_went():
    rows = [
        {'object': 'ledge_3', 'trials': 2},
        {'object': 'ledge_5', 'trials': 3},
        {'object': 'l_shape', 'trials': 1},
        {'object': 'ledge_3', 'trials': 4},
    ]
    objects = ['ledge_3', 'ledge_5', 'l_shape']  # object i in cell i mod 2
    plans = learn_job.fleet_plans(objects, 2, 2)
    assert learn_job.trials_per_cell(rows, plans) == {'/cell_0': 7, '/cell_1': 3}
    assert learn_job.trials_per_cell(rows, learn_job.fleet_plans(objects, 2, 1)) == {'': 10}


def test_a_plan_names_its_bad_row_and_urdf_paths_become_absolute(tmp_path):
    plan = tmp_path / 'plan.csv'
    plan.write_text(
        'presentation,object,x,y,yaw\n1,ledge_3,0.5,0.0,1.0\n2,objects/ru_010.urdf,0.55,-0.05,-3\n'
    )
    rows = learn_job.read_plan(plan)
    assert rows[0] == (1, 'ledge_3', (0.5, 0.0, 1.0))
    assert rows[1][1] == os.path.abspath('objects/ru_010.urdf') and rows[1][2][2] == -3.0
    plan.write_text('presentation,object,x,y,yaw\n1,ledge_3,0.5,0.0,1.0\n1,ledge_5,0.5,nan,0\n')
    with pytest.raises(ValueError, match='line 3: a pose must be finite'):
        learn_job.read_plan(plan)
    plan.write_text('presentation,object,x,y\n1,ledge_3,0.5,0.0\n')
    with pytest.raises(ValueError, match='line 2: needs presentation, object, x, y, yaw'):
        learn_job.read_plan(plan)


def test_urdf_objects_are_learned_by_name_and_their_directories_allowed(tmp_path):
    (tmp_path / 'a').mkdir()
    (tmp_path / 'b').mkdir()
    for path in ('a/ru_010.urdf', 'a/ru_020.urdf', 'b/ru_010.urdf'):
        (tmp_path / path).write_text('<robot/>')
    objects = [str(tmp_path / 'a/ru_010.urdf'), str(tmp_path / 'a/ru_020.urdf'), 'ledge_3']
    assert [presentations.label_of(n) for n in objects] == ['ru_010', 'ru_020', 'ledge_3']
    out = tmp_path / 'dirs.yaml'
    assert presentations.object_dirs_file(objects, out) == out
    written = yaml.safe_load(out.read_text())['/**']['ros__parameters']['extra_object_dirs']
    assert written == [str(tmp_path / 'a')]
    assert presentations.object_dirs_file(['ledge_3'], out) is None
    with pytest.raises(ValueError, match='objects named twice: ru_010'):
        presentations.object_dirs_file([objects[0], str(tmp_path / 'b/ru_010.urdf')], out)
    with pytest.raises(ValueError, match='URDF file not found'):
        presentations.object_dirs_file([str(tmp_path / 'a/none.urdf')], out)


def test_the_final_summary_counts_by_presentation():
    rows = [
        {'presentation': 1, 'final_success': True},
        {'presentation': 1, 'final_success': False},
        {'presentation': 2, 'final_success': True},
    ]
    assert learn_job.final_summary(rows).endswith(': 2/3 (#1 1/2, #2 1/1)')


def test_the_report_calls_a_grasp_off_the_centre_of_mass_not_optimal():
    row = dict(
        object='ledge_bolt',
        presentation=1,
        trials=3,
        best_trial=2,
        success=True,
        truly_optimal=False,
        grade=-1.0,
        hold_torque_mNm=0.5,
        grasp_to_centre_of_area_mm=21.0,
        grasp_to_centre_of_mass_mm=9.5,
        centre_of_mass_to_line_mm=9.0,
        wall_s=3.0,
        similarity='C (library empty)',
        position_learner='ledge_bolt',
        message='optimal grasp found',
    )
    missed = dict(row, presentation=2, success=False, message='no optimal grasp in 3 steps')
    text = presentations.report([row, missed])
    assert 'ledge_bolt     1      3    2  False*' in text
    assert 'ledge_bolt #1: False*: valued optimal by the cell, but its grasp line 9.0 mm' in text
    assert 'ledge_bolt #2: no optimal grasp in 3 steps' in text
