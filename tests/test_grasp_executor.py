"""The simulator node and the grasp executor through their ROS interfaces: a commanded
grasp lifts a ledge and the wrench shows its weight; bad goals, unreachable poses and
cancel abort with a reason; camera poses come with every image; bad requests are
rejected while the nodes keep running."""

import math
import os

import numpy as np
import pytest
from action_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped, WrenchStamped
from rclpy.action import ActionClient
from sensor_msgs.msg import CameraInfo, JointState
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from grasp_bringup import testing
from grasp_bringup.testing import (
    EXECUTOR_NODE,
    PACED_SIM_NODE,
    ROOT,
    call_service,
    grasp_goal,
    remove_object,
    run_goal,
    running_cell,
    spawn_object,
    spin_until,
)
from grasp_msgs.action import ExecuteGrasp, MoveHandCamera
from grasp_msgs.msg import TrialPhase
from grasp_msgs.srv import GetObjectState, ListObjects, RemoveObject, SpawnObject

# CI runs this module again beside CPU burners:
# the guarded descent and the wrench windows live in sim time.
pytestmark = pytest.mark.load

GripperCommand = testing.action_type('GripperCommand')

# at the wall clock's pace: the ground truth asked for at the HOLD event must be answered
# before the lowering, also on a busy machine (CI had it answered after a 1 s hold paced
# at 3x, the ledge back on the table; a 3 s hold instead let the ledge slip)
REAL_TIME_SIM_NODE = dict(
    PACED_SIM_NODE,
    parameters=PACED_SIM_NODE['parameters']
    + [os.path.join(ROOT, 'tests', 'data', 'sim_real_time.yaml')],
)


@pytest.fixture(scope='module')
def cell(tmp_path_factory, ros_node):
    yield from running_cell(
        tmp_path_factory.mktemp('cell'), [REAL_TIME_SIM_NODE, EXECUTOR_NODE], ros_node
    )


def stamp(t):
    return t.sec + t.nanosec * 1e-9


def test_a_commanded_grasp_lifts_the_ledge_and_the_wrench_steps_by_its_weight(cell, ros_node):
    object_id = spawn_object(ros_node, 'ledge_3')
    phases, wrenches, held = {}, [], {}
    state = ros_node.create_client(GetObjectState, 'sim/get_object_state')
    assert state.wait_for_service(timeout_sec=30.0)  # a request sent before matching is lost

    def on_phase(msg):
        phases[msg.phase] = stamp(msg.header.stamp)
        if msg.phase == TrialPhase.HOLD:
            future = state.call_async(GetObjectState.Request(object_id=object_id))
            future.add_done_callback(lambda f: held.update(state=f.result()))

    # subscriptions live as long as the module's node: destroying entities and creating
    # new ones on it once deadlocked rclpy's create_client
    _subs = [
        ros_node.create_subscription(TrialPhase, 'grasp_executor/phase', on_phase, 20),
        ros_node.create_subscription(
            WrenchStamped,
            'force_torque_sensor_broadcaster/wrench',
            lambda m: wrenches.append((stamp(m.header.stamp), m.wrench.force.z)),
            10000,
        ),
    ]
    client = ActionClient(ros_node, ExecuteGrasp, 'execute_grasp')
    _, response = run_goal(ros_node, client, grasp_goal())
    assert spin_until(ros_node, lambda: 'state' in held and TrialPhase.DONE in phases, 10.0), (
        held,
        phases,
        response.result,
    )
    result = response.result
    assert result.result_code == ExecuteGrasp.Result.SUCCEEDED, result.message
    assert result.stalled and 0.015 < result.closed_position < 0.03
    assert sorted(phases) == list(range(TrialPhase.MOVE_ABOVE, TrialPhase.DONE + 1))
    # the wrench comes on its own topic: on a loaded machine its messages of the hold may
    # still be on their way when DONE has arrived (beside two CPU burners: none yet)
    assert spin_until(
        ros_node, lambda: wrenches and wrenches[-1][0] > phases[TrialPhase.LOWER], 30.0
    ), 'no wrench stamped after the lowering began'
    assert stamp(result.phase_stamps[TrialPhase.LIFT]) == pytest.approx(phases[TrialPhase.LIFT])
    lifted = held['state']
    taken = stamp(lifted.pose.header.stamp)
    assert phases[TrialPhase.HOLD] <= taken < phases[TrialPhase.LOWER], (
        'the ground truth was answered outside the hold',
        taken,
        phases,
    )
    assert lifted.pose.pose.position.z > 0.05 and not lifted.touching_table
    w = np.array(wrenches)
    free = w[
        (w[:, 0] > phases[TrialPhase.DESCEND] - 0.15) & (w[:, 0] < phases[TrialPhase.DESCEND]), 1
    ]
    hold = w[(w[:, 0] > phases[TrialPhase.HOLD] + 0.3) & (w[:, 0] < phases[TrialPhase.LOWER]), 1]
    window = phases[TrialPhase.LOWER] - phases[TrialPhase.HOLD] - 0.3
    assert (
        len(free) >= 0.9 * 100 * 0.15 and len(hold) >= 0.9 * 100 * window
    )  # ft_rate 100 Hz of sim time
    assert hold.mean() - free.mean() == pytest.approx(lifted.mass * 9.81, rel=0.10)
    remove_object(ros_node, object_id)


