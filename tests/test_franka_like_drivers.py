"""The simulator and the executor speaking as a Franka's drivers do (the real-cell
example): the arm through joint_trajectory_controller's action, the simulator serving
FollowJointTrajectory (success at the end within tolerance, bad joints, cancel), and a
gripper whose GripperCommand position is half the finger opening (franka_gripper). The
executor, set to both, grasps a ledge with the openings it plans, gets the gripper's
answers back as openings, and reads a blocked descent from the controller's result."""

import os

import pytest
from action_msgs.msg import GoalStatus
from rclpy.action import ActionClient
from rclpy.duration import Duration
from rclpy.time import Time
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from grasp_bringup import testing
from grasp_bringup.testing import spin_until
from grasp_msgs.action import ExecuteGrasp
from grasp_msgs.msg import TrialPhase
from grasp_msgs.srv import GetObjectState

FollowJointTrajectory = testing.action_type('FollowJointTrajectory')
JointTolerance = testing.action_message(FollowJointTrajectory, 'JointTolerance')
GripperCommand = testing.action_type('GripperCommand')

FRANKA_LIKE = os.path.join(testing.ROOT, 'tests', 'data', 'franka_like_drivers.yaml')
ARM = [f'panda_joint{i}' for i in range(1, 8)]


@pytest.fixture(scope='module')
def cell(tmp_path_factory, ros_node):
    nodes = testing.with_parameters([testing.PACED_SIM_NODE, testing.EXECUTOR_NODE], FRANKA_LIKE)
    yield from testing.running_cell(tmp_path_factory.mktemp('cell'), nodes, ros_node)


@pytest.fixture(scope='module')
def arm(ros_node):
    """The arm's and fingers' joint positions as they come, by name."""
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
    """Send a goal (accepted or not) and return its handle."""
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
    strict = FollowJointTrajectory.Goal(trajectory=trajectory(ARM, start, 0.0, 0.5))
    strict.path_tolerance = [JointTolerance(name='panda_joint1', position=1e-6)]  # no arm can
    answer = result_of(ros_node, send(ros_node, client, strict))
    assert answer.status == GoalStatus.STATUS_ABORTED
    assert answer.result.error_code == FollowJointTrajectory.Result.PATH_TOLERANCE_VIOLATED
    assert answer.result.error_string.startswith('panda_joint1'), answer.result.error_string
    stopped = arm['panda_joint1']
    spin_until(ros_node, lambda: False, 0.5)
    assert abs(arm['panda_joint1'] - stopped) < 0.005  # held where the violation stopped it
    assert abs(arm['panda_joint1'] - start[0]) > 0.04  # not gone on to the goal
    back = FollowJointTrajectory.Goal(trajectory=trajectory(ARM, start, 0.0, 0.5))
    assert result_of(ros_node, send(ros_node, client, back)).status == GoalStatus.STATUS_SUCCEEDED


def test_a_canceled_goal_stops_the_arm_short_of_its_end(cell, ros_node, arm):
    client = ActionClient(
        ros_node, FollowJointTrajectory, 'arm_controller/follow_joint_trajectory'
    )
    start = [arm[n] for n in ARM]
    goal = FollowJointTrajectory.Goal(trajectory=trajectory(ARM, start, 0.3, 12.0))
    handle = send(ros_node, client, goal)
    assert handle.accepted
    assert spin_until(ros_node, lambda: abs(arm['panda_joint1'] - start[0]) > 0.02, 10.0)
    assert spin_until(ros_node, handle.cancel_goal_async().done, 10.0)
    assert result_of(ros_node, handle).status == GoalStatus.STATUS_CANCELED
    stopped = arm['panda_joint1']
    spin_until(ros_node, lambda: False, 1.0)  # a second of wall time: 3 s of sim time
    assert abs(arm['panda_joint1'] - stopped) < 0.02  # held where it was
    # short of the goal's 0.3 rad (the motion: 0.025 rad a sim second, slow enough for a
    # cancel that takes seconds of sim time on a loaded machine)
    assert abs(arm['panda_joint1'] - start[0]) < 0.25
    back = FollowJointTrajectory.Goal(trajectory=trajectory(ARM, start, 0.0, 1.0))
    assert result_of(ros_node, send(ros_node, client, back)).status == GoalStatus.STATUS_SUCCEEDED


