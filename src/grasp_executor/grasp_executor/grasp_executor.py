"""grasp_executor: performs a commanded grasp trial on any arm that offers the
interfaces of joint_trajectory_controller (its joint_trajectory topic or its
follow_joint_trajectory action: ``arm_command``), a GripperCommand action and joint_states.

It needs no simulator: it knows the robot only from its URDF (kinematics with ikpy,
grasp_executor.arm_kinematics) and never reads simulator state, so the same node drives a
real arm (pybullet is imported only for its Panda URDF, when robot_description_file is empty).

Actions: ``execute_grasp`` (grasp_msgs/ExecuteGrasp), ``move_hand_camera``
(grasp_msgs/MoveHandCamera). Publishes ``grasp_executor/phase`` (TrialPhase, stamped at
each phase start) and ``hand_camera/pose`` (PoseStamped of the camera for the stamp of
every hand-camera image, from forward kinematics of the joint state at that time).
"""

import bisect
import collections
import importlib
import math
import os
import threading
import time

import numpy as np
import rclpy
from action_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped, WrenchStamped
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.duration import Duration
from rclpy.node import Node
from sensor_msgs.msg import CameraInfo, JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from grasp_common import interfaces, node_main, parameters
from grasp_common.action_client import SafeActionClient
from grasp_common.clock import CheckedTimeSource
from grasp_common.parameters import Parameter
from grasp_common.stamps import seconds
from grasp_executor import grasp_plan
from grasp_executor.arm_kinematics import ArmKinematics, KinematicsError
from grasp_executor.trajectory import minimum_jerk
from grasp_msgs.action import ExecuteGrasp, MoveHandCamera
from grasp_msgs.msg import TrialPhase


class Abort(Exception):
    """Ends a trial early; carries the ExecuteGrasp result code."""

    def __init__(self, code, message):
        super().__init__(message)
        self.code = code


_T = grasp_plan.Timing()
_E = grasp_plan.Envelope()
_MOUNT = grasp_plan.CameraMount()

