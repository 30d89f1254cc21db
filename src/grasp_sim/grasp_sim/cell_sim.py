"""The simulated cell: pybullet contact dynamics of a table, an arm with a parallel
gripper, a wrist force/torque sensor, a hand camera, a side camera and objects.

No rclpy import: ``sim_node`` wraps this class in the interfaces of real ROS 2 drivers,
and tests drive it directly (deterministic for a seed, without DDS timing). Frames: the
table frame is the world frame (z up, the table top at z = 0, the arm's base at the
origin). Units are SI and radians.
"""

import dataclasses
import math
import os
import tempfile

import numpy as np
import pybullet as pb
import pybullet_data

from grasp_executor.grasp_plan import CameraMount
from grasp_executor.trajectory import JointTrajectory
from grasp_sim import catalog as catalog_module

PANDA_URDF = os.path.join(pybullet_data.getDataPath(), 'franka_panda', 'panda.urdf')
CULL_MARGIN = 0.02  # m around a link's collision box before a camera leaves it out
PLACE_GAP = 5e-4  # m: a placed part this far above the table is lowered onto it


class SimError(RuntimeError):
    """A request the simulator cannot carry out; the message is for the caller."""


@dataclasses.dataclass
class CameraConfig:
    width: int = 320
    height: int = 240
    vertical_fov: float = 0.785398  # rad (45 deg)
    near: float = 0.02  # m
    far: float = 2.0  # m
    noise_std: float = 2.0  # grey levels of Gaussian sensor noise
    rate: float = 5.0  # Hz of sim time

    def intrinsics(self):
        """``(fx, fy, cx, cy)`` in pixels, matching the rendering projection.

        pybullet's TinyRenderer samples each pixel at its corner, not its centre, and
        flips the rows: the principal point is (w/2, h/2 - 1), not ((w-1)/2, (h-1)/2)
        (measured: half a pixel on each axis, which is 0.3 mm at 0.4 m).
        """
        fy = (self.height / 2.0) / math.tan(self.vertical_fov / 2.0)
        return fy, fy, self.width / 2.0, self.height / 2.0 - 1.0


@dataclasses.dataclass
class SimConfig:
    seed: int = 0
    # s; pybullet's default 1/240 s measured against it and not adopted:
    # docs/results/profile/physics_240/
    time_step: float = 1.0 / 480.0
    solver_iterations: int = 100
    position_gain: float = 0.1  # pybullet POSITION_CONTROL gains
    velocity_gain: float = 1.0
    gravity: float = 9.81  # m/s^2
    arm_urdf: str = PANDA_URDF
    arm_joints: tuple = tuple(f'panda_joint{i}' for i in range(1, 8))
    home_positions: tuple = (0.0, -0.5, 0.0, -2.2, 0.0, 1.7, 0.785)  # rad
    finger_joints: tuple = ('panda_finger_joint1', 'panda_finger_joint2')
    ft_sensor_joint: str = 'panda_hand_joint'  # fixed joint flange -> hand
    hand_link: str = 'panda_hand'
    gripper_max_force: float = 70.0  # N per finger (Franka Hand, continuous)
    gripper_max_opening: float = 0.08  # m
    gripper_speed: float = 0.1  # m/s of gap
    finger_coupling_stiffness: float = 2000.0  # N/m of finger asymmetry
    finger_coupling_damping: float = 20.0  # N s/m
    finger_friction: float = 0.8
    finger_spinning_friction: float = 0.002  # m (torsional friction)
    ft_noise_force: float = 0.005  # N (std)
    ft_noise_torque: float = 0.0002  # N m (std)
    ft_bias_force: tuple = (0.0, 0.0, 0.0)  # N
    ft_bias_torque: tuple = (0.0, 0.0, 0.0)  # N m
    # the arm's collision reflex (a Panda stops itself when its external-force estimate
    # passes a threshold): a moving arm stops where it is once the contact forces on the
    # hand and fingers sum to this much more than when the motion began; 0: off
    reflex_force: float = 30.0  # N
    table_friction: float = 0.5
    table_rgba: tuple = (0.35, 0.37, 0.40, 1.0)
    spawn_x: tuple = (0.45, 0.60)  # m, random poses lie in this box
    spawn_y: tuple = (-0.10, 0.10)
    object_dirs: tuple = ()  # directories URDFs may be loaded from
    catalog_file: str = ''
    hand_camera: CameraConfig = dataclasses.field(
        default_factory=lambda: CameraConfig(width=640, height=480)
    )
    tool_link: str = 'panda_grasptarget'  # between the finger pads
    # hand camera optical frame (z along the view, x right, y down) in the tool frame
    hand_camera_xyz: tuple = CameraMount.xyz  # the executor's mount: one home
    hand_camera_rpy: tuple = CameraMount.rpy
    side_camera: CameraConfig = dataclasses.field(default_factory=lambda: CameraConfig(rate=2.0))
    side_camera_eye: tuple = (0.5, -0.55, 0.20)  # m
    side_camera_target: tuple = (0.5, 0.0, 0.15)  # m
    # a camera's image leaves out the arm's links that lie wholly outside its view (the same
    # pixels: TinyRenderer transforms and clips every triangle it is given; the Panda's
    # meshes cost a fifth of a hand-camera frame at a view pose, and more than half of a
    # side-camera frame with the arm out of its view)
    cull_unseen_links: bool = True