@pytest.mark.parametrize(
    'fields, code',
    [
        ({'x': math.nan}, ExecuteGrasp.Result.INVALID_GOAL),
        ({'grasp_height': 0.2}, ExecuteGrasp.Result.INVALID_GOAL),
        ({'x': 1.5}, ExecuteGrasp.Result.INVALID_GOAL),  # outside the workspace box
        ({'x': 0.84, 'y': 0.44}, ExecuteGrasp.Result.UNREACHABLE),  # in it, beyond the reach
    ],
)
def test_bad_and_unreachable_goals_abort_with_a_reason(cell, ros_node, fields, code):
    position = {k: fields.pop(k) for k in ('x', 'y') if k in fields}
    client = ActionClient(ros_node, ExecuteGrasp, 'execute_grasp')
    _, response = run_goal(ros_node, client, grasp_goal(**position, **fields))
    assert response.result.result_code == code
    assert response.result.message


@pytest.mark.slow
def test_a_goal_sent_again_under_its_trial_id_gets_its_result_and_the_arm_stays(cell, ros_node):
    # a supervisor whose acceptance got lost sends its goal again: the grasp must not run
    # twice. Nothing lies at y = 0.1: the fingers close on air.
    phases = []
    _sub = ros_node.create_subscription(
        TrialPhase, 'grasp_executor/phase', lambda m: phases.append((m.trial_id, m.phase)), 50
    )
    client = ActionClient(ros_node, ExecuteGrasp, 'execute_grasp')
    goal = grasp_goal(y=0.1, hold_time=0.2, trial_id='sent-twice')
    _, first = run_goal(ros_node, client, goal)
    assert first.result.result_code == ExecuteGrasp.Result.SUCCEEDED, first.result.message
    assert spin_until(ros_node, lambda: ('sent-twice', TrialPhase.DONE) in phases, 10.0)
    _, again = run_goal(ros_node, client, goal)
    assert again.status == first.status and again.result == first.result  # same phase stamps
    spin_until(ros_node, lambda: False, 1.0)
    assert phases.count(('sent-twice', TrialPhase.MOVE_ABOVE)) == 1  # no motion began
    # another goal under the same id is a trial of its own
    _, changed = run_goal(
        ros_node, client, grasp_goal(y=0.1, hold_time=0.3, trial_id='sent-twice')
    )
    assert changed.result.result_code == ExecuteGrasp.Result.SUCCEEDED, changed.result.message
    lift = TrialPhase.LIFT
    assert stamp(changed.result.phase_stamps[lift]) > stamp(first.result.phase_stamps[lift])


