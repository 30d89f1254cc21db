"""The learn job's handling of a goal's end, with stand-ins for the action client."""

import types

import pytest
from action_msgs.msg import GoalStatus
from rclpy.task import Future

from grasp_bringup import learn_job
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