def rotation_matrix(quaternion):
    return np.array(pb.getMatrixFromQuaternion(quaternion)).reshape(3, 3)


@dataclasses.dataclass
class Image:
    stamp: float  # s of sim time
    rgb: np.ndarray  # (h, w, 3) uint8
    depth: np.ndarray  # (h, w) float32, m along the optical axis
    camera_position: np.ndarray
    camera_rotation: np.ndarray  # optical frame in the table frame


@dataclasses.dataclass
class SpawnedObject:
    object_id: str
    name: str
    body: int
    inertial_position: tuple  # COM in the link frame
    inertial_orientation: tuple


class GripperWatch:
    """When a gripper goal is done, by the rule of the gripper's controller (the simulator's
    GripperCommand action, and the in-process trial): the gap within 1 mm of the target
    (reached), or the fingers still for 0.05 s (after a 0.1 s start) with the effort above
    0.8 of the force limit (stalled on a part), or still for 0.05 s after 0.5 s, or
    ``timeout`` s (sim time) gone."""

    def __init__(self, target, start_time, timeout):
        self.target, self.start_time, self.deadline = target, start_time, start_time + timeout
        self.still_since = None

    def update(self, now, gap, speed, effort, limit):
        """None while the goal runs; then ``(gap, effort, stalled, reached)``."""
        reached = abs(gap - self.target) < 0.001
        if (
            abs(speed) <= 0.002 and now - self.start_time > 0.1
        ):  # the fingers need a moment to start
            self.still_since = now if self.still_since is None else self.still_since
        else:
            self.still_since = None
        still = self.still_since is not None and now - self.still_since > 0.05
        stalled = still and not reached and effort > 0.8 * limit
        if reached or stalled or (still and now - self.start_time > 0.5) or now > self.deadline:
            return gap, effort, stalled, reached
        return None


class TrajectoryWatch:
    """When a FollowJointTrajectory goal is done, by joint_trajectory_controller's rule: once
    its trajectory has ended, every joint within its goal tolerance (``tolerances``, rad; inf
    for none) of its last point, or past ``goal_time`` s after the end (0: no limit) a goal
    tolerance violated. While it runs, a joint farther than its path tolerance
    (``path_tolerances``, rad; None or inf: none) from where the trajectory wants it, or a
    collision reflex that stopped the arm, violated its path. A trajectory that another one
    (a new goal, the topic, a stop) replaced is preempted."""

    def __init__(
        self, trajectory, joint_names, tolerances, goal_time, reflexes, path_tolerances=None
    ):
        self.trajectory, self.joint_names = trajectory, list(joint_names)
        self.goal = trajectory.positions[-1].copy()
        self.tolerances = np.asarray(tolerances, dtype=float)
        self.deadline = trajectory.end_time + goal_time if goal_time > 0 else math.inf
        self.reflexes = reflexes
        path = np.full(len(self.joint_names), math.inf)
        if path_tolerances is not None:
            path = np.asarray(path_tolerances, dtype=float)
        self.path_tolerances = path if np.any(np.isfinite(path)) else None

    def _worst(self, error, tolerances):
        k = int(np.argmax(error - tolerances))
        return f'{self.joint_names[k]} {error[k]:.4f} rad (tolerance {tolerances[k]:.4f})'

    def update(self, now, trajectory, positions, reflexes):
        """None while the goal runs; then ``(outcome, why)``: outcome 'succeeded', 'path'
        or 'goal' (its tolerance violated) or 'preempted'. ``trajectory``: the one the arm
        follows now; ``positions()``: the arm's joint positions, read once it has ended (and
        while it runs, with path tolerances)."""
        if reflexes > self.reflexes:
            return 'path', 'collision reflex: the arm stopped itself'
        if trajectory is not self.trajectory:
            return 'preempted', 'replaced by another trajectory'
        if now < self.trajectory.end_time:
            if self.path_tolerances is not None:
                wanted = self.trajectory.sample(now)[0]
                error = np.abs(np.asarray(positions(), dtype=float) - wanted)
                if np.any(error > self.path_tolerances):
                    return 'path', f'{self._worst(error, self.path_tolerances)} off its path'
            return None
        error = np.abs(np.asarray(positions(), dtype=float) - self.goal)
        if np.all(error <= self.tolerances):
            return 'succeeded', ''
        if now > self.deadline:
            return 'goal', (
                f'{self._worst(error, self.tolerances)} from its goal '
                f'{now - self.trajectory.end_time:.2f} s after the end'
            )
        return None