def test_cancel_stops_a_trial(cell, ros_node):
    client = ActionClient(ros_node, ExecuteGrasp, 'execute_grasp')
    canceled = {}

    def on_feedback(feedback):
        if feedback.feedback.phase == TrialPhase.DESCEND and 'sent' not in canceled:
            canceled['sent'] = True
            canceled['future'] = handle_box['handle'].cancel_goal_async()

    assert client.wait_for_server(timeout_sec=60.0)
    handle_box = {}
    sent = client.send_goal_async(grasp_goal(y=0.1), feedback_callback=on_feedback)
    assert spin_until(ros_node, sent.done, 30.0)
    handle_box['handle'] = sent.result()
    result = handle_box['handle'].get_result_async()
    assert spin_until(ros_node, result.done, 120.0)
    assert canceled.get('sent')
    assert result.result().result.result_code == ExecuteGrasp.Result.CANCELED
    assert result.result().status == GoalStatus.STATUS_CANCELED
    # the result says what the cancel left: canceled on the descent, before the close
    message = result.result().result.message
    assert message.startswith('canceled during descend'), message
    assert 'left: the arm stopped where it was, fingers open (finger gap' in message, message


def test_a_blocked_descent_stops_on_contact_and_backs_off(cell, ros_node):
    # closing along a 7-hole ledge: the open fingers come down on its top, 10 mm above
    # the 2 mm they are sent to; the wrist force stops the descent
    from grasp_executor.arm_kinematics import ArmKinematics
    from grasp_sim.cell_sim import PANDA_URDF

    object_id = spawn_object(ros_node, 'ledge_7', 0.45, -0.12, 0.0)
    client = ActionClient(ros_node, ExecuteGrasp, 'execute_grasp')
    _, response = run_goal(
        ros_node, client, grasp_goal(x=0.45, y=-0.12, yaw=0.0, grasp_height=0.002)
    )
    remove_object(ros_node, object_id)
    assert response.result.result_code == ExecuteGrasp.Result.CONTACT, response.result.message
    # the wrist force over the limit, or the arm stopped by its driver's reflex before a
    # force sample over it came
    assert response.result.message.startswith(('descend: contact', 'descend: the arm stopped'))
    assert 'backed off to the pose above the grasp' in response.result.message
    joints = {}
    ros_node.create_subscription(
        JointState,
        'joint_states',  # kept, see above
        lambda m: (
            joints.update(q=dict(zip(m.name, m.position, strict=True)))
            if len(m.name) == len(m.position)  # a later test sends a malformed one
            else None
        ),
        5,
    )
    assert spin_until(ros_node, lambda: 'q' in joints, 10.0)
    kinematics = ArmKinematics(PANDA_URDF, 'panda_link0', 'panda_grasptarget')
    tool = kinematics.forward([joints['q'][name] for name in kinematics.joint_names])[0]
    assert tool == pytest.approx([0.45, -0.12, 0.10], abs=0.005)  # back above, free to move


def test_the_camera_pose_comes_with_every_hand_camera_image(cell, ros_node):
    client = ActionClient(ros_node, MoveHandCamera, 'move_hand_camera')
    goal = MoveHandCamera.Goal(height=0.40)
    goal.view.x, goal.view.y, goal.view.yaw = 0.5, 0.0, 0.3
    _, response = run_goal(ros_node, client, goal)
    assert response.result.success, response.result.message
    p = response.result.camera_pose.pose.position
    assert (p.x, p.y, p.z) == pytest.approx((0.5, 0.0, 0.40), abs=0.003)
    infos, poses = [], {}
    _subs = [
        ros_node.create_subscription(
            CameraInfo,
            'hand_camera/camera_info',  # kept, see above
            lambda m: infos.append(stamp(m.header.stamp)),
            5,
        ),
        ros_node.create_subscription(
            PoseStamped, 'hand_camera/pose', lambda m: poses.update({stamp(m.header.stamp): m}), 5
        ),
    ]
    trigger = ros_node.create_client(Trigger, 'hand_camera/trigger')
    for _ in range(3):
        assert call_service(ros_node, trigger, Trigger.Request()).success
    assert spin_until(ros_node, lambda: len([t for t in infos if t in poses]) >= 3, 30.0)
    matched = poses[[t for t in infos if t in poses][-1]]
    assert matched.header.frame_id == 'table'
    assert matched.pose.position.z == pytest.approx(0.40, abs=0.003)


