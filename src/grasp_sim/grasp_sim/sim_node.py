"""sim_node: the pybullet cell behind the interfaces of real ROS 2 drivers.

Publishes /clock, joint_states, force_torque_sensor_broadcaster/wrench,
hand_camera/{image_raw,camera_info,depth/image_raw}, side_camera/...; follows
arm_controller/joint_trajectory and serves arm_controller/follow_joint_trajectory (as
joint_trajectory_controller does); serves the gripper_controller/gripper_cmd action and the
sim-only services sim/{spawn,remove,reset}_object, sim/get_object_state (ground truth,
for tests and evaluation) and sim/list_objects. Physics runs in the main thread; ROS
callbacks run in an executor thread and touch the simulator only under a lock.

With ``pause_when_idle`` > 0 the physics stops once nothing has been commanded (a
trajectory counts until ``motion_watch`` past its planned end while the arm has not
arrived), everything has been at rest for that long (sim time; ``cell_sim.IdleWatch``) and
each streaming camera has published a frame since: the clock stops, /clock and
joint_states repeat the stopped instant every 0.1 s of wall time (for a subscriber that
joins late), the wrench stops, triggered cameras still render, and the next command (a
trajectory, a gripper goal, a spawn, remove or reset) steps it on.
``sim/paused`` (std_msgs/Bool, latched) says which.
"""

import collections
import math
import os
import sys
import threading
import time

import rclpy
from ament_index_python.packages import get_package_share_directory
from builtin_interfaces.msg import Time
from geometry_msgs.msg import WrenchStamped
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, JointState
from std_msgs.msg import Bool
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory

from grasp_common import interfaces, node_main, parameters
from grasp_common.parameters import Parameter
from grasp_common.stamps import seconds
from grasp_executor.grasp_plan import quaternion_from_matrix
from grasp_msgs.srv import GetObjectState, ListObjects, RemoveObject, ResetObject, SpawnObject
from grasp_sim.cell_sim import (
    CellSim,
    GripperWatch,
    IdleWatch,
    SimConfig,
    SimError,
    TrajectoryWatch,
    next_due,
)

PAUSED_REPEAT = 0.1  # s of wall time: a paused simulator repeats /clock and joint_states


def to_time(t):
    sec = int(math.floor(t))
    return Time(sec=sec, nanosec=int(round((t - sec) * 1e9)) % 1000000000)


def fill_pose(pose, position, rotation):
    pose.position.x, pose.position.y, pose.position.z = (float(v) for v in position)
    q = quaternion_from_matrix(rotation)
    pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = (
        float(v) for v in q
    )


GIL_SWITCH_INTERVAL = 0.0002  # s of wall time: how soon a waiting ROS thread gets the GIL


class SimLock:
    """A lock the physics loop hands over to waiting callbacks after each step."""

    def __init__(self):
        self._lock = threading.Lock()
        self._waiters = collections.deque()

    def __enter__(self):
        self._waiters.append(None)
        self._lock.acquire()
        self._waiters.pop()
        return self

    def __exit__(self, *exc):
        self._lock.release()
        return False

    def yield_to_waiters(self):
        while self._waiters:
            time.sleep(0.0001)


class TrajectoryGoal:
    """A FollowJointTrajectory goal in progress, decided in the physics loop
    (``cell_sim.TrajectoryWatch``)."""

    def __init__(self, watch):
        self.watch = watch
        self.done = threading.Event()
        self.outcome = None  # (outcome, why) of TrajectoryWatch.update


class GripperGoal:
    """A gripper goal in progress, decided in the physics loop (``cell_sim.GripperWatch``)."""

    def __init__(self, target, max_effort, start_time, timeout):
        self.watch = GripperWatch(target, start_time, timeout)
        self.max_effort = max_effort
        self.done = threading.Event()
        self.result = None
        self.canceled = False


def image_message(header, encoding, pixels):
    """A sensor_msgs/Image of a (height, width[, channels]) array, row-major, little-endian."""
    height, width = pixels.shape[:2]
    return Image(
        header=header,
        height=height,
        width=width,
        encoding=encoding,
        is_bigendian=0,
        step=pixels[0].nbytes,
        data=pixels.tobytes(),
    )