PARAMETERS = (
    interfaces.action_type_parameter('GripperCommand', 'client'),
    interfaces.action_type_parameter('FollowJointTrajectory', 'client'),
    *interfaces.gripper_position_parameters('client'),
    # ROS 2 Jazzy applies no remapping rule to an action's name (ros2/ros2#1312): the
    # drivers' action names are parameters
    Parameter(
        'gripper_action',
        'gripper_controller/gripper_cmd',
        "the GripperCommand action of the gripper's controller (remapping does not reach it)",
    ),
    Parameter(
        'trajectory_action',
        'arm_controller/follow_joint_trajectory',
        "the FollowJointTrajectory action of the arm's controller, for arm_command action "
        '(remapping does not reach it)',
    ),
    Parameter(
        'arm_command',
        'topic',
        'how motions go to joint_trajectory_controller: its joint_trajectory topic, or its '
        "follow_joint_trajectory action (the controller's result ends each motion)",
        choices=('topic', 'action'),
    ),
    Parameter('robot_description_file', '', "the arm's URDF; empty: pybullet_data's Franka Panda"),
    Parameter('base_link', 'panda_link0', 'arm base (= table frame)'),
    Parameter('tip_link', 'panda_grasptarget', 'tool frame between the finger pads'),
    Parameter('table_frame', 'table', 'frame of grasp goals'),
    # the motions' timing (grasp_plan.Timing, shared with the in-process trial)
    Parameter(
        'max_joint_speed', _T.max_joint_speed, 'peak joint speed of planned motions', 'rad/s', 1e-3
    ),
    Parameter(
        'max_joint_acceleration',
        _T.max_joint_acceleration,
        'peak joint acceleration of planned motions; 0: no limit',
        'rad/s^2',
        0.0,
    ),
    Parameter('min_motion_time', _T.min_motion_time, 'a planned motion takes at least', 's', 0.0),
    Parameter(
        'goal_tolerance', _T.goal_tolerance, 'joint error at which a motion is done', 'rad', 0.0
    ),
    Parameter(
        'settle_speed', _T.settle_speed, 'joint speed below which the arm is settled', 'rad/s', 0.0
    ),
    Parameter(
        'settle_timeout', _T.settle_timeout, 'of sim time to wait for it after a motion', 's', 0.0
    ),
    Parameter(
        'still_before_descent',
        _T.still_before_descent,
        'of sim time the hand stands still above the grasp (the free-hand tare)',
        's',
        0.0,
    ),
    Parameter(
        'still_before_close',
        _T.still_before_close,
        'of sim time at the grasp before the fingers close',
        's',
        0.0,
    ),
    Parameter(
        'still_before_hold',
        _T.still_before_hold,
        'of sim time after the lift before the hold (the part comes to rest)',
        's',
        0.0,
    ),
    Parameter(
        'still_before_lift',
        _T.still_before_lift,
        "of sim time with the fingers closed before the lift (the hand camera's grip view)",
        's',
        0.0,
    ),
    Parameter(
        'speed_scale',
        _T.speed_scale,
        'joint speeds of planned motions times this, accelerations times its square '
        '(a real arm: 0.25 first)',
        '',
        1e-3,
        1.0,
    ),
    # the safety envelope (grasp_plan.Envelope): a goal outside is refused before any motion
    Parameter('workspace.x', _E.x, 'x range of grasps and camera views', 'm'),
    Parameter('workspace.y', _E.y, 'y range of grasps and camera views', 'm'),
    Parameter('workspace.z_max', _E.z_max, 'highest tool or camera height of a goal', 'm'),
    Parameter(
        'workspace.keep_out', _E.keep_out, 'fingertips never below this above the table', 'm'
    ),
    Parameter('motion_timeout_margin', 2.0, 'beyond the planned duration', 's', 0.0),
    Parameter('gripper_timeout', 5.0, 'for a gripper goal', 's', 0.0),
    Parameter('wall_timeout', 120.0, 'of wall time a wait may take (stalled clock)', 's', 0.1),
    Parameter('min_wall_wait', 2.0, 'of wall time before a sim-time timeout counts', 's', 0.0),
    Parameter(
        'resend_after',
        2.0,
        'of wall time with the clock standing still in a wait on a motion or hold that '
        'arm_command topic sent, after which it is sent again (a simulator that pauses '
        'when idle and missed it); 0: never',
        's',
        0.0,
    ),
    Parameter('gripper.open_position', 0.08, 'finger gap when open', 'm', 0.0),
    Parameter('gripper.open_effort', 20.0, 'force of opening', 'N', 0.0),
    Parameter('trajectory_points', 10, 'points per planned motion', '', 2),
    Parameter(
        'contact_force',
        10.0,
        "a descent stops when the wrist force moves this far from the free hand's; 0: no guard "
        '(else a descent without a wrench in the last second is refused: NO_WRENCH)',
        'N',
        0.0,
    ),
    Parameter(
        'contact_window',
        0.1,
        "of sim time before the descent that give the free hand's force",
        's',
        0.0,
    ),
    Parameter(
        'finger_joints',
        ['panda_finger_joint1', 'panda_finger_joint2'],
        'joints whose positions add up to the finger gap (or the knuckle angle)',
    ),
    Parameter(
        'finger_joints_position',
        'opening',
        "what the finger_joints' positions add up to: the finger opening, or a Robotiq 2F's "
        'knuckle angle (with gripper.stroke, gripper.closed_angle)',
        choices=('opening', 'knuckle_angle'),
    ),
    Parameter('hand_camera.xyz', _MOUNT.xyz, 'optical frame in the tool frame', 'm'),
    Parameter('hand_camera.rpy', _MOUNT.rpy, 'optical frame in the tool frame', 'rad'),
)


def default_robot_description():
    """The Franka Panda of pybullet's data (the simulated cell's arm). A real cell names its
    arm's URDF in robot_description_file and needs no pybullet."""
    try:
        import pybullet_data
    except ImportError:
        raise ValueError(
            'robot_description_file is empty and pybullet (whose Panda URDF is the default) '
            "is not installed: set it to your arm's URDF"
        ) from None
    return os.path.join(pybullet_data.getDataPath(), 'franka_panda', 'panda.urdf')