def test_a_canceled_camera_move_ends_canceled_and_says_so(cell, ros_node):
    client = ActionClient(ros_node, MoveHandCamera, 'move_hand_camera')
    assert client.wait_for_server(timeout_sec=60.0)
    start = MoveHandCamera.Goal(height=0.40)
    start.view.x, start.view.y = 0.5, 0.0
    assert run_goal(ros_node, client, start)[1].result.success
    goal = MoveHandCamera.Goal(height=0.30)  # a move of at least 0.5 s of sim time
    goal.view.x, goal.view.y, goal.view.yaw = 0.4, 0.15, 1.0
    sent = client.send_goal_async(goal)
    assert spin_until(ros_node, sent.done, 30.0)
    handle = sent.result()
    assert handle.accepted
    canceled = handle.cancel_goal_async()  # at once: the move is under way
    result = handle.get_result_async()
    assert spin_until(ros_node, lambda: result.done() and canceled.done(), 60.0)
    response = result.result()
    assert response.status == GoalStatus.STATUS_CANCELED, response.result.message
    assert not response.result.success
    assert response.result.message.startswith('canceled during move camera')
    assert response.result.message.endswith('left: the arm stopped where it was')


def test_the_gripper_action_reports_reaching_its_goal(cell, ros_node):
    client = ActionClient(ros_node, GripperCommand, 'gripper_controller/gripper_cmd')
    for position in (0.02, 0.08):
        goal = GripperCommand.Goal()
        goal.command.position, goal.command.max_effort = position, 10.0
        _, response = run_goal(ros_node, client, goal)
        assert response.result.reached_goal and not response.result.stalled
        assert response.result.position == pytest.approx(position, abs=0.001)


def test_bad_requests_are_rejected_and_the_nodes_keep_running(cell, ros_node):
    client = ros_node.create_client(SpawnObject, 'sim/spawn_object')
    response = call_service(ros_node, client, SpawnObject.Request(name='no_such_part'))
    assert not response.success and 'unknown object' in response.message
    response = call_service(ros_node, client, SpawnObject.Request(name='/etc/passwd.urdf'))
    assert not response.success and 'outside the allowed object directories' in response.message
    remover = ros_node.create_client(RemoveObject, 'sim/remove_object')
    assert not call_service(ros_node, remover, RemoveObject.Request(object_id='nothing')).success
    joints = {}
    ros_node.create_subscription(
        JointState,
        'joint_states',
        lambda m: joints.update(q=list(m.position)) if m.position else None,
        5,
    )
    assert spin_until(ros_node, lambda: 'q' in joints, 10.0)
    before = joints['q'][:7]
    bad = JointTrajectory(joint_names=[f'panda_joint{i}' for i in range(1, 8)])
    bad.points.append(JointTrajectoryPoint(positions=[math.nan] * 7))
    bad.points[0].time_from_start.sec = 1
    publisher = ros_node.create_publisher(JointTrajectory, 'arm_controller/joint_trajectory', 10)
    assert spin_until(ros_node, lambda: publisher.get_subscription_count() >= 1, 10.0)
    publisher.publish(bad)
    empty_point = JointTrajectory(joint_names=bad.joint_names)  # ended the sim's services once
    empty_point.points.append(JointTrajectoryPoint())
    empty_point.points[0].time_from_start.sec = 1
    publisher.publish(empty_point)
    names_only = JointState(name=bad.joint_names)  # no positions: ended the executor once
    joint_publisher = ros_node.create_publisher(JointState, 'joint_states', 10)
    # the test's own subscription and the executor's
    assert spin_until(ros_node, lambda: joint_publisher.get_subscription_count() >= 2, 10.0)
    joint_publisher.publish(names_only)
    joints.clear()
    spin_until(ros_node, lambda: False, 1.0)
    assert spin_until(ros_node, lambda: 'q' in joints, 10.0)
    assert np.allclose(joints['q'][:7], before, atol=1e-3)
    listing = call_service(
        ros_node, ros_node.create_client(ListObjects, 'sim/list_objects'), ListObjects.Request()
    )
    assert 'ledge_3' in listing.catalog
    assert all(code is None for code in cell.exit_codes().values())