def sensor_noise(rgb, rng, std):
    """``rgb`` (uint8) with Gaussian sensor noise of ``std`` grey levels, rounded and
    clipped to 0..255; one float64 ``rng.normal`` draw per channel value.

    Worked in place on the draw: the same sums, to the bit, as
    ``rgb.astype(np.float32) + draw`` (every grey level is exact in both types), without
    that formula's three image-sized temporaries."""
    noisy = rng.normal(0, std, rgb.shape)
    noisy += rgb
    np.rint(noisy, out=noisy)
    np.clip(noisy, 0, 255, out=noisy)
    return noisy.astype(np.uint8)


def next_due(due, now, period):
    """When a stream of ``period`` s (sim time) that was due at ``due`` and published at the
    step at ``now`` is due next: at the next multiple of its period, so that a stream whose
    period is no multiple of the physics step keeps its rate (100 Hz over 240 Hz steps:
    published 12.5 and 8.3 ms apart, 100 a second); a period after ``now`` when a step
    longer than a period passed that multiple (samples are dropped, not bunched)."""
    due += period
    return due if due > now + 1e-9 else now + period


class IdleWatch:
    """When a simulator may stop stepping: once nothing has been commanded and nothing has
    moved more than ``tolerance`` (m or rad, any coordinate of the world's state) for
    ``pause_after`` s of sim time (0: never). A simulator paused this way still renders,
    answers and takes commands; the next command steps it on.

    Stepping a world at rest only advances the clock. While the other nodes of a learning
    cell compute (vision, learners, the store) the simulator stepped on at full speed
    through many times the sim time the motions between two trials take (measured:
    docs/results/profile/), physics that cost a core and sensor streams that every
    subscriber took in. Every wait in sim time a client makes with no command running
    must count as not quiet, or lie within ``pause_after``: the executor commands its
    still times and holds as trajectories (``GraspExecutor.hold``), waits for the arm to
    settle (it is then not at rest) and, after a motion's planned end, watches the joint
    states 0.3 s more for an arm stopped short of its goal (the simulator node counts
    that as motion: its ``motion_watch``, ``CellSim.motion_planned``).

    Rest is judged by displacement, not by speed: a part resting on the table can report
    a steady angular speed of a few mrad/s (the contact solver's) while its pose stays the
    same to 1e-9."""

    def __init__(self, pause_after, tolerance=1e-4):
        self.pause_after, self.tolerance = pause_after, tolerance
        self.quiet_since = None  # sim time since which nothing moved and nothing came
        self._reference = None  # the state then

    def update(self, now, quiet, state=None):
        """True when the simulator may pause at sim time ``now``. ``quiet``: no command
        came since the last update and none runs; ``state()``: the world's coordinates
        (joint positions, object poses), called only when quiet."""
        if self.pause_after <= 0 or not quiet:
            self.quiet_since = self._reference = None
            return False
        current = np.asarray(state(), dtype=float) if state is not None else np.zeros(0)
        if (
            self.quiet_since is None
            or current.shape != self._reference.shape
            or (current.size and float(np.max(np.abs(current - self._reference))) > self.tolerance)
        ):
            self.quiet_since, self._reference = now, current
        return now - self.quiet_since >= self.pause_after - 1e-9


