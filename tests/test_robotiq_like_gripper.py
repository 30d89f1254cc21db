"""The simulator's gripper and the executor speaking as a Robotiq 2F's driver does: a
GripperCommand position is the knuckle angle (rad; 0 open, gripper_closed_position shut).
The executor, set to it, grasps a ledge with the openings it plans and gets the gripper's
answers back as openings."""

import math
import os

import pytest
from rclpy.action import ActionClient
from sensor_msgs.msg import JointState

from grasp_bringup import testing
from grasp_bringup.testing import spin_until
from grasp_msgs.action import ExecuteGrasp

GripperCommand = testing.action_type('GripperCommand')

ROBOTIQ_LIKE = os.path.join(testing.ROOT, 'tests', 'data', 'robotiq_like_gripper.yaml')
CLOSED, STROKE = 0.7929, 0.085


@pytest.fixture(scope='module')
def cell(tmp_path_factory, ros_node):
    nodes = testing.with_parameters([testing.PACED_SIM_NODE, testing.EXECUTOR_NODE], ROBOTIQ_LIKE)
    yield from testing.running_cell(tmp_path_factory.mktemp('cell'), nodes, ros_node)


def test_a_knuckle_angle_commands_its_opening(cell, ros_node):
    fingers = {}

    def on_joints(msg):
        if len(msg.name) == len(msg.position):  # another module sends a malformed one
            named = zip(msg.name, msg.position, strict=True)
            fingers.update((n, p) for n, p in named if n.startswith('panda_finger_joint'))

    ros_node.create_subscription(JointState, 'joint_states', on_joints, 5)
    client = ActionClient(ros_node, GripperCommand, 'gripper_controller/gripper_cmd')
    goal = GripperCommand.Goal()
    goal.command.position, goal.command.max_effort = 0.5 * CLOSED, 10.0  # half shut: 42.5 mm
    result = testing.run_goal(ros_node, client, goal)[1].result
    assert result.reached_goal and result.position == pytest.approx(0.5 * CLOSED, abs=0.02)
    gap = lambda: sum(fingers.values()) if len(fingers) == 2 else math.nan  # noqa: E731
    assert spin_until(ros_node, lambda: abs(gap() - 0.5 * STROKE) < 0.002, 5.0), gap()


def test_the_executor_grasps_a_ledge_in_openings(cell, ros_node):
    object_id = testing.spawn_object(ros_node, 'ledge_3')
    client = ActionClient(ros_node, ExecuteGrasp, 'execute_grasp')
    result = testing.run_goal(ros_node, client, testing.grasp_goal(hold_time=0.3))[1].result
    testing.remove_object(ros_node, object_id)
    assert result.result_code == ExecuteGrasp.Result.SUCCEEDED, result.message
    # the ledge's 20-odd mm between the fingers, as an opening (the driver said ~0.56 rad)
    assert result.stalled and 0.015 < result.closed_position < 0.03
