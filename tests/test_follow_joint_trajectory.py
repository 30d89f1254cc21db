"""The arm through joint_trajectory_controller's action: the simulator serves
FollowJointTrajectory (success at the end within tolerance, bad joints, cancel), and the
executor set to send its motions as goals grasps a ledge and reads a blocked descent from
the controller's result."""

import os

import pytest
from action_msgs.msg import GoalStatus
from rclpy.action import ActionClient
from rclpy.duration import Duration
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from grasp_bringup.testing import (
    EXECUTOR_NODE,
    PACED_SIM_NODE,
    ROOT,
    call_service,
    grasp_goal,
    running_cell,
    spin_until,
)
from grasp_msgs.action import ExecuteGrasp, FollowJointTrajectory
from grasp_msgs.msg import GraspPose2D
from grasp_msgs.srv import RemoveObject, SpawnObject

ACTION = os.path.join(ROOT, 'tests', 'data', 'executor_action.yaml')
ARM = [f'panda_joint{i}' for i in range(1, 8)]


@pytest.fixture(scope='module')
def cell(tmp_path_factory, ros_node):
    executor = dict(EXECUTOR_NODE, parameters=EXECUTOR_NODE['parameters'] + [ACTION])
    yield from running_cell(tmp_path_factory.mktemp('cell'), [PACED_SIM_NODE, executor], ros_node)


@pytest.fixture(scope='module')
def arm(ros_node):
    """The arm's joint positions as they come, by name."""
    joints = {}
    ros_node.create_subscription(
        JointState,
        'joint_states',
        lambda m: (
            joints.update(zip(m.name, m.position, strict=True))
            if len(m.name) == len(m.position)  # another module sends a malformed one
            else None
        ),
        5,
    )
    assert spin_until(ros_node, lambda: all(n in joints for n in ARM), 20.0)
    return joints


def trajectory(names, start, offset, seconds):
    """One point: ``start`` with the first joint (the base's, free of limits here) turned
    by ``offset`` rad, ``seconds`` from now."""
    msg = JointTrajectory(joint_names=names)
    msg.points.append(
        JointTrajectoryPoint(
            positions=[start[0] + offset, *start[1:]],
            time_from_start=Duration(seconds=seconds).to_msg(),
        )
    )
    return msg


def send(node, client, goal):
    assert client.wait_for_server(timeout_sec=60.0)
    sent = client.send_goal_async(goal)
    assert spin_until(node, sent.done, 30.0)
    return sent.result()


def result_of(node, handle, timeout=120.0):
    result = handle.get_result_async()
    assert spin_until(node, result.done, timeout)
    return result.result()


def test_a_goal_succeeds_at_its_end_and_bad_goals_are_refused(cell, ros_node, arm):
    client = ActionClient(
        ros_node, FollowJointTrajectory, 'arm_controller/follow_joint_trajectory'
    )
    start = [arm[n] for n in ARM]
    goal = FollowJointTrajectory.Goal(trajectory=trajectory(ARM, start, 0.05, 0.5))
    answer = result_of(ros_node, send(ros_node, client, goal))
    assert answer.status == GoalStatus.STATUS_SUCCEEDED
    assert answer.result.error_code == FollowJointTrajectory.Result.SUCCESSFUL
    assert spin_until(ros_node, lambda: abs(arm['panda_joint1'] - start[0] - 0.05) < 0.01, 5.0)
    wrong = FollowJointTrajectory.Goal(trajectory=trajectory(ARM[:6] + ['elbow'], start, 0, 0.5))
    answer = result_of(ros_node, send(ros_node, client, wrong))
    assert answer.status == GoalStatus.STATUS_ABORTED
    assert answer.result.error_code == FollowJointTrajectory.Result.INVALID_JOINTS
    assert not send(ros_node, client, FollowJointTrajectory.Goal()).accepted  # no points
    back = FollowJointTrajectory.Goal(trajectory=trajectory(ARM, start, 0.0, 0.5))
    assert result_of(ros_node, send(ros_node, client, back)).status == GoalStatus.STATUS_SUCCEEDED


def test_a_canceled_goal_stops_the_arm_short_of_its_end(cell, ros_node, arm):
    client = ActionClient(
        ros_node, FollowJointTrajectory, 'arm_controller/follow_joint_trajectory'
    )
    start = [arm[n] for n in ARM]
    goal = FollowJointTrajectory.Goal(trajectory=trajectory(ARM, start, 0.3, 4.0))
    handle = send(ros_node, client, goal)
    assert handle.accepted
    assert spin_until(ros_node, lambda: abs(arm['panda_joint1'] - start[0]) > 0.02, 10.0)
    assert spin_until(ros_node, handle.cancel_goal_async().done, 10.0)
    assert result_of(ros_node, handle).status == GoalStatus.STATUS_CANCELED
    stopped = arm['panda_joint1']
    spin_until(ros_node, lambda: False, 1.0)  # a second of wall time: 3 s of sim time
    assert abs(arm['panda_joint1'] - stopped) < 0.02  # held where it was
    assert abs(arm['panda_joint1'] - start[0]) < 0.25  # short of the goal's 0.3
    back = FollowJointTrajectory.Goal(trajectory=trajectory(ARM, start, 0.0, 1.0))
    assert result_of(ros_node, send(ros_node, client, back)).status == GoalStatus.STATUS_SUCCEEDED


def spawn(node, name, x, y, yaw):
    client = node.create_client(SpawnObject, 'sim/spawn_object')
    response = call_service(
        node, client, SpawnObject.Request(name=name, pose=GraspPose2D(x=x, y=y, yaw=yaw))
    )
    assert response.success, response.message
    return response.object_id


def remove(node, object_id):
    client = node.create_client(RemoveObject, 'sim/remove_object')
    assert call_service(node, client, RemoveObject.Request(object_id=object_id)).success


def execute(node, goal):
    client = ActionClient(node, ExecuteGrasp, 'execute_grasp')
    return result_of(node, send(node, client, goal), 180.0).result


def test_the_executor_grasps_through_the_action(cell, ros_node):
    object_id = spawn(ros_node, 'ledge_3', 0.5, 0.0, 0.0)
    result = execute(ros_node, grasp_goal(hold_time=0.3))
    remove(ros_node, object_id)
    assert result.result_code == ExecuteGrasp.Result.SUCCEEDED, result.message
    assert result.stalled and 0.015 < result.closed_position < 0.03


def test_a_blocked_descent_is_the_controllers_aborted_goal(cell, ros_node):
    # closing along a 7-hole ledge: the open fingers come down on its top; without the
    # executor's own guard the arm's reflex stops it and the controller aborts the goal
    object_id = spawn(ros_node, 'ledge_7', 0.45, -0.12, 0.0)
    result = execute(ros_node, grasp_goal(x=0.45, y=-0.12, yaw=0.0, grasp_height=0.002))
    remove(ros_node, object_id)
    assert result.result_code == ExecuteGrasp.Result.CONTACT, result.message
    assert result.message.startswith('descend: the arm controller aborted (-4: collision reflex')
    assert 'backed off to the pose above the grasp' in result.message