class CellSim:
    """One pybullet world; every method runs in the caller's thread (guard it with a lock)."""

    def __init__(self, config=None):
        self.config = config or SimConfig()
        c = self.config
        self._rng = np.random.default_rng(c.seed)
        self._client = pb.connect(pb.DIRECT)
        self._pb = dict(physicsClientId=self._client)
        pb.resetSimulation(**self._pb)
        # Pyramid (not cone) friction: with cone friction, pybullet's joint reaction forces
        # miss up to half of a torque that friction transmits about a contact normal, and
        # the wrist sensor would under-read the hold torque of an off-centre grasp.
        pb.setPhysicsEngineParameter(
            fixedTimeStep=c.time_step,
            numSolverIterations=c.solver_iterations,
            deterministicOverlappingPairs=1,
            enableConeFriction=0,
            **self._pb,
        )
        pb.setGravity(0, 0, -c.gravity, **self._pb)
        self.time = 0.0
        self._steps = 0
        self._build_table()
        self._build_arm()
        self.catalog = {}
        self._urdf_cache = tempfile.mkdtemp(prefix='grasp_sim_catalog_')
        if c.catalog_file:
            self.catalog = catalog_module.load(c.catalog_file)
        self.object_dirs = [os.path.realpath(d) for d in c.object_dirs] + [self._urdf_cache]
        self.objects = {}
        self._next_object = 1

    # ----------------------------------------------------------------- world
    def _build_table(self):
        c = self.config
        shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=[0.6, 0.5, 0.025], **self._pb)
        visual = pb.createVisualShape(
            pb.GEOM_BOX, halfExtents=[0.6, 0.5, 0.025], rgbaColor=list(c.table_rgba), **self._pb
        )
        self.table = pb.createMultiBody(
            0, shape, visual, basePosition=[0.45, 0, -0.025], **self._pb
        )
        pb.changeDynamics(self.table, -1, lateralFriction=c.table_friction, **self._pb)

    def _build_arm(self):
        c = self.config
        if not os.path.isfile(c.arm_urdf):
            raise SimError(f'arm URDF {c.arm_urdf} not found')
        self.arm = pb.loadURDF(
            c.arm_urdf,
            [0, 0, 0],
            useFixedBase=True,
            flags=pb.URDF_USE_INERTIA_FROM_FILE,
            **self._pb,
        )
        self._joint_index = {}
        self._link_index = {}
        self.joint_limits = {}
        for j in range(pb.getNumJoints(self.arm, **self._pb)):
            info = pb.getJointInfo(self.arm, j, **self._pb)
            self._joint_index[info[1].decode()] = j
            self._link_index[info[12].decode()] = j
            self.joint_limits[info[1].decode()] = (info[8], info[9], info[10])
        missing = [
            n
            for n in (*c.arm_joints, *c.finger_joints, c.ft_sensor_joint)
            if n not in self._joint_index
        ]
        missing += [n for n in (c.hand_link, c.tool_link) if n not in self._link_index]
        if missing:
            raise SimError(f'arm URDF lacks the joints/links {missing}')
        self.arm_joints = [self._joint_index[n] for n in c.arm_joints]
        self.finger_joints = [self._joint_index[n] for n in c.finger_joints]
        self.joint_names = list(c.arm_joints) + list(c.finger_joints)
        self._ft_joint = self._joint_index[c.ft_sensor_joint]
        self._hand = self._link_index[c.hand_link]
        parents = {
            j: pb.getJointInfo(self.arm, j, **self._pb)[16]
            for j in range(pb.getNumJoints(self.arm, **self._pb))
        }

        def below_sensor(j):
            while j >= 0 and j != self._ft_joint:
                j = parents[j]
            return j == self._ft_joint

        self._hand_links = frozenset(j for j in parents if below_sensor(j))
        self.reflexes = []  # (sim time, N) of every collision reflex
        self._reflex_base = 0.0  # N of contact when the current motion began
        pb.enableJointForceTorqueSensor(self.arm, self._ft_joint, True, **self._pb)
        for j in self.arm_joints + self.finger_joints:
            pb.changeDynamics(self.arm, j, linearDamping=0, angularDamping=0, **self._pb)
        for j in self.finger_joints:
            pb.changeDynamics(
                self.arm,
                j,
                lateralFriction=c.finger_friction,
                spinningFriction=c.finger_spinning_friction,
                **self._pb,
            )
        for j, q in zip(self.arm_joints, c.home_positions, strict=True):
            pb.resetJointState(self.arm, j, q, **self._pb)
        half = c.gripper_max_opening / 2.0
        for j in self.finger_joints:
            pb.resetJointState(self.arm, j, half, **self._pb)
        # the arm's controller gains and effort limits, as lists once: the control is set at
        # every physics step
        efforts = [self.joint_limits[n][2] or 87.0 for n in c.arm_joints]
        self._arm_gains = dict(
            forces=efforts,
            positionGains=[c.position_gain] * len(efforts),
            velocityGains=[c.velocity_gain] * len(efforts),
        )
        self._arm_target = np.array(c.home_positions, dtype=float)
        self._arm_velocity = np.zeros(len(self.arm_joints))
        self.trajectory = None
        self._planned_until = 0.0  # s: the planned end of the last trajectory followed
        self._planned_goal = None  # its last point (rad, the arm joints)
        self._gripper_target = c.gripper_max_opening
        self._gripper_force = c.gripper_max_force
        self._apply_arm_control()
        self._apply_gripper_control()
        # link -> rgba, of the links a camera may leave out: those with a collision shape,
        # whose box bounds them
        self._arm_visuals = {
            v[1]: list(v[7])
            for v in pb.getVisualShapeData(self.arm, **self._pb)
            if pb.getCollisionShapeData(self.arm, v[1], **self._pb)
        }

    # --------------------------------------------------------------- stepping
    def step(self):
        self._apply_gripper_control()
        if self.trajectory is not None:
            self._arm_target, self._arm_velocity = self.trajectory.sample(
                self.time + self.config.time_step
            )
            self._apply_arm_control()
        pb.stepSimulation(**self._pb)
        self._steps += 1
        self.time = self._steps * self.config.time_step
        if (
            self.config.reflex_force > 0
            and self.trajectory is not None
            and self.time < self.trajectory.end_time
        ):
            # against the contact the motion started in: a motion out of a contact (after
            # a stop, the hand still pressing) must not be stopped by it
            force = np.linalg.norm(self.hand_contact_force())
            if force > self.config.reflex_force + self._reflex_base:
                self.stop()
                self._planned_until = math.inf  # a fault: no pause until the next motion
                self.reflexes.append((self.time, float(force)))

    def motion_planned(self, watch=0.0, tolerance=None):
        """True until the planned end of the last trajectory followed, even when an empty
        trajectory stopped it early (a client that watches the joint states for the arm
        stopping short of its goal needs them until then), and after a collision reflex
        until the next trajectory (a client may wait out its own timeout in sim time).

        Then ``watch`` s (sim time) more while the arm stands farther than ``tolerance``
        (rad, any joint; None: wherever it stands) from that trajectory's last point: a
        client may watch that long for an arm stopped short; one that has arrived has
        nothing left to watch for."""
        if self.trajectory is None:
            return False
        if self.time < self._planned_until:
            return True
        if self.time >= self._planned_until + watch:
            return False
        if tolerance is None or self._planned_goal is None:
            return True
        q = self.arm_positions().tolist()
        return max(abs(a - b) for a, b in zip(q, self._planned_goal, strict=True)) > tolerance

    def rest_state(self):
        """The world's coordinates for telling rest from motion: the arm and finger joint
        positions (rad, m), then each object's position (m) and orientation quaternion."""
        joints = pb.getJointStates(self.arm, self.arm_joints + self.finger_joints, **self._pb)
        state = [j[0] for j in joints]
        for obj in self.objects.values():
            position, orientation = pb.getBasePositionAndOrientation(obj.body, **self._pb)
            state.extend(position)
            state.extend(orientation)
        return state

    def stop(self):
        """Hold the arm where it is (what an empty trajectory means to
        joint_trajectory_controller)."""
        q = self.arm_positions()
        self.trajectory = JointTrajectory(self.time, q, [0.0], [q])

    def hand_contact_force(self):
        """The sum of the contact forces on the hand and fingers (N, world frame): what
        the arm's external-force estimate sees; a squeeze between the fingers cancels."""
        # in plain floats, summed in numpy's order: this runs at every step of a motion
        x = y = z = 0.0
        for cp in pb.getContactPoints(bodyA=self.arm, **self._pb):
            if cp[3] in self._hand_links:
                n, d1, d2 = cp[7], cp[11], cp[13]  # normal, friction directions
                f, f1, f2 = cp[9], cp[10], cp[12]
                x += f * n[0] + f1 * d1[0] + f2 * d2[0]
                y += f * n[1] + f1 * d1[1] + f2 * d2[1]
                z += f * n[2] + f1 * d1[2] + f2 * d2[2]
        return np.array([x, y, z])

    def _apply_arm_control(self):
        pb.setJointMotorControlArray(
            self.arm,
            self.arm_joints,
            pb.POSITION_CONTROL,
            targetPositions=self._arm_target.tolist(),
            targetVelocities=self._arm_velocity.tolist(),
            **self._arm_gains,
            **self._pb,
        )

    def _apply_gripper_control(self):
        """The gripper's own controller: a force-limited velocity servo on each finger
        towards half the target gap, and a coupling between the fingers.

        The coupling stands in for the mechanism that makes a parallel gripper's jaws
        move symmetrically; it acts between hand and fingers (joint forces), so the
        wrist sensor sees it as internal, as on a real hand.
        """
        c = self.config
        (q0, v0, *_), (q1, v1, *_) = pb.getJointStates(self.arm, self.finger_joints, **self._pb)
        half = self._gripper_target / 2.0
        speed = c.gripper_speed / 2.0
        pb.setJointMotorControlArray(
            self.arm,
            self.finger_joints,
            pb.VELOCITY_CONTROL,
            targetVelocities=[min(max((half - q) * 20.0, -speed), speed) for q in (q0, q1)],
            forces=[self._gripper_force] * 2,
            **self._pb,
        )
        asymmetry, asymmetry_rate = q0 - q1, v0 - v1
        coupling = (
            -c.finger_coupling_stiffness * asymmetry - c.finger_coupling_damping * asymmetry_rate
        )
        pb.setJointMotorControlArray(
            self.arm,
            self.finger_joints,
            pb.TORQUE_CONTROL,
            forces=[coupling / 2.0, -coupling / 2.0],
            **self._pb,
        )

    # ---------------------------------------------------------------- the arm
    def joint_state(self):
        """``(names, positions, velocities, efforts)`` of the arm and finger joints."""
        states = pb.getJointStates(self.arm, self.arm_joints + self.finger_joints, **self._pb)
        return (
            list(self.joint_names),
            [s[0] for s in states],
            [s[1] for s in states],
            [s[3] for s in states],
        )

    def arm_positions(self):
        return np.array([s[0] for s in pb.getJointStates(self.arm, self.arm_joints, **self._pb)])

    def follow(self, joint_names, times, positions, velocities=None, start_time=None):
        """Start a joint trajectory (joint_trajectory_controller semantics)."""
        order = list(self.config.arm_joints)
        if sorted(joint_names) != sorted(order):
            raise SimError(f'trajectory joints {list(joint_names)} are not the arm joints {order}')
        perm = [list(joint_names).index(n) for n in order]
        if any(len(p) != len(order) for p in positions):
            raise SimError(f'every trajectory point needs {len(order)} positions, one per joint')
        if velocities is not None and any(len(v) not in (0, len(order)) for v in velocities):
            raise SimError(f'trajectory velocities must be empty or {len(order)} per point')
        if not np.all(np.isfinite(np.asarray(positions, dtype=float))):
            raise SimError('trajectory positions must be finite')
        positions = np.asarray(positions, dtype=float)[:, perm] if len(positions) else positions
        if velocities is not None and len(velocities):
            velocities = np.asarray(velocities, dtype=float)[:, perm]
        else:
            velocities = None
        for k, name in enumerate(order):
            low, high, _ = self.joint_limits[name]
            if len(positions) and (
                np.any(positions[:, k] < low - 1e-6) or np.any(positions[:, k] > high + 1e-6)
            ):
                raise SimError(
                    f'trajectory leaves the limits of {name} [{low:.3f}, {high:.3f}] rad'
                )
        try:
            self.trajectory = JointTrajectory(
                self.time if start_time is None else start_time,
                self.arm_positions(),
                times,
                positions,
                velocities,
            )
        except ValueError as error:
            raise SimError(str(error)) from None
        self._planned_until = self.trajectory.end_time
        self._planned_goal = self.trajectory.positions[-1].tolist()
        self._reflex_base = float(np.linalg.norm(self.hand_contact_force()))

    def command_gripper(self, gap, max_effort):
        """Drive both fingers towards a gap (m) with at most ``max_effort`` N each."""
        c = self.config
        if not (math.isfinite(gap) and math.isfinite(max_effort)):
            raise SimError('gripper command has NaN or infinite values')
        self._gripper_target = min(max(gap, 0.0), c.gripper_max_opening)
        self._gripper_force = (
            c.gripper_max_force if max_effort <= 0 else min(max_effort, c.gripper_max_force)
        )
        self._apply_gripper_control()
        return self._gripper_target

    def gripper_state(self):
        """``(gap, gap_velocity, effort)``: effort is the mean finger force, N."""
        states = pb.getJointStates(self.arm, self.finger_joints, **self._pb)
        gap = sum(s[0] for s in states)
        speed = sum(s[1] for s in states)
        effort = sum(abs(s[3]) for s in states) / len(states)
        return gap, speed, effort

    @property
    def gripper_target(self):
        return self._gripper_target

    @property
    def gripper_force_limit(self):
        return self._gripper_force

    def link_pose(self, link_name):
        state = pb.getLinkState(
            self.arm, self._link_index[link_name], computeForwardKinematics=True, **self._pb
        )
        return np.array(state[4]), rotation_matrix(state[5])

    def wrench(self):
        """``(force, torque)`` measured by the wrist sensor, in the sensor (hand) frame.

        The wrench the hand, fingers and whatever they hold exert on the flange, with
        the configured bias and Gaussian noise.
        """
        c = self.config
        r = pb.getJointState(self.arm, self._ft_joint, **self._pb)[2]
        # one draw of six: the same numbers as two normal(0, std, 3) draws, at half the cost
        n = self._rng.standard_normal(6).tolist()
        # in plain floats, each the array formula's operations in its order: this runs at
        # every step of an in-process trial
        bf, bt, sf, st = c.ft_bias_force, c.ft_bias_torque, c.ft_noise_force, c.ft_noise_torque
        force = [-r[0] + bf[0] + sf * n[0], -r[1] + bf[1] + sf * n[1], -r[2] + bf[2] + sf * n[2]]
        torque = [-r[3] + bt[0] + st * n[3], -r[4] + bt[1] + st * n[4], -r[5] + bt[2] + st * n[5]]
        return np.array(force), np.array(torque)

    # ---------------------------------------------------------------- cameras
    def _unseen_arm_links(self, camera, position, rotation):
        """The arm's links whose collision box, widened by CULL_MARGIN, lies wholly outside
        the camera's view frustum (behind its near plane, beyond its far plane or beside one
        of its four sides). The visual meshes lie within the collision hulls of the Panda's
        URDF; the margin covers what a mesh may stick out."""
        tan_y = math.tan(camera.vertical_fov / 2.0)
        tan_x = tan_y * camera.width / camera.height
        unseen = []
        for link in self._arm_visuals:
            low, high = pb.getAABB(self.arm, link, **self._pb)
            low, high = np.subtract(low, CULL_MARGIN), np.add(high, CULL_MARGIN)
            corners = np.array(
                [
                    (x, y, z)
                    for x in (low[0], high[0])
                    for y in (low[1], high[1])
                    for z in (low[2], high[2])
                ]
            )
            x, y, z = ((corners - position) @ rotation).T  # optical frame: z along the view
            if (
                np.all(z < camera.near)
                or np.all(z > camera.far)
                or np.all(x > tan_x * z)
                or np.all(x < -tan_x * z)
                or np.all(y > tan_y * z)
                or np.all(y < -tan_y * z)
            ):
                unseen.append(link)
        return unseen

    def _camera_image(self, camera, position, rotation):
        view = np.eye(4)
        # OpenGL camera: x right, y up, looking along -z; optical frame: y down, z forward
        gl_rotation = rotation @ np.diag([1.0, -1.0, -1.0])
        view[:3, :3] = gl_rotation.T
        view[:3, 3] = -gl_rotation.T @ position
        projection = pb.computeProjectionMatrixFOV(
            math.degrees(camera.vertical_fov),
            camera.width / camera.height,
            camera.near,
            camera.far,
        )
        unseen = (
            self._unseen_arm_links(camera, position, rotation)
            if self.config.cull_unseen_links
            else []
        )
        for link in unseen:  # a transparent visual is not drawn
            colour = self._arm_visuals[link]
            pb.changeVisualShape(self.arm, link, rgbaColor=colour[:3] + [0.0], **self._pb)
        try:
            _, _, rgba, depth_buffer, _ = pb.getCameraImage(
                camera.width,
                camera.height,
                viewMatrix=view.T.flatten().tolist(),
                projectionMatrix=projection,
                renderer=pb.ER_TINY_RENDERER,
                flags=pb.ER_NO_SEGMENTATION_MASK,
                shadow=0,
                lightDirection=[0.3, 0.2, 1.0],
                **self._pb,
            )
        finally:
            for link in unseen:
                pb.changeVisualShape(self.arm, link, rgbaColor=self._arm_visuals[link], **self._pb)
        rgb = np.asarray(rgba, dtype=np.uint8).reshape(camera.height, camera.width, 4)[:, :, :3]
        if camera.noise_std > 0:
            rgb = sensor_noise(rgb, self._rng, camera.noise_std)
        d = np.asarray(depth_buffer, dtype=np.float32).reshape(camera.height, camera.width)
        depth = camera.far * camera.near / (camera.far - (camera.far - camera.near) * d)
        return Image(self.time, rgb, depth.astype(np.float32), position, rotation)

    def hand_camera_pose(self):
        c = self.config
        tool_position, tool_rotation = self.link_pose(c.tool_link)
        mount = rotation_matrix(pb.getQuaternionFromEuler(c.hand_camera_rpy))
        return tool_position + tool_rotation @ np.array(c.hand_camera_xyz), tool_rotation @ mount

    def render_hand_camera(self):
        position, rotation = self.hand_camera_pose()
        return self._camera_image(self.config.hand_camera, position, rotation)

    def side_camera_pose(self):
        c = self.config
        eye, target = np.array(c.side_camera_eye), np.array(c.side_camera_target)
        z = (target - eye) / np.linalg.norm(target - eye)
        x = np.cross(z, [0, 0, 1.0])
        x /= np.linalg.norm(x)
        return eye, np.column_stack([x, np.cross(z, x), z])

    def render_side_camera(self):
        position, rotation = self.side_camera_pose()
        return self._camera_image(self.config.side_camera, position, rotation)

    # ---------------------------------------------------------------- objects
    def _urdf_for(self, name):
        if name in self.catalog:
            path = os.path.join(self._urdf_cache, f'{name}.urdf')
            if not os.path.exists(path):
                with open(path, 'w') as out:
                    out.write(catalog_module.object_urdf(self.catalog[name]))
            return path, self.catalog[name].friction()
        if not name.endswith('.urdf'):
            raise SimError(
                f"unknown object '{name}': not in the catalog ({', '.join(sorted(self.catalog))}) "
                'and not a .urdf path'
            )
        path = os.path.realpath(name)
        if not any(os.path.commonpath([path, d]) == d for d in self.object_dirs):
            raise SimError(f'{name} is outside the allowed object directories {self.object_dirs}')
        if not os.path.isfile(path):
            raise SimError(f'URDF file {name} not found')
        return path, None

    def random_pose(self):
        c = self.config
        return (
            float(self._rng.uniform(*c.spawn_x)),
            float(self._rng.uniform(*c.spawn_y)),
            float(self._rng.uniform(-math.pi, math.pi)),
        )

    def spawn(self, name, pose=None):
        """Put an object on the table at ``(x, y, yaw)`` (random if None); returns its id."""
        path, friction = self._urdf_for(name)
        try:
            body = pb.loadURDF(path, [0, 0, 1.0], flags=pb.URDF_USE_INERTIA_FROM_FILE, **self._pb)
        except pb.error:
            raise SimError(f'pybullet could not load the URDF {name}') from None
        if friction is not None:
            pb.changeDynamics(
                body, -1, lateralFriction=friction[0], spinningFriction=friction[1], **self._pb
            )
        info = pb.getDynamicsInfo(body, -1, **self._pb)
        object_id = f'{os.path.basename(name).removesuffix(".urdf")}_{self._next_object}'
        self._next_object += 1
        obj = SpawnedObject(object_id, name, body, info[3], info[4])
        self.objects[object_id] = obj
        self.place(object_id, pose)
        return object_id

    def _object(self, object_id):
        if object_id not in self.objects:
            raise SimError(f"no object with id '{object_id}'")
        return self.objects[object_id]

    def place(self, object_id, pose=None):
        """Put an object at rest on the table at ``(x, y, yaw)``; returns the pose used."""
        obj = self._object(object_id)
        x, y, yaw = self.random_pose() if pose is None else pose
        if not all(math.isfinite(v) for v in (x, y, yaw)):
            raise SimError('pose has NaN or infinite values')
        orientation = pb.getQuaternionFromEuler([0, 0, yaw])
        self._set_link_pose(obj, [x, y, 0.5], orientation)
        low, high = (box[2] for box in pb.getAABB(obj.body, -1, **self._pb))
        z = 0.5 - low + 1e-4
        self._set_link_pose(obj, [x, y, z], orientation)
        # a compound of meshes has a loose box (its children's boxes turned into the
        # inertial frame): lower it by the gap the contact query measures to the table
        reach = high - low + 0.01
        gap = min(
            (c[8] for c in pb.getClosestPoints(obj.body, self.table, reach, **self._pb)),
            default=0.0,
        )
        if gap > PLACE_GAP:
            self._set_link_pose(obj, [x, y, z - gap + 1e-4], orientation)
        pb.resetBaseVelocity(obj.body, [0, 0, 0], [0, 0, 0], **self._pb)
        return x, y, yaw

    def _set_link_pose(self, obj, position, orientation):
        com_position, com_orientation = pb.multiplyTransforms(
            position, orientation, obj.inertial_position, obj.inertial_orientation
        )
        pb.resetBasePositionAndOrientation(obj.body, com_position, com_orientation, **self._pb)

    def remove(self, object_id):
        obj = self._object(object_id)
        pb.removeBody(obj.body, **self._pb)
        del self.objects[object_id]

    def object_pose(self, object_id):
        """Ground truth (tests and evaluation only): ``(position, orientation)`` of the
        object's link frame in the table frame, as tuples (xyz m, xyzw quaternion)."""
        obj = self._object(object_id)
        com_position, com_orientation = pb.getBasePositionAndOrientation(obj.body, **self._pb)
        inv_position, inv_orientation = pb.invertTransform(
            obj.inertial_position, obj.inertial_orientation
        )
        return pb.multiplyTransforms(com_position, com_orientation, inv_position, inv_orientation)

    def object_state(self, object_id):
        """Ground truth (tests and evaluation only): link pose, COM, velocity, mass, contacts."""
        obj = self._object(object_id)
        com_position, _ = pb.getBasePositionAndOrientation(obj.body, **self._pb)
        position, orientation = self.object_pose(object_id)
        linear, angular = pb.getBaseVelocity(obj.body, **self._pb)
        mass = pb.getDynamicsInfo(obj.body, -1, **self._pb)[0]
        touching_table = bool(pb.getContactPoints(obj.body, self.table, **self._pb))
        touching_gripper = bool(pb.getContactPoints(obj.body, self.arm, **self._pb))
        return dict(
            name=obj.name,
            position=np.array(position),
            orientation=np.array(orientation),
            center_of_mass=np.array(com_position),
            linear_velocity=np.array(linear),
            angular_velocity=np.array(angular),
            mass=mass,
            touching_table=touching_table,
            touching_gripper=touching_gripper,
        )

    def close(self):
        if self._client is not None:
            pb.disconnect(self._client)
            self._client = None