def execute(node, goal):
    client = ActionClient(node, ExecuteGrasp, 'execute_grasp')
    return testing.run_goal(node, client, goal)[1].result


def test_a_blocked_descent_is_the_controllers_aborted_goal(cell, ros_node):
    # closing along a 7-hole ledge: the open fingers come down on its top; without the
    # executor's own guard the arm's reflex stops it and the controller aborts the goal
    object_id = testing.spawn_object(ros_node, 'ledge_7', 0.45, -0.12, 0.0)
    result = execute(ros_node, testing.grasp_goal(x=0.45, y=-0.12, yaw=0.0, grasp_height=0.002))
    testing.remove_object(ros_node, object_id)
    assert result.result_code == ExecuteGrasp.Result.CONTACT, result.message
    assert result.message.startswith('descend: the arm controller aborted (-4: collision reflex')
    assert 'backed off to the pose above the grasp' in result.message


def test_a_gripper_position_commands_twice_its_opening(cell, ros_node, arm):
    client = ActionClient(ros_node, GripperCommand, 'gripper_controller/gripper_cmd')
    goal = GripperCommand.Goal()
    goal.command.position, goal.command.max_effort = 0.015, 10.0
    result = testing.run_goal(ros_node, client, goal)[1].result
    assert result.reached_goal and result.position == pytest.approx(0.015, abs=0.001)
    gap = lambda: arm['panda_finger_joint1'] + arm['panda_finger_joint2']  # noqa: E731
    assert spin_until(ros_node, lambda: abs(gap() - 0.03) < 0.002, 5.0), gap()  # 30 mm apart


def test_the_executor_grasps_a_ledge_in_openings(cell, ros_node):
    object_id = testing.spawn_object(ros_node, 'ledge_3')
    state = ros_node.create_client(GetObjectState, 'sim/get_object_state')
    assert state.wait_for_service(timeout_sec=30.0)
    phases, states = [], []

    # the part's state asked for again and again from HOLD on: on a loaded machine an
    # answer can come from after the hold (the part put back), so each is judged by its
    # stamp against the hold's own stamps
    def ask():
        state.call_async(GetObjectState.Request(object_id=object_id)).add_done_callback(answered)

    def answered(future):
        states.append(future.result())
        if phases[-1] == TrialPhase.HOLD:
            ask()

    def on_phase(msg):
        phases.append(msg.phase)
        if msg.phase == TrialPhase.HOLD:
            ask()

    _sub = ros_node.create_subscription(TrialPhase, 'grasp_executor/phase', on_phase, 20)
    result = execute(ros_node, testing.grasp_goal(hold_time=1.0))
    assert result.result_code == ExecuteGrasp.Result.SUCCEEDED, result.message
    # the ledge's 20 mm between the fingers, as an opening (the driver said about 10 mm)
    assert result.stalled and 0.015 < result.closed_position < 0.03
    hold, lower = (
        Time.from_msg(result.phase_stamps[p]) for p in (TrialPhase.HOLD, TrialPhase.LOWER)
    )
    assert spin_until(ros_node, lambda: len(states) >= 1 and phases[-1] != TrialPhase.HOLD, 10.0)
    during = [s for s in states if hold <= Time.from_msg(s.pose.header.stamp) < lower]
    assert during, f'no state read during the hold of {hold} to {lower}'
    for s in during:
        assert s.pose.pose.position.z > 0.05 and not s.touching_table, s
    testing.remove_object(ros_node, object_id)