_D = SimConfig()


def _camera_parameters(name, camera):
    return (
        Parameter(f'{name}.width', camera.width, 'image width', 'px', 8, 4096),
        Parameter(f'{name}.height', camera.height, 'image height', 'px', 8, 4096),
        Parameter(
            f'{name}.vertical_fov', camera.vertical_fov, 'vertical field of view', 'rad', 0.01, 3.0
        ),
        Parameter(
            f'{name}.noise_std', camera.noise_std, 'Gaussian sensor noise', 'grey levels', 0.0
        ),
        Parameter(f'{name}.rate', camera.rate, 'of sim time; 0: only on trigger', 'Hz', 0.0),
    )


PARAMETERS = (
    interfaces.action_type_parameter('GripperCommand', 'server'),
    interfaces.action_type_parameter('FollowJointTrajectory', 'server'),
    *interfaces.gripper_position_parameters('server'),
    Parameter('seed', _D.seed, 'seed of every random draw (poses, sensor noise)', '', 0),
    Parameter('time_step', _D.time_step, 'of sim time per physics step', 's', 1e-4, 0.05),
    Parameter('solver_iterations', _D.solver_iterations, 'contact solver iterations', '', 1),
    Parameter('real_time_factor', 0.0, 'sim s per wall s; 0: as fast as possible', '', 0.0),
    Parameter(
        'pause_when_idle',
        0.0,
        'of sim time with no command and everything at rest, after which the physics '
        'pauses until the next command; 0: never (with motion_watch, it must cover every '
        'wait in sim time a client makes with no command running)',
        's',
        0.0,
    ),
    Parameter(
        'motion_watch',
        0.0,
        "of sim time after a trajectory's planned end that count as motion for "
        'pause_when_idle while the arm has not arrived (motion_watch_tolerance): the '
        "executor watches the joint states 0.3 s past a motion's end for an arm stopped "
        'short of its goal',
        's',
        0.0,
    ),
    Parameter(
        'motion_watch_tolerance',
        0.01,
        "joint error within which the arm has arrived at its trajectory's last point (the "
        "executor's goal_tolerance)",
        'rad',
        0.0,
    ),
    Parameter(
        'rest_tolerance',
        1e-4,
        'a world whose joints and objects move less than this in pause_when_idle is at rest',
        'm, rad',
        1e-9,
    ),
    Parameter('arm_urdf', '', "the arm's URDF; empty: pybullet_data's Franka Panda"),
    Parameter(
        'reflex_force',
        _D.reflex_force,
        'a moving arm stops when the contact forces on hand and fingers sum to more '
        '(collision reflex); 0: off',
        'N',
        0.0,
    ),
    Parameter('gripper.max_force', _D.gripper_max_force, 'per finger', 'N', 0.0),
    Parameter('gripper.speed', _D.gripper_speed, 'of finger gap', 'm/s', 1e-4),
    Parameter('gripper.finger_friction', _D.finger_friction, 'Coulomb coefficient', '', 0.0),
    Parameter('gripper_timeout', 5.0, 'of sim time a gripper goal may take', 's', 0.0),
    Parameter(
        'trajectory.goal_tolerance',
        0.02,
        'joint error at the end of a FollowJointTrajectory goal that sets none',
        'rad',
        0.0,
    ),
    Parameter(
        'trajectory.goal_time',
        1.0,
        'of sim time after its end a FollowJointTrajectory goal that sets none may take to '
        'reach its tolerance; 0: no limit',
        's',
        0.0,
    ),
    Parameter('ft.noise_force', _D.ft_noise_force, 'std of the force noise', 'N', 0.0),
    Parameter('ft.noise_torque', _D.ft_noise_torque, 'std of the torque noise', 'N m', 0.0),
    Parameter('ft.bias_force', _D.ft_bias_force, 'force bias', 'N'),
    Parameter('ft.bias_torque', _D.ft_bias_torque, 'torque bias', 'N m'),
    Parameter('table_frame', 'table', 'frame of the table (= world)'),
    Parameter('ft_frame', 'ft_sensor', 'frame of the wrist F/T sensor'),
    Parameter(
        'ft_rate',
        100.0,
        "of sim time: the wrench topic (a 100 Hz controller manager's broadcaster)",
        'Hz',
        1.0,
    ),
    Parameter(
        'clock_rate',
        100.0,
        'of sim time: /clock (every node with use_sim_time takes each message)',
        'Hz',
        1.0,
    ),
    Parameter('joint_state_rate', 100.0, 'of sim time: joint_states', 'Hz', 1.0),
    Parameter('publish_depth', True, 'publish depth images too'),
    Parameter('catalog_file', '', 'object catalog; empty: the package one'),
    Parameter(
        'object_dirs',
        [],
        "directories URDF objects may be loaded from; empty: pybullet_data's and the "
        "package's objects",
        element=str,
    ),
    Parameter(
        'extra_object_dirs',
        [],
        'directories URDF objects may be loaded from besides object_dirs (./cell learn adds '
        "its URDF objects' here)",
        element=str,
    ),
    Parameter('spawn_x', _D.spawn_x, 'range of random x', 'm'),
    Parameter('spawn_y', _D.spawn_y, 'range of random y', 'm'),
    Parameter('hand_camera.xyz', _D.hand_camera_xyz, 'optical frame in the tool frame', 'm'),
    Parameter('hand_camera.rpy', _D.hand_camera_rpy, 'optical frame in the tool frame', 'rad'),
    *_camera_parameters('hand_camera', _D.hand_camera),
    Parameter('side_camera.eye', _D.side_camera_eye, 'fixed side camera position', 'm'),
    Parameter('side_camera.target', _D.side_camera_target, 'a point on its optical axis', 'm'),
    *_camera_parameters('side_camera', _D.side_camera),
)
_CONFIG_NAMES = {
    'gripper.max_force': 'gripper_max_force',
    'gripper.speed': 'gripper_speed',
    'gripper.finger_friction': 'finger_friction',
    'ft.noise_force': 'ft_noise_force',
    'ft.noise_torque': 'ft_noise_torque',
    'ft.bias_force': 'ft_bias_force',
    'ft.bias_torque': 'ft_bias_torque',
    'hand_camera.xyz': 'hand_camera_xyz',
    'hand_camera.rpy': 'hand_camera_rpy',
    'side_camera.eye': 'side_camera_eye',
    'side_camera.target': 'side_camera_target',
}


