"""A command lost on the way to a simulator that pauses when idle: the executor sends its
trajectories on joint_trajectory_controller's topic, which has no acknowledgement. A
simulator that missed one stands paused, its clock still, while the executor waits for
that clock; the executor sees the clock stand still while /clock keeps coming and sends
the command again (``resend_after``)."""

import os

import pytest
from rclpy.action import ActionClient
from trajectory_msgs.msg import JointTrajectory

from grasp_bringup import testing
from grasp_bringup.testing import ROOT, grasp_goal, remove_object, run_goal, spawn_object
from grasp_msgs.action import ExecuteGrasp

# CI runs this module again beside CPU burners:
# a lost command is found by a clock standing still, not by a wall timeout.
pytestmark = pytest.mark.load

RELAYED = 'arm_controller/joint_trajectory_relayed'  # the executor's side of the relay
PAUSING = os.path.join(ROOT, 'tests', 'data', 'sim_pausing.yaml')
LOSING = os.path.join(ROOT, 'tests', 'data', 'executor_lost_command.yaml')


@pytest.fixture(scope='module')
def cell(tmp_path_factory, ros_node):
    executor = dict(
        testing.EXECUTOR_NODE,
        parameters=[*testing.EXECUTOR_NODE['parameters'], LOSING],
        remappings={'arm_controller/joint_trajectory': RELAYED},
    )
    nodes = [*testing.with_parameters([testing.SIM_NODE], PAUSING), executor]
    yield from testing.running_cell(tmp_path_factory.mktemp('cell'), nodes, ros_node)


def test_a_hold_the_simulator_missed_is_sent_again_and_the_grasp_succeeds(cell, ros_node):
    to_sim = ros_node.create_publisher(JointTrajectory, 'arm_controller/joint_trajectory', 10)
    holds, dropped = [], []

    def relay(msg):
        # a hold is two points at one position; the first (1 s above the grasp) is lost
        hold = len(msg.points) == 2 and msg.points[0].positions == msg.points[1].positions
        if hold:
            holds.append(msg)
            if not dropped:
                dropped.append(msg)
                return
        to_sim.publish(msg)

    _sub = ros_node.create_subscription(JointTrajectory, RELAYED, relay, 10)
    object_id = spawn_object(ros_node, 'ledge_3')
    client = ActionClient(ros_node, ExecuteGrasp, 'execute_grasp')
    _, response = run_goal(ros_node, client, grasp_goal())
    result = response.result
    assert dropped, 'the executor sent no hold'
    assert result.result_code == ExecuteGrasp.Result.SUCCEEDED, result.message
    # the lost hold came again, the same command
    again = [m for m in holds[1:] if m.points == dropped[0].points]
    assert again, f'{len(holds)} holds, none sent again'
    remove_object(ros_node, object_id)