class GraspExecutor(Node):
    def __init__(self):
        super().__init__('grasp_executor')
        v = parameters.declare(self, PARAMETERS)
        types = interfaces.chosen_action_types(v)
        self.gripper_type, gripper_package = types['GripperCommand']
        self.trajectory_type, trajectory_package = types['FollowJointTrajectory']
        self.tolerance_type = importlib.import_module(f'{trajectory_package}.msg').JointTolerance
        self.arm_command = v['arm_command']
        urdf = v['robot_description_file'] or default_robot_description()
        arm = (
            'arm_controller/joint_trajectory'
            if self.arm_command == 'topic'
            else f'{v["trajectory_action"]} ({trajectory_package})'
        )
        self.get_logger().info(
            f'arm {urdf} through {arm}; gripper {v["gripper_action"]} '
            f'({gripper_package}/action/GripperCommand)'
        )
        self.kinematics = ArmKinematics(urdf, v['base_link'], v['tip_link'])
        self.table_frame = v['table_frame']
        self.timing = parameters.build(grasp_plan.Timing, v)
        self.envelope = parameters.build(grasp_plan.Envelope, v, prefix='workspace.')
        self.timeout_margin = v['motion_timeout_margin']
        self.gripper_timeout = v['gripper_timeout']
        self.wall_timeout = v['wall_timeout']
        self.min_wait = v['min_wall_wait']
        self.resend_after = v['resend_after']
        self.open_position = v['gripper.open_position']
        self.open_effort = v['gripper.open_effort']
        self.gripper_position = interfaces.gripper_position(v)
        self.finger_position = interfaces.gripper_position(v, v['finger_joints_position'])
        self.points = v['trajectory_points']
        self.contact_force = v['contact_force']
        self.contact_window = v['contact_window']
        self.finger_joints = v['finger_joints']
        self._gap = None
        self.mount = grasp_plan.CameraMount(
            tuple(v['hand_camera.xyz']), tuple(v['hand_camera.rpy'])
        )
        self._joint_lock = threading.Lock()
        self._joint_history = collections.deque(maxlen=300)
        self._wrench_history = collections.deque(
            maxlen=200
        )  # (stamp s, force N in the sensor frame)
        self._busy = threading.Lock()
        # the last trials run, by trial_id: (goal, result, GoalStatus), for goals sent again
        self._trials = collections.OrderedDict()
        callbacks = ReentrantCallbackGroup()
        # The high-rate streams (joint states, wrench, /clock: 100 Hz of sim time each) go to a
        # node of their own whose messages a thread takes without an executor (main():
        # node_main's side nodes, grasp_common.intake): rclpy's MultiThreadedExecutor, which
        # the blocking actions need, costs more CPU per message (docs/results/profile). It
        # subscribes to this node's resolved (remapped) names and takes no parameters.
        self.intake = node_main.companion_node(self, '_intake')
        self.intake.create_subscription(
            JointState, self.resolve_topic_name('joint_states'), self._on_joints, 20
        )
        self.intake.create_subscription(
            WrenchStamped,
            self.resolve_topic_name('force_torque_sensor_broadcaster/wrench'),
            self._on_wrench,
            50,
        )
        # /clock too (100 Hz of sim time): the intake's time source sets this node's clock.
        # rclpy offers no public way to move a node's /clock subscription; its own one is
        # switched off here (the clock stays on sim time through the intake's).
        sim_time = self.get_parameter('use_sim_time').value
        self._time_source.ros_time_is_active = False
        self.clock_source = CheckedTimeSource(
            node=self.intake, topic=self.resolve_topic_name('/clock')
        )
        self.clock_source.ros_time_is_active = bool(sim_time)
        self.clock_source.attach_clock(self.get_clock())
        self.create_subscription(
            CameraInfo,
            'hand_camera/camera_info',
            self._on_camera_info,
            5,
            callback_group=callbacks,
        )
        self.create_subscription(
            CameraInfo,
            'side_camera/camera_info',
            self._on_side_camera_info,
            5,
            callback_group=callbacks,
        )
        self.tool_pose_pub = self.create_publisher(PoseStamped, 'grasp_executor/tool_pose', 10)
        self.trajectory_pub = self.create_publisher(
            JointTrajectory, 'arm_controller/joint_trajectory', 10
        )
        self.phase_pub = self.create_publisher(TrialPhase, 'grasp_executor/phase', 20)
        self.camera_pose_pub = self.create_publisher(PoseStamped, 'hand_camera/pose', 10)
        self.gripper = SafeActionClient(
            self, self.gripper_type, v['gripper_action'], callback_group=callbacks
        )
        self.arm = SafeActionClient(
            self, self.trajectory_type, v['trajectory_action'], callback_group=callbacks
        )
        for action, name, execute in (
            (ExecuteGrasp, 'execute_grasp', self._execute_grasp),
            (MoveHandCamera, 'move_hand_camera', self._move_hand_camera),
        ):
            ActionServer(
                self,
                action,
                name,
                execute,
                callback_group=callbacks,
                goal_callback=self._accept_if_idle,
                cancel_callback=lambda _g: CancelResponse.ACCEPT,
            )

    # ---------------------------------------------------------------- state
    def _on_joints(self, msg):
        index = {n: i for i, n in enumerate(msg.name)}
        if not all(n in index for n in self.kinematics.joint_names):
            return
        if len(msg.position) != len(msg.name):
            self.get_logger().warning(
                f'joint_states rejected: {len(msg.name)} names, {len(msg.position)} positions',
                throttle_duration_sec=5.0,
            )
            return
        q = np.array([msg.position[index[n]] for n in self.kinematics.joint_names])
        if not np.all(np.isfinite(q)):
            self.get_logger().warning('joint_states with NaN rejected')
            return
        stamp = seconds(msg.header.stamp)
        with self._joint_lock:
            if self._joint_history and self._joint_history[-1][0] == stamp:
                return  # the same instant again (a paused simulator repeats it)
            self._joint_history.append((stamp, q))
            if all(n in index for n in self.finger_joints):
                self._gap = self.finger_position.opening(
                    sum(msg.position[index[n]] for n in self.finger_joints)
                )

    def _on_wrench(self, msg):
        f = msg.wrench.force
        force = np.array([f.x, f.y, f.z])
        if np.all(np.isfinite(force)):
            with self._joint_lock:
                self._wrench_history.append((seconds(msg.header.stamp), force))

    def contact_guard(self):
        """A check for the coming descent, called with the motion's ``MotionWatch``:
        raises Abort(CONTACT) once a wrist force sample since the last
        check is ``contact_force`` away from the free hand's (its mean over the last
        ``contact_window``), or once the arm stands still in the middle of the motion or,
        after the plan has ended, short of its goal (its driver stopped it: a Panda's
        collision reflex; the force peak may fall between two samples). None when the
        guard is off; Abort(NO_WRENCH) when no wrench arrives."""
        if self.contact_force <= 0:
            return None
        with self._joint_lock:
            history = list(self._wrench_history)
        # the newest samples, by their own stamps: on a busy machine they arrive late
        if not history or history[-1][0] < self.now() - 1.0:
            raise Abort(
                ExecuteGrasp.Result.NO_WRENCH,
                'no wrench in the last second: no descent without the contact guard '
                '(contact_force 0 turns the guard off)',
            )
        free = np.mean(
            [f for t, f in history if t >= history[-1][0] - self.contact_window], axis=0
        )
        checked = [history[-1][0]]

        def check(motion):
            with self._joint_lock:
                new = [f for t, f in self._wrench_history if t > checked[0]]
                if self._wrench_history:
                    checked[0] = self._wrench_history[-1][0]
                joints = list(self._joint_history)
            pushed = max((float(np.linalg.norm(f - free)) for f in new), default=0.0)
            if pushed > self.contact_force:
                raise Abort(
                    ExecuteGrasp.Result.CONTACT, f'descend: contact ({pushed:.0f} N on the wrist)'
                )
            if motion.stopped_short(joints):
                raise Abort(
                    ExecuteGrasp.Result.CONTACT,
                    'descend: the arm stopped short of the goal (its collision reflex)',
                )

        return check

    def wait_for_joints(self, timeout=10.0):
        """True once joint_states arrived (the arm driver may still be starting)."""
        deadline = time.monotonic() + timeout
        while self.joints() is None and time.monotonic() < deadline:
            time.sleep(0.01)
        return self.joints() is not None

    def joints(self):
        with self._joint_lock:
            return self._joint_history[-1][1].copy() if self._joint_history else None

    def _joints_at(self, t):
        with self._joint_lock:
            history = list(self._joint_history)
        if not history:
            return None
        times = [h[0] for h in history]
        k = bisect.bisect_left(times, t)
        candidates = [history[i] for i in (k - 1, k) if 0 <= i < len(history)]
        return min(candidates, key=lambda h: abs(h[0] - t))[1]

    def _on_camera_info(self, msg):
        """The hand camera's pose at the stamp of each hand-camera image (for the vision)."""
        self._publish_pose_at(msg.header.stamp, self.camera_pose_pub, self.mount.camera_pose)

    def _on_side_camera_info(self, msg):
        """The tool pose at the stamp of each side-camera image (for the side view)."""
        self._publish_pose_at(msg.header.stamp, self.tool_pose_pub, lambda p, r: (p, r))

    def _publish_pose_at(self, stamp, publisher, frame):
        """Publish ``frame(tool position, rotation)`` at the joint states nearest ``stamp``."""
        q = self._joints_at(seconds(stamp))
        if q is None:
            return
        position, rotation = frame(*self.kinematics.forward(q))
        pose = PoseStamped()
        pose.header.stamp, pose.header.frame_id = stamp, self.table_frame
        pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = (
            float(v) for v in position
        )
        o = pose.pose.orientation
        o.x, o.y, o.z, o.w = (float(v) for v in grasp_plan.quaternion_from_matrix(rotation))
        publisher.publish(pose)

    def now(self):
        return self.get_clock().now().nanoseconds * 1e-9

    # ---------------------------------------------------------------- waiting
    def _wait(self, done, sim_timeout, goal_handle, what, wall_timeout=None, resend=None):
        """Wait until ``done()``; raise Abort on timeout (sim time, and wall time for a
        stalled clock) or cancel. ``resend()``, if given, is called each time the clock has
        stood still for ``resend_after`` s of wall time while /clock kept coming (a
        simulator paused at that instant: nothing it runs can have missed the command's
        end); it returns whether it sent anything."""
        deadline = self.now() + sim_timeout
        start = time.monotonic()
        wall_deadline = start + (wall_timeout or self.wall_timeout)
        clock, moved = self.now(), start  # the clock, and when it last moved
        while not done():
            if self.now() != clock:
                clock, moved = self.now(), time.monotonic()
            elif (
                resend
                and self.resend_after > 0
                and time.monotonic() - moved > self.resend_after
                and self.clock_source.ticking(within=1.0)
            ):
                moved = time.monotonic()
                if resend():
                    self.get_logger().warning(
                        f'{what}: the clock stood at {clock:.3f} s for '
                        f'{self.resend_after:.1f} s of wall time; the command was sent again'
                    )
            if goal_handle.is_cancel_requested:
                raise Abort(ExecuteGrasp.Result.CANCELED, f'canceled during {what}')
            # a fast sim must not time out what the messages have not had time to do
            late = self.now() > deadline and time.monotonic() - start > self.min_wait
            if late:
                raise Abort(None, f'{what} timed out')
            if time.monotonic() > wall_deadline:
                raise Abort(
                    None,
                    f'{what} timed out after {time.monotonic() - start:.0f} s of wall time, '
                    f'the clock at {self.now():.3f} s ({self.clock_source.stall_report()})',
                )
            time.sleep(0.002)

    def _sleep(self, duration, goal_handle, what, resend=None):
        end = self.now() + duration
        self._wait(lambda: self.now() >= end, duration + 1.0, goal_handle, what, resend=resend)

    def _joint_speed(self):
        with self._joint_lock:
            return grasp_plan.joint_speed(list(self._joint_history)[-2:])

    def move_joints(self, goal_q, goal_handle, what, guard=None, still=0.0):
        """Follow a planned motion to ``goal_q`` (none when the arm already stands there),
        then wait until it has settled and, with ``still``, until it has stood for that
        long; ``guard(watch)`` (the motion's :class:`grasp_plan.MotionWatch`) is called
        while it moves and may raise Abort, which stops the arm where it is."""
        start = self.joints()
        if (
            self.timing.arrived(start, goal_q)
            and self._joint_speed() < self.timing.settle_speed
            and still <= 0
        ):
            return  # already there
        duration = self.timing.duration(start, goal_q)
        msg = self._trajectory(*minimum_jerk(start, goal_q, duration, self.points))
        sent = self.now()
        controller = self._send_trajectory(msg, goal_handle, what)
        watch = (
            None
            if guard is None
            else grasp_plan.MotionWatch(
                sent, duration, start, goal_q, self.contact_window, self.timing.goal_tolerance
            )
        )

        def arrived():
            if guard is not None:
                guard(watch)
            if controller is not None and controller[1].done():
                self._check_controller(controller[1].result(), what)
            q = self.joints()
            ended = controller is None or controller[1].done()
            return ended and self.now() >= sent + duration and self.timing.arrived(q, goal_q)

        def resend():  # only a motion that never began: the arm still at its start
            if not self.timing.arrived(self.joints(), start):
                return False
            self.trajectory_pub.publish(msg)
            return True

        try:
            self._wait(
                arrived,
                duration + self.timeout_margin,
                goal_handle,
                what,
                resend=resend if controller is None else None,
            )
        except Abort as abort:
            self._stop_arm(controller)
            raise Abort(abort.code or ExecuteGrasp.Result.TRAJECTORY_TIMEOUT, str(abort)) from None
        # settled: below settle_speed (by the joint states' own stamps), at most settle_timeout
        ended = self.now()
        self._wait(
            lambda: (
                self._joint_speed() < self.timing.settle_speed
                or self.now() >= ended + self.timing.settle_timeout
            ),
            self.timing.settle_timeout + 1.0,
            goal_handle,
            f'{what} (settling)',
        )
        if still > 0:
            remaining = still - (self.now() - ended)
            self.hold(goal_q, remaining, goal_handle, f'{what} (standing still)')

    def hold(self, goal_q, duration, goal_handle, what):
        """Stand at ``goal_q`` (the last motion's goal) for ``duration`` s of sim time, as a
        trajectory: its first point at time 0 is the controller's setpoint itself (no
        motion on joint_trajectory_controller), the second the same at ``duration``. The
        arm does what it did standing after the motion; the controller knows it is
        commanded (a simulator with pause_when_idle steps on)."""
        if duration <= 0:
            return
        still = [0.0] * len(goal_q)
        msg = self._trajectory((0.0, duration), (goal_q, goal_q), (still, still))
        controller = self._send_trajectory(msg, goal_handle, what)

        def resend():  # standing still: sent again at any time, it changes nothing
            self.trajectory_pub.publish(msg)
            return True

        self._sleep(duration, goal_handle, what, resend=None if controller else resend)

    def _trajectory(self, times, positions, velocities):
        """A JointTrajectory of the arm's joints through ``positions`` (rad) with
        ``velocities`` (rad/s) at ``times`` (s from its start)."""
        msg = JointTrajectory(joint_names=list(self.kinematics.joint_names))
        for t, q, v in zip(times, positions, velocities, strict=True):
            msg.points.append(
                JointTrajectoryPoint(
                    positions=[float(x) for x in q],
                    velocities=[float(x) for x in v],
                    time_from_start=Duration(seconds=float(t)).to_msg(),
                )
            )
        return msg

    def _send_trajectory(self, msg, goal_handle, what):
        """Send a planned motion by ``arm_command``: published (None), or as a
        FollowJointTrajectory goal, accepted ((its handle, the future of its result))."""
        if self.arm_command == 'topic':
            self.trajectory_pub.publish(msg)
            return None
        code = ExecuteGrasp.Result.TRAJECTORY_TIMEOUT
        self._need_server(self.arm, 'trajectory_action', code, what)
        goal = self.trajectory_type.Goal(trajectory=msg)
        goal.goal_tolerance = [
            self.tolerance_type(name=n, position=self.timing.goal_tolerance)
            for n in msg.joint_names
        ]
        goal.goal_time_tolerance = Duration(seconds=self.timeout_margin).to_msg()
        handle = self._goal_accepted(self.arm, goal, goal_handle, what, code)
        return handle, handle.get_result_async()

    @staticmethod
    def _need_server(client, parameter, code, what):
        # the first goal may come before discovery has found the driver's server
        if not client.wait_for_server(timeout_sec=10.0):
            raise Abort(code, f'{what}: no action server at {client.action_name!r} ({parameter})')

    def _goal_accepted(self, client, goal, goal_handle, what, code):
        """Send ``goal`` and wait until its server accepts it: the goal's handle; Abort(code)
        if rejected, Abort(None) if unanswered."""
        sent = client.send_goal_async(goal)
        # the goal handshake is communication: wall time, not the (fast) sim time
        self._wait(sent.done, math.inf, goal_handle, f'{what} (goal)', wall_timeout=10.0)
        handle = sent.result()
        if not handle.accepted:
            raise Abort(code, f'{what}: the goal was rejected')
        return handle

    def _check_controller(self, response, what):
        """Abort on a FollowJointTrajectory goal that did not succeed (aborted, canceled or
        preempted by another client, or an error code): a path violated is the arm stopping
        on contact (its reflex), as the contact guard reads it from the joint states."""
        result = response.result
        if (
            response.status == GoalStatus.STATUS_SUCCEEDED
            and result.error_code == self.trajectory_type.Result.SUCCESSFUL
        ):
            return
        path = result.error_code == self.trajectory_type.Result.PATH_TOLERANCE_VIOLATED
        raise Abort(
            ExecuteGrasp.Result.CONTACT if path else ExecuteGrasp.Result.TRAJECTORY_TIMEOUT,
            f'{what}: the arm controller aborted ({result.error_code}: {result.error_string})',
        )

    def _stop_arm(self, controller):
        """Stop the arm where it is: an empty trajectory on the topic, or the goal canceled
        (joint_trajectory_controller holds the position either way)."""
        if controller is None:
            self.trajectory_pub.publish(
                JointTrajectory(joint_names=list(self.kinematics.joint_names))
            )
        elif not controller[1].done():
            controller[0].cancel_goal_async()

    def command_gripper(self, position, effort, goal_handle, what):
        """Move the fingers to the opening ``position`` (m) with at most ``effort`` (N); the
        gripper's result, its position an opening (m) whatever the driver's meaning of it."""
        code = ExecuteGrasp.Result.GRIPPER_TIMEOUT
        self._need_server(self.gripper, 'gripper_action', code, what)
        goal = self.gripper_type.Goal()
        goal.command.position = self.gripper_position.command(position)
        goal.command.max_effort = float(effort)
        try:
            handle = self._goal_accepted(self.gripper, goal, goal_handle, f'{what} gripper', code)
            result = handle.get_result_async()
            # the gripper decides its own timeout; wait a little longer for its answer
            self._wait(result.done, self.gripper_timeout + 2.0, goal_handle, f'{what} (gripper)')
        except Abort as abort:
            if abort.code == ExecuteGrasp.Result.CANCELED or self._gap is None:
                raise Abort(
                    abort.code or ExecuteGrasp.Result.GRIPPER_TIMEOUT, str(abort)
                ) from None
            # no answer from the gripper: judge it from its joint states, as a driver would
            with self._joint_lock:
                gap = self._gap
            self.get_logger().warning(
                f'{what}: no gripper result; finger gap {gap * 1000:.1f} mm from joint_states'
            )
            return self.gripper_type.Result(
                position=float(gap),
                effort=0.0,
                stalled=gap > position + 0.002,
                reached_goal=abs(gap - position) < 0.002,
            )
        result = result.result().result
        result.position = self.gripper_position.opening(result.position)
        return result

    # ---------------------------------------------------------------- actions
    def _accept_if_idle(self, _goal):
        if self._busy.locked():
            self.get_logger().warning('goal rejected: a motion is already running')
            return GoalResponse.REJECT
        return GoalResponse.ACCEPT

    def _phase(self, trial_id, phase, goal_handle, feedback_type, stamps):
        msg = TrialPhase(trial_id=trial_id, phase=phase)
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.header.frame_id = self.table_frame
        self.phase_pub.publish(msg)
        stamps[phase] = msg.header.stamp
        feedback = feedback_type()
        feedback.phase = phase
        goal_handle.publish_feedback(feedback)

    def _check_goal(self, goal):
        values = [
            goal.grasp.x,
            goal.grasp.y,
            goal.grasp.yaw,
            goal.approach_height,
            goal.grasp_height,
            goal.opening,
            goal.gripper_force,
            goal.lift_height,
            goal.hold_time,
        ]
        if not all(math.isfinite(v) for v in values):
            return 'goal has NaN or infinite values'
        if goal.grasp.header.frame_id not in ('', 'table'):
            return f"grasp frame '{goal.grasp.header.frame_id}' is not the table frame"
        if not 0.0 <= goal.grasp_height < goal.approach_height:
            return 'need 0 <= grasp_height < approach_height'
        if goal.lift_height <= goal.grasp_height or goal.hold_time < 0 or goal.gripper_force < 0:
            return 'need lift_height > grasp_height, hold_time >= 0, gripper_force >= 0'
        return self.envelope.refusal(
            goal.grasp.x,
            goal.grasp.y,
            goal.grasp_height,
            max(goal.approach_height, goal.lift_height),
        )

    def _execute_grasp(self, goal_handle):
        """A goal equal to one already run under the same non-empty trial_id is answered
        with that trial's result, the arm left still: a client whose acceptance or result
        got lost on the way (a loaded machine) sends its goal again, and the grasp must not
        run twice (the part has been moved since). The record is read and written under the
        motion lock, so two copies of one goal cannot both run."""
        goal = goal_handle.request
        with self._busy:
            earlier = self._trials.get(goal.trial_id) if goal.trial_id else None
            if earlier is not None and earlier[0] == goal:
                _, result, status = earlier
                self.get_logger().info(
                    f'execute_grasp {goal.trial_id!r}: sent again; answered with its result'
                )
                if status == GoalStatus.STATUS_SUCCEEDED:
                    goal_handle.succeed()
                else:
                    goal_handle.abort()
                return result
            result = self._run_grasp(goal_handle)
            if goal.trial_id and goal_handle.status != GoalStatus.STATUS_CANCELED:
                self._trials[goal.trial_id] = (goal, result, goal_handle.status)
                while len(self._trials) > 16:
                    self._trials.popitem(last=False)
        return result

    def _run_grasp(self, goal_handle):
        """One grasp trial; the caller holds the motion lock."""
        goal = goal_handle.request
        result = ExecuteGrasp.Result()
        stamps = {}
        P = TrialPhase
        above, opening = None, self.open_position
        try:
            problem = self._check_goal(goal)
            if problem:
                raise Abort(ExecuteGrasp.Result.INVALID_GOAL, problem)
            if not self.wait_for_joints():
                raise Abort(ExecuteGrasp.Result.TRAJECTORY_TIMEOUT, 'no joint_states received')
            try:
                executed_yaw, above, at, lifted = grasp_plan.plan_grasp(
                    self.kinematics,
                    goal.grasp.x,
                    goal.grasp.y,
                    goal.grasp.yaw,
                    goal.approach_height,
                    goal.grasp_height,
                    goal.lift_height,
                    self.joints(),
                )
            except KinematicsError as error:
                raise Abort(ExecuteGrasp.Result.UNREACHABLE, str(error)) from None
            result.executed_yaw = float(executed_yaw)
            opening = goal.opening if goal.opening > 0 else self.open_position

            def phase(ph):
                self._phase(goal.trial_id, ph, goal_handle, ExecuteGrasp.Feedback, stamps)

            phase(P.MOVE_ABOVE)
            self.command_gripper(opening, self.open_effort, goal_handle, 'opening')
            self.move_joints(
                above, goal_handle, 'move above', still=self.timing.still_before_descent
            )
            guard = self.contact_guard()  # NO_WRENCH before the descent starts
            phase(P.DESCEND)
            self.move_joints(
                at, goal_handle, 'descend', guard=guard, still=self.timing.still_before_close
            )
            phase(P.CLOSE)
            closed = self.command_gripper(0.0, goal.gripper_force, goal_handle, 'close')
            result.stalled, result.closed_position = closed.stalled, closed.position
            phase(P.LIFT)  # standing still_before_lift first: the grip view's window
            self.hold(at, self.timing.still_before_lift, goal_handle, 'closed')
            self.move_joints(lifted, goal_handle, 'lift', still=self.timing.still_before_hold)
            phase(P.HOLD)
            self.hold(lifted, goal.hold_time, goal_handle, 'hold')
            phase(P.LOWER)
            self.move_joints(at, goal_handle, 'lower')
            phase(P.OPEN)
            self.command_gripper(opening, self.open_effort, goal_handle, 'open')
            phase(P.RETREAT)
            self.move_joints(above, goal_handle, 'retreat')
            phase(P.DONE)
            self.get_logger().info(
                f'execute_grasp {goal.trial_id!r}: done (stalled {result.stalled}, '
                f'gap {result.closed_position * 1000:.1f} mm)'
            )
            result.result_code, result.message = (
                ExecuteGrasp.Result.SUCCEEDED,
                'every phase ran',
            )
            goal_handle.succeed()
        except Abort as abort:
            code = ExecuteGrasp.Result.TRAJECTORY_TIMEOUT if abort.code is None else abort.code
            result.result_code, result.message = code, str(abort)
            self._phase(goal.trial_id, P.ABORTED, goal_handle, ExecuteGrasp.Feedback, stamps)
            if above is not None and code != ExecuteGrasp.Result.CANCELED:
                result.message += '; ' + self._back_off(above, opening, goal_handle)
            if code == ExecuteGrasp.Result.CANCELED:
                result.message += '; ' + self._canceled_state(stamps)
            self.get_logger().warning(f'execute_grasp {goal.trial_id!r}: {result.message}')
            if abort.code == ExecuteGrasp.Result.CANCELED:
                goal_handle.canceled()
            else:
                goal_handle.abort()
        zero = rclpy.time.Time().to_msg()
        result.phase_stamps = [stamps.get(k, zero) for k in range(P.ABORTED + 1)]
        return result

    def _canceled_state(self, stamps):
        """What a canceled trial leaves, for its result: the arm stopped where it was (the
        motion under way canceled, the controller holding the position), the gripper as its
        last command left it; closed on a part between the close and the open (it may hold
        the part), so that the operator or the next goal knows what to expect."""
        P = TrialPhase
        with self._joint_lock:
            gap = self._gap
        fingers = 'finger gap unknown' if gap is None else f'finger gap {gap * 1000:.1f} mm'
        closed = P.CLOSE in stamps and P.OPEN not in stamps
        gripper = 'fingers closed: the part may be held' if closed else 'fingers open'
        return f'left: the arm stopped where it was, {gripper} ({fingers})'

    def _back_off(self, above, opening, goal_handle):
        """After a motion stopped half-way (fingers on a part or on the table), open and go
        back to the pose above the grasp, so that the next motion starts free."""
        try:
            self.command_gripper(opening, self.open_effort, goal_handle, 'backing off (open)')
            self.move_joints(above, goal_handle, 'backing off')
        except Abort as abort:
            return f'backing off failed: {abort}'
        return 'backed off to the pose above the grasp'

    def _move_hand_camera(self, goal_handle):
        goal = goal_handle.request
        result = MoveHandCamera.Result()
        with self._busy:
            try:
                values = [goal.view.x, goal.view.y, goal.view.yaw, goal.height]
                if not all(math.isfinite(v) for v in values) or goal.height <= 0:
                    raise Abort(
                        ExecuteGrasp.Result.INVALID_GOAL, 'view needs finite values and height > 0'
                    )
                outside = self.envelope.refusal(goal.view.x, goal.view.y, goal.height, goal.height)
                if outside:
                    raise Abort(ExecuteGrasp.Result.INVALID_GOAL, f'view: {outside}')
                if not self.wait_for_joints():
                    raise Abort(ExecuteGrasp.Result.TRAJECTORY_TIMEOUT, 'no joint_states received')
                try:
                    q = grasp_plan.solve_view(
                        self.kinematics,
                        self.mount,
                        goal.view.x,
                        goal.view.y,
                        goal.height,
                        goal.view.yaw,
                        self.joints(),
                    )
                except KinematicsError as error:
                    raise Abort(ExecuteGrasp.Result.UNREACHABLE, str(error)) from None
                self.move_joints(q, goal_handle, 'move camera')
                position, rotation = self.mount.camera_pose(
                    *self.kinematics.forward(self.joints())
                )
                result.camera_pose.header.stamp = self.get_clock().now().to_msg()
                result.camera_pose.header.frame_id = self.table_frame
                p = result.camera_pose.pose
                p.position.x, p.position.y, p.position.z = (float(v) for v in position)
                p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w = (
                    float(v) for v in grasp_plan.quaternion_from_matrix(rotation)
                )
                result.success, result.message = True, 'camera in place'
                goal_handle.succeed()
            except Abort as abort:
                result.success, result.message = False, str(abort)
                if abort.code == ExecuteGrasp.Result.CANCELED:
                    result.message += '; left: the arm stopped where it was'
                    goal_handle.canceled()
                else:
                    goal_handle.abort()
        return result


def main(args=None):
    node_main.entry(
        GraspExecutor,
        args=args,
        threads=4,
        fatal=(ValueError, KinematicsError),
        side_nodes=lambda node: [node.intake],
    )


if __name__ == '__main__':
    main()