class SimNode(Node):
    def __init__(self):
        super().__init__('sim')
        values = parameters.declare(self, PARAMETERS)
        types = interfaces.chosen_action_types(values)
        self.gripper_type, gripper_package = types['GripperCommand']
        self.trajectory_type, trajectory_package = types['FollowJointTrajectory']
        self.config = self._config(values)
        self.real_time_factor = values['real_time_factor']
        self.idle = IdleWatch(values['pause_when_idle'], values['rest_tolerance'])
        self.motion_watch = values['motion_watch']
        self.motion_watch_tolerance = values['motion_watch_tolerance']
        self._commanded = False  # a command came since the loop last looked (under the lock)
        self._wake = threading.Event()  # a command or a trigger for a paused loop
        self.paused = False
        self._repeated = 0.0  # wall time a paused simulator last repeated its state
        self.table_frame = values['table_frame']
        self.ft_frame = values['ft_frame']
        self.ft_rate = values['ft_rate']
        self.clock_rate = values['clock_rate']
        self.joint_state_rate = values['joint_state_rate']
        self.publish_depth = values['publish_depth']
        self.gripper_timeout = values['gripper_timeout']
        self.goal_tolerance = values['trajectory.goal_tolerance']
        self.goal_time = values['trajectory.goal_time']
        self._trajectory_goal = None
        self.gripper_position = interfaces.gripper_position(values)
        self.lock = SimLock()
        self.sim = CellSim(self.config)
        self.get_logger().info(
            f'cell simulated: {len(self.sim.catalog)} catalog objects, step '
            f'{self.config.time_step * 1000:.2f} ms, seed {self.config.seed}; gripper action '
            f'{gripper_package}/action/GripperCommand, arm action '
            f'{trajectory_package}/action/FollowJointTrajectory'
        )
        self._gripper_goal = None
        self._callbacks = ReentrantCallbackGroup()
        sensor_qos = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)
        self.clock_pub = self.create_publisher(Clock, '/clock', 10)
        self.paused_pub = self.create_publisher(
            Bool, 'sim/paused', QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        )
        self.paused_pub.publish(Bool(data=False))
        self.joint_pub = self.create_publisher(JointState, 'joint_states', 10)
        self.wrench_pub = self.create_publisher(
            WrenchStamped, 'force_torque_sensor_broadcaster/wrench', 200
        )
        self.cameras = {}
        for name, camera, frame in (
            ('hand_camera', self.config.hand_camera, 'hand_camera_optical_frame'),
            ('side_camera', self.config.side_camera, 'side_camera_optical_frame'),
        ):
            self.cameras[name] = dict(
                config=camera,
                frame=frame,
                next=0.0,  # s of sim time: the next streamed frame is due
                last=-math.inf,  # s of sim time: the last streamed frame
                triggers=collections.deque(),
                image=self.create_publisher(Image, f'{name}/image_raw', sensor_qos),
                info=self.create_publisher(CameraInfo, f'{name}/camera_info', sensor_qos),
                depth=self.create_publisher(Image, f'{name}/depth/image_raw', sensor_qos),
            )
            self.create_service(
                Trigger,
                f'{name}/trigger',
                lambda request, response, n=name: self._trigger(n, response),
                callback_group=self._callbacks,
            )
        self.create_subscription(
            JointTrajectory,
            'arm_controller/joint_trajectory',
            self._on_trajectory,
            10,
            callback_group=self._callbacks,
        )
        for action, name, execute, accept in (
            (
                self.trajectory_type,
                'arm_controller/follow_joint_trajectory',
                self._trajectory_execute,
                self._trajectory_goal_callback,
            ),
            (
                self.gripper_type,
                'gripper_controller/gripper_cmd',
                self._gripper_execute,
                self._gripper_goal_callback,
            ),
        ):
            ActionServer(
                self,
                action,
                name,
                execute,
                goal_callback=accept,
                cancel_callback=lambda _g: CancelResponse.ACCEPT,
                callback_group=self._callbacks,
            )
        for srv, name, handler in (
            (SpawnObject, 'sim/spawn_object', self._spawn),
            (RemoveObject, 'sim/remove_object', self._remove),
            (ResetObject, 'sim/reset_object', self._reset),
            (GetObjectState, 'sim/get_object_state', self._object_state),
            (ListObjects, 'sim/list_objects', self._list),
        ):
            self.create_service(srv, name, handler, callback_group=self._callbacks)

    # ------------------------------------------------------------- parameters
    def close(self):
        self.sim.close()

    @staticmethod
    def _config(values):
        import pybullet_data

        share = get_package_share_directory('grasp_sim')
        renamed = {_CONFIG_NAMES.get(name, name): value for name, value in values.items()}
        c = parameters.build(SimConfig, renamed)
        c.arm_urdf = values['arm_urdf'] or _D.arm_urdf
        c.catalog_file = values['catalog_file'] or os.path.join(share, 'objects', 'catalog.yaml')
        c.object_dirs = tuple(
            values['object_dirs'] or (pybullet_data.getDataPath(), os.path.join(share, 'objects'))
        ) + tuple(values['extra_object_dirs'])
        for name, camera in (('hand_camera', c.hand_camera), ('side_camera', c.side_camera)):
            for field in ('width', 'height', 'vertical_fov', 'noise_std', 'rate'):
                setattr(camera, field, values[f'{name}.{field}'])
        return c

    # ------------------------------------------------------------ the loop
    def run(self):
        """Step the physics and publish, until shutdown."""
        self._reflexes_logged = len(self.sim.reflexes)
        wall_start, sim_start = time.monotonic(), self.sim.time
        # This loop holds the GIL but for pybullet's steps. The ROS threads (services, the
        # gripper action, the trajectory subscription) get it at the next switch: Python's
        # default 5 ms would cost them tens of ms of sim time at full speed. A sleep(0)
        # after each step gave it to them too, but made the loop give up its core to the
        # other nodes' processes at every step (measured: docs/results/profile/).
        sys.setswitchinterval(GIL_SWITCH_INTERVAL)
        published = {}  # stream -> (sim time it was last published at, next due)
        while rclpy.ok():
            node_main.beat('loop')
            with self.lock:
                paused = self._pause_or_step(published)
            if paused:
                self._wake.wait(0.01)
                self._wake.clear()
                wall_start, sim_start = None, None  # paced from where it steps on
                continue
            self.lock.yield_to_waiters()
            if wall_start is None:
                wall_start, sim_start = time.monotonic(), self.sim.time
            if self.real_time_factor > 0:
                ahead = (self.sim.time - sim_start) / self.real_time_factor - (
                    time.monotonic() - wall_start
                )
                if ahead > 0:
                    time.sleep(ahead)

    def _quiet(self):
        """Nothing commanded since the last look, and no goal or motion running."""
        commanded, self._commanded = self._commanded, False
        return not (
            commanded
            or self._gripper_goal is not None
            or self._trajectory_goal is not None
            or self.sim.motion_planned(self.motion_watch, self.motion_watch_tolerance)
        )

    def _streamed_since_idle(self):
        """Whether every streaming camera has published a frame since the world first
        might have paused (``pause_when_idle`` into its rest): a client of a streaming
        camera waits in sim time for an image of the arm at rest, which a paused simulator
        never makes."""
        since = self.idle.quiet_since + self.idle.pause_after
        return all(
            cam['config'].rate <= 0 or cam['last'] >= since - 1e-9 for cam in self.cameras.values()
        )

    def _pause_or_step(self, published):
        """One pass of the loop under the lock: a physics step and what it publishes, or,
        paused, only the triggered images; True when paused."""
        now = self.sim.time
        idle = self.idle.update(now, self._quiet(), self.sim.rest_state)
        if idle and not self.paused:
            idle = self._streamed_since_idle()
        if idle:
            if not self.paused:  # the streams' last samples at the time the clock stops at
                self.paused = True
                self._publish_streams(now, published, force=True)
                self.paused_pub.publish(Bool(data=True))
                self._repeated = time.monotonic()
            elif time.monotonic() - self._repeated >= PAUSED_REPEAT:
                # for a subscriber that joins a paused simulator (its driver is up, the arm
                # stands): the same instant again; a consumer drops a repeated stamp
                self._repeated = time.monotonic()
                stamp = to_time(now)
                self.clock_pub.publish(Clock(clock=stamp))
                self._publish_joints(stamp)
            self._publish_cameras(now, None, streaming=False)
            return True
        if self.paused:
            self.paused = False
            self.paused_pub.publish(Bool(data=False))
        self.sim.step()
        now = self.sim.time
        self._check_gripper(now)
        self._check_trajectory(now)
        if len(self.sim.reflexes) > self._reflexes_logged:
            self._reflexes_logged = len(self.sim.reflexes)
            self.get_logger().warning(
                f'collision reflex: the arm stopped, {self.sim.reflexes[-1][1]:.0f} N on the hand'
            )
        stamp = self._publish_streams(now, published)
        self._publish_cameras(now, stamp, streaming=True)
        return False

    def _publish_streams(self, now, published, force=False):
        """/clock, wrench and joint states, each at its rate of sim time: at the first step
        at or after each multiple of its period (``cell_sim.next_due``), and with ``force``
        now, unless it was published at ``now``. Returns the stamp made, or None (made only
        for a step that publishes: most steps do not)."""
        stamp = None
        for name, rate, publish in (
            ('clock', self.clock_rate, lambda t: self.clock_pub.publish(Clock(clock=t))),
            ('wrench', self.ft_rate, self._publish_wrench),
            ('joints', self.joint_state_rate, self._publish_joints),
        ):
            last, due = published.get(name, (None, -math.inf))
            on_time = now + 1e-9 >= due
            if on_time or (force and now > last + 1e-9):
                if on_time:
                    due = next_due(due, now, 1.0 / rate)
                published[name] = (now, due)
                stamp = stamp or to_time(now)
                publish(stamp)
        return stamp

    def _publish_cameras(self, now, stamp, streaming):
        for name, cam in self.cameras.items():
            due = streaming and cam['config'].rate > 0 and now + 1e-9 >= cam['next']
            if due or cam['triggers']:
                if due:  # on the grid of its period, as the other streams
                    cam['next'] = next_due(cam['next'], now, 1.0 / cam['config'].rate)
                    cam['last'] = now
                stamp = stamp or to_time(now)
                self._publish_camera(name, cam, stamp)
                while cam['triggers']:
                    cam['triggers'].popleft().set()

    def _command(self):
        """A command came (under the lock): a paused simulator steps on."""
        self._commanded = True
        self._wake.set()

    def _publish_wrench(self, stamp):
        force, torque = self.sim.wrench()
        msg = WrenchStamped()
        msg.header.stamp, msg.header.frame_id = stamp, self.ft_frame
        msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z = (float(v) for v in force)
        msg.wrench.torque.x, msg.wrench.torque.y, msg.wrench.torque.z = (float(v) for v in torque)
        self.wrench_pub.publish(msg)

    def _publish_joints(self, stamp):
        names, positions, velocities, efforts = self.sim.joint_state()
        msg = JointState(
            name=names,
            position=[float(v) for v in positions],
            velocity=[float(v) for v in velocities],
            effort=[float(v) for v in efforts],
        )
        msg.header.stamp = stamp
        self.joint_pub.publish(msg)

    def _publish_camera(self, name, cam, stamp):
        image = (
            self.sim.render_hand_camera()
            if name == 'hand_camera'
            else self.sim.render_side_camera()
        )
        config = cam['config']
        fx, fy, cx, cy = config.intrinsics()
        info = CameraInfo(
            width=config.width,
            height=config.height,
            distortion_model='plumb_bob',
            d=[0.0] * 5,
            k=[fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0],
            r=[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
            p=[fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0],
        )
        info.header.stamp, info.header.frame_id = stamp, cam['frame']
        cam['image'].publish(image_message(info.header, 'rgb8', image.rgb))
        cam['info'].publish(info)
        if self.publish_depth:
            depth = image.depth.astype('<f4')
            cam['depth'].publish(image_message(info.header, '32FC1', depth))

    def _trigger(self, name, response):
        """Software trigger: one image at the next physics step (as trigger-mode cameras do)."""
        done = threading.Event()
        self.cameras[name]['triggers'].append(done)
        self._wake.set()  # a paused simulator renders it too
        response.success = done.wait(10.0)
        response.message = 'image published' if response.success else 'timed out'
        return response

    # ------------------------------------------------------------ the arm
    def _on_trajectory(self, msg):
        if not msg.points:
            with self.lock:  # an empty trajectory stops the arm where it is
                self.sim.stop()
                self._command()
            return
        try:
            with self.lock:
                self._command()
                self._follow(msg)
        except (SimError, ValueError, TypeError, IndexError) as error:
            self.get_logger().error(f'trajectory rejected: {error}')

    def _follow(self, msg):
        """Start a trajectory_msgs/JointTrajectory (under the lock); SimError if it cannot be."""
        times = [seconds(p.time_from_start) for p in msg.points]
        positions = [list(p.positions) for p in msg.points]
        velocities = [list(p.velocities) for p in msg.points]
        has_velocities = all(len(v) == len(msg.joint_names) for v in velocities)
        start = seconds(msg.header.stamp)
        self.sim.follow(
            list(msg.joint_names),
            times,
            positions,
            velocities if has_velocities else None,
            start_time=start if start > 0 else None,
        )

    def _trajectory_goal_callback(self, goal):
        if not goal.trajectory.points:
            self.get_logger().error('trajectory goal rejected: no points')
            return GoalResponse.REJECT
        if goal.multi_dof_trajectory.points:
            self.get_logger().error('trajectory goal rejected: the arm has no multi-DOF joints')
            return GoalResponse.REJECT
        return GoalResponse.ACCEPT

    def _tolerances(self, tolerances, default):
        """Per arm joint (the simulator's order), a goal's position tolerance (a
        JointTolerance list) or ``default``: 0 in a goal means the default, a negative one
        no limit."""
        chosen = {n: default for n in self.config.arm_joints}
        for t in tolerances:
            if t.name in chosen and t.position != 0:
                chosen[t.name] = t.position if t.position > 0 else math.inf
        return [chosen[n] for n in self.config.arm_joints]

    def _trajectory_execute(self, goal_handle):
        request = goal_handle.request
        Result = self.trajectory_type.Result
        goal_time = seconds(request.goal_time_tolerance) or self.goal_time
        names = list(request.trajectory.joint_names)
        if sorted(names) != sorted(self.config.arm_joints):
            why = f'joints {names} are not the arm joints {list(self.config.arm_joints)}'
            self.get_logger().error(f'trajectory goal aborted: {why}')
            goal_handle.abort()
            return Result(error_code=Result.INVALID_JOINTS, error_string=why)
        with self.lock:
            self._command()
            try:
                self._follow(request.trajectory)
            except (SimError, ValueError, TypeError, IndexError) as error:
                self.get_logger().error(f'trajectory goal aborted: {error}')
                goal_handle.abort()
                return Result(error_code=Result.INVALID_GOAL, error_string=str(error))
            watch = TrajectoryWatch(
                self.sim.trajectory,
                self.config.arm_joints,
                self._tolerances(request.goal_tolerance, self.goal_tolerance),
                goal_time,
                len(self.sim.reflexes),
                self._tolerances(request.path_tolerance, math.inf),
            )
            goal = self._trajectory_goal = TrajectoryGoal(watch)
        feedback = self.trajectory_type.Feedback(joint_names=list(self.config.arm_joints))
        while not goal.done.wait(0.05):
            if goal_handle.is_cancel_requested:
                with self.lock:
                    if self._trajectory_goal is goal:
                        self.sim.stop()  # hold where it is, as the controller does
                        self._trajectory_goal = None
                goal_handle.canceled()
                return Result(error_code=Result.SUCCESSFUL, error_string='canceled')
            with self.lock:
                now, actual = self.sim.time, self.sim.arm_positions()
                desired = watch.trajectory.sample(now)[0]
            feedback.header.stamp = to_time(now)
            feedback.actual.positions = [float(q) for q in actual]
            feedback.desired.positions = [float(q) for q in desired]
            feedback.error.positions = [float(d - q) for d, q in zip(desired, actual, strict=True)]
            goal_handle.publish_feedback(feedback)
            if not rclpy.ok():
                break
        outcome, why = goal.outcome or ('preempted', 'shutting down')
        if outcome == 'succeeded':
            goal_handle.succeed()
            return Result(error_code=Result.SUCCESSFUL)
        goal_handle.abort()
        code = {
            'path': Result.PATH_TOLERANCE_VIOLATED,
            'goal': Result.GOAL_TOLERANCE_VIOLATED,
        }.get(outcome, Result.SUCCESSFUL)  # preempted: aborted, as the controller reports it
        return Result(error_code=code, error_string=why)

    def _check_trajectory(self, now):
        goal = self._trajectory_goal
        if goal is None:
            return
        outcome = goal.watch.update(
            now, self.sim.trajectory, self.sim.arm_positions, len(self.sim.reflexes)
        )
        if outcome is not None:
            if outcome[0] in ('path', 'goal') and self.sim.trajectory is goal.watch.trajectory:
                self.sim.stop()  # an aborted goal: the controller holds the arm where it is
            goal.outcome = outcome
            self._trajectory_goal = None
            goal.done.set()

    # ------------------------------------------------------------ the gripper
    def _gripper_goal_callback(self, goal):
        command = goal.command
        if not (math.isfinite(command.position) and math.isfinite(command.max_effort)):
            self.get_logger().error('gripper goal rejected: NaN or infinite values')
            return GoalResponse.REJECT
        return GoalResponse.ACCEPT

    def _gripper_execute(self, goal_handle):
        command = goal_handle.request.command
        with self.lock:
            self._command()
            if self._gripper_goal is not None:
                self._gripper_goal.canceled = True
                self._gripper_goal.done.set()
            opening = self.gripper_position.opening(command.position)
            target = self.sim.command_gripper(opening, command.max_effort)
            goal = GripperGoal(target, command.max_effort, self.sim.time, self.gripper_timeout)
            self._gripper_goal = goal
        feedback = self.gripper_type.Feedback()
        while not goal.done.wait(0.02):
            if goal_handle.is_cancel_requested:
                with self.lock:
                    gap = self.sim.gripper_state()[0]
                    self.sim.command_gripper(gap, command.max_effort)  # hold where it is
                    self._gripper_goal = None
                goal_handle.canceled()
                return self._gripper_result(gap, 0.0, False, False)
            with self.lock:
                gap, _, effort = self.sim.gripper_state()
            feedback.position = self.gripper_position.command(gap)
            feedback.effort = float(effort)
            goal_handle.publish_feedback(feedback)
            if not rclpy.ok():
                break
        result = goal.result or self._gripper_result(0.0, 0.0, False, False)
        if goal.canceled:
            goal_handle.abort()
        elif result.reached_goal or result.stalled:
            goal_handle.succeed()
        else:
            goal_handle.abort()
        return result

    def _gripper_result(self, position, effort, stalled, reached):
        return self.gripper_type.Result(
            position=self.gripper_position.command(position),
            effort=float(effort),
            stalled=bool(stalled),
            reached_goal=bool(reached),
        )

    def _check_gripper(self, now):
        goal = self._gripper_goal
        if goal is None:
            return
        done = goal.watch.update(now, *self.sim.gripper_state(), self.sim.gripper_force_limit)
        if done is not None:
            goal.result = self._gripper_result(*done)
            self._gripper_goal = None
            goal.done.set()

    # ------------------------------------------------------------ services
    def _spawn(self, request, response):
        pose = None if request.random_pose else (request.pose.x, request.pose.y, request.pose.yaw)
        try:
            with self.lock:
                self._command()
                response.object_id = self.sim.spawn(request.name, pose)
            response.success, response.message = True, f'spawned {request.name}'
        except SimError as error:
            response.success, response.message = False, str(error)
            self.get_logger().warning(f'spawn_object: {error}')
        return response

    def _remove(self, request, response):
        try:
            with self.lock:
                self._command()
                self.sim.remove(request.object_id)
            response.success, response.message = True, f'removed {request.object_id}'
        except SimError as error:
            response.success, response.message = False, str(error)
        return response

    def _reset(self, request, response):
        pose = None if request.random_pose else (request.pose.x, request.pose.y, request.pose.yaw)
        try:
            with self.lock:
                self._command()
                x, y, yaw = self.sim.place(request.object_id, pose)
            response.pose.header.frame_id = self.table_frame
            response.pose.x, response.pose.y, response.pose.yaw = x, y, yaw
            response.success, response.message = True, f'reset {request.object_id}'
        except SimError as error:
            response.success, response.message = False, str(error)
        return response

    def _object_state(self, request, response):
        try:
            with self.lock:
                state = self.sim.object_state(request.object_id)
                stamp = to_time(self.sim.time)
        except SimError as error:
            response.success, response.message = False, str(error)
            return response
        response.success, response.name = True, state['name']
        response.pose.header.stamp, response.pose.header.frame_id = stamp, self.table_frame
        p, q = state['position'], state['orientation']
        (
            response.pose.pose.position.x,
            response.pose.pose.position.y,
            response.pose.pose.position.z,
        ) = (float(v) for v in p)
        o = response.pose.pose.orientation
        o.x, o.y, o.z, o.w = (float(v) for v in q)
        com = state['center_of_mass']
        response.center_of_mass.x, response.center_of_mass.y, response.center_of_mass.z = (
            float(v) for v in com
        )
        lin, ang = state['linear_velocity'], state['angular_velocity']
        response.twist.linear.x, response.twist.linear.y, response.twist.linear.z = (
            float(v) for v in lin
        )
        response.twist.angular.x, response.twist.angular.y, response.twist.angular.z = (
            float(v) for v in ang
        )
        response.mass = float(state['mass'])
        response.touching_table, response.touching_gripper = (
            state['touching_table'],
            state['touching_gripper'],
        )
        return response

    def _list(self, request, response):
        with self.lock:
            response.catalog = sorted(self.sim.catalog)
            response.object_ids = list(self.sim.objects)
            response.object_names = [o.name for o in self.sim.objects.values()]
        return response


def main(args=None):
    node_main.entry(SimNode, args=args, threads=4, fatal=(SimError, ValueError), loop=SimNode.run)


if __name__ == '__main__':
    main()
