"""Where the tool must be for each phase of a grasp trial, and the joint motions to get
there. No rclpy; the arm is known only through :class:`ArmKinematics`.

Frames: the table frame is the arm's base frame. The tool frame sits between the finger
pads: z along the approach (pointing into the table when grasping), y the closing
direction of the fingers.
"""

import dataclasses
import math

import numpy as np

from grasp_common.angles import wrap_half_turn
from grasp_executor.arm_kinematics import KinematicsError


def tool_rotation(yaw):
    """Tool pointing down with the fingers closing along ``yaw`` (rad) in the table plane."""
    closing = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    approach = np.array([0.0, 0.0, -1.0])
    return np.column_stack([np.cross(closing, approach), closing, approach])


def rpy_matrix(rpy):
    roll, pitch, yaw = rpy
    rx = np.array(
        [[1, 0, 0], [0, math.cos(roll), -math.sin(roll)], [0, math.sin(roll), math.cos(roll)]]
    )
    ry = np.array(
        [[math.cos(pitch), 0, math.sin(pitch)], [0, 1, 0], [-math.sin(pitch), 0, math.cos(pitch)]]
    )
    rz = np.array(
        [[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0], [0, 0, 1]]
    )
    return rz @ ry @ rx


@dataclasses.dataclass
class CameraMount:
    """The hand camera's optical frame in the tool frame."""

    xyz: tuple = (0.07, 0.0, -0.105)
    rpy: tuple = (0.0, 0.0, 0.0)

    def camera_pose(self, tool_position, tool_rot):
        return (
            np.asarray(tool_position) + tool_rot @ np.asarray(self.xyz),
            tool_rot @ rpy_matrix(self.rpy),
        )

    def tool_pose_for_view(self, x, y, height, yaw):
        """Tool pose that puts the camera at ``(x, y, height)`` looking straight down,
        the image x axis along ``yaw``."""
        # optical frame: z down, x along yaw, y = z cross x
        x_axis = np.array([math.cos(yaw), math.sin(yaw), 0.0])
        z_axis = np.array([0.0, 0.0, -1.0])
        camera_rot = np.column_stack([x_axis, np.cross(z_axis, x_axis), z_axis])
        tool_rot = camera_rot @ rpy_matrix(self.rpy).T
        tool_position = np.array([x, y, height]) - tool_rot @ np.asarray(self.xyz)
        return tool_position, tool_rot


def solve_view(kinematics, mount, x, y, height, yaw, seed):
    """Joint positions that put the hand camera over ``(x, y, height)`` with its image x
    axis along ``yaw`` or along ``yaw + pi`` (the same view, turned), whichever reachable
    one is nearer ``seed``: the other may need the arm to turn over, sweeping the hand
    through the table; raises the last KinematicsError when neither is reachable."""
    solutions, last = [], None
    for view_yaw in (yaw, yaw + math.pi):
        try:
            solutions.append(
                kinematics.inverse(*mount.tool_pose_for_view(x, y, height, view_yaw), seed)
            )
        except KinematicsError as error:
            last = error
    if not solutions:
        raise last
    seed = np.asarray(seed, dtype=float)
    return min(solutions, key=lambda q: float(np.max(np.abs(np.asarray(q) - seed))))


def solve_poses(kinematics, poses, seed):
    """IK through a chain of tool poses, each seeded by the solution before."""
    solutions = []
    for position, rotation in poses:
        q = kinematics.inverse(position, rotation, seed)
        solutions.append(q)
        seed = q
    return solutions


def plan_grasp(kinematics, x, y, yaw, approach_height, grasp_height, lift_height, seed):
    """Joint positions above the grasp, at it, and lifted, for the better of the two
    equivalent yaws (yaw and yaw + pi): the reachable one nearest the seed.

    The lift goes back to the pose above when ``lift_height == approach_height``, so
    that the wrist sensor compares the held object against a reading at the very same
    arm configuration.
    """
    best, errors = None, []
    for candidate in (wrap_half_turn(yaw), wrap_half_turn(yaw) + math.pi):
        rotation = tool_rotation(candidate)
        try:
            above, at = solve_poses(
                kinematics,
                [([x, y, approach_height], rotation), ([x, y, grasp_height], rotation)],
                seed,
            )
            if abs(lift_height - approach_height) < 1e-9:
                lifted = above
            else:
                lifted = kinematics.inverse([x, y, lift_height], rotation, at)
        except KinematicsError as error:
            errors.append(str(error))
            continue
        cost = float(np.max(np.abs(above - np.asarray(seed))))
        if best is None or cost < best[0]:
            best = (cost, candidate, above, at, lifted)
    if best is None:
        raise KinematicsError(f'grasp at ({x:.3f}, {y:.3f}) unreachable: {errors[0]}')
    return best[1:]


def motion_duration(start, goal, max_speed, min_time, max_acceleration=0.0):
    """Duration of a minimum-jerk motion whose peak joint speed stays under ``max_speed``
    (rad/s; the peak of a minimum-jerk profile is 1.875 times the mean) and, when
    ``max_acceleration`` > 0, whose peak joint acceleration stays under it (rad/s²; the
    peak is 5.774 distance / duration²)."""
    distance = float(np.max(np.abs(np.asarray(goal) - np.asarray(start))))
    duration = max(min_time, 1.875 * distance / max_speed)
    if max_acceleration > 0:
        duration = max(duration, math.sqrt(5.774 * distance / max_acceleration))
    return duration


@dataclasses.dataclass
class Envelope:
    """Where a goal may take the tool (the tool frame between the finger pads, and the hand
    camera for a view), in the table frame: a box over the table and a keep-out height
    above it. Checked before any motion; a goal outside is refused with the reason."""

    x: tuple = (0.20, 0.85)  # m
    y: tuple = (-0.45, 0.45)  # m
    z_max: float = 0.70  # m, the highest a goal may take the tool or the camera
    keep_out: float = 0.0  # m above the table the fingertips never go below

    def __post_init__(self):
        if not (self.x[0] < self.x[1] and self.y[0] < self.y[1] and self.z_max > self.keep_out):
            raise ValueError(f'workspace: an empty box {self}')

    def refusal(self, x, y, lowest, highest):
        """Why a goal at ``(x, y)`` whose tool goes from ``lowest`` to ``highest`` (m above
        the table) lies outside, or ''."""
        if not (self.x[0] <= x <= self.x[1] and self.y[0] <= y <= self.y[1]):
            return (
                f'({x:.3f}, {y:.3f}) m is outside the workspace x {self.x[0]:g}..{self.x[1]:g}, '
                f'y {self.y[0]:g}..{self.y[1]:g} m'
            )
        if lowest < self.keep_out:
            return f'{lowest:.3f} m is below the keep-out height {self.keep_out:g} m'
        if highest > self.z_max:
            return f'{highest:.3f} m is above the workspace top {self.z_max:g} m'
        return ''


@dataclasses.dataclass
class Timing:
    """How long a trial's motions take and when the arm counts as settled after one; the
    executor and the in-process trial share it. SI units, radians."""

    max_joint_speed: float = 2.0  # rad/s, peak (a Panda's joints allow 2.2-2.6)
    max_joint_acceleration: float = 7.5  # rad/s², peak (a Panda's slowest joint: 7.5)
    min_motion_time: float = 0.5  # s: approach, lift and lower take at least this
    goal_tolerance: float = 0.01  # rad: a motion has arrived within this
    settle_speed: float = 0.05  # rad/s: after a motion the arm is settled below this
    settle_timeout: float = 0.5  # s: the longest wait for it
    still_before_descent: float = 0.2  # s the hand stands still above the grasp: the free
    # hand's force (the contact guard's and the
    # valuation's tare, 0.15 s) comes from a still hand
    still_before_close: float = 0.3  # s at the grasp before the fingers close: the arm's
    # last tracking sway must not push the part
    still_before_hold: float = 0.3  # s after the lift before the hold: the part comes
    # to rest in the fingers (the hold's torque is its mean)
    still_before_lift: float = 0.2  # s with the fingers closed before the lift: the
    # hand camera's view of the grip on the table (grasp_vision/grip_view.py)
    speed_scale: float = 1.0  # (0, 1]: joint speeds scaled by it, accelerations by its
    # square (a real arm's first runs: 0.25); every motion takes 1/speed_scale as long, and
    # so do its timeouts, which run from the planned duration

    def __post_init__(self):
        if not 0.0 < self.speed_scale <= 1.0:
            raise ValueError(f'speed_scale must lie in (0, 1], not {self.speed_scale}')

    def duration(self, start, goal):
        s = self.speed_scale  # 1.0 changes no float
        return motion_duration(
            start,
            goal,
            self.max_joint_speed * s,
            self.min_motion_time,
            self.max_joint_acceleration * s * s,
        )

    def arrived(self, q, goal):
        return float(np.max(np.abs(np.asarray(q) - np.asarray(goal)))) < self.goal_tolerance


def joint_speed(joints):
    """Peak joint speed (rad/s) between the last two joint states ``[(stamp s, q)]`` (any
    driver's joint_states: velocities need not be filled); inf with fewer than two."""
    if len(joints) < 2 or joints[-1][0] <= joints[-2][0]:
        return math.inf
    (t0, q0), (t1, q1) = joints[-2], joints[-1]
    return float(np.max(np.abs(np.asarray(q1) - np.asarray(q0)))) / (t1 - t0)


class MotionWatch:
    """Watches the joint states of one planned motion (from ``start_q`` at sim time
    ``sent`` to ``goal_q`` in ``duration`` s) for the arm standing still where it should
    move: over the last ``window`` s, in the middle of the motion, or after the plan has
    ended, farther than ``tolerance`` (rad) from the goal. A driver that stops the arm
    (a Panda's collision reflex) shows this way even when no force sample caught the
    contact.

    All by the joint states' own stamps, with the motion's start taken where the arm was
    first seen moving: on a busy machine joint states and the trajectory arrive late, and
    a stale window, or a plan that began late, would look still.
    """

    def __init__(self, sent, duration, start_q, goal_q, window, tolerance):
        self.sent, self.duration, self.window, self.tolerance = sent, duration, window, tolerance
        self.start_q, self.goal_q = np.asarray(start_q, float), np.asarray(goal_q, float)
        self.span = float(np.max(np.abs(self.goal_q - self.start_q)))
        self.moved = None  # stamp of the first joint state off the start
        self._scanned = -math.inf

    def stopped_short(self, joints):
        """``joints``: the recent joint states ``[(stamp s, q)]``, oldest first."""
        if len(joints) < 2 or self.span <= 0:
            return False
        if self.moved is None:
            for t, q in joints:
                if (
                    t > self._scanned
                    and t >= self.sent
                    and np.max(np.abs(q - self.start_q)) > 0.01 * self.span
                ):
                    self.moved = t
                    break
            self._scanned = joints[-1][0]
        newest = joints[-1][0]
        if joints[0][0] > newest - self.window:
            return False  # not a whole window of states yet
        window = [q for t, q in joints if t >= newest - self.window]
        begun = self.sent if self.moved is None else self.moved
        middle = (
            self.moved is not None and 0.35 * self.duration < newest - begun < 0.75 * self.duration
        )
        ended = newest - begun > self.duration + 3 * self.window
        if len(window) < 2 or not (middle or ended):
            return False
        # planned in the middle: about span * window / duration over the window
        still = (
            float(np.max(np.abs(window[-1] - window[0])))
            < 0.05 * self.span * self.window / self.duration
        )
        return still and (
            middle or float(np.max(np.abs(window[-1] - self.goal_q))) > self.tolerance
        )


def quaternion_from_matrix(r):
    """``(x, y, z, w)`` of a rotation matrix."""
    t = np.trace(r)
    if t > 0:
        s = math.sqrt(t + 1.0) * 2
        w, x, y, z = (
            0.25 * s,
            (r[2, 1] - r[1, 2]) / s,
            (r[0, 2] - r[2, 0]) / s,
            (r[1, 0] - r[0, 1]) / s,
        )
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2]) * 2
        w, x, y, z = (
            (r[2, 1] - r[1, 2]) / s,
            0.25 * s,
            (r[0, 1] + r[1, 0]) / s,
            (r[0, 2] + r[2, 0]) / s,
        )
    elif r[1, 1] > r[2, 2]:
        s = math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2]) * 2
        w, x, y, z = (
            (r[0, 2] - r[2, 0]) / s,
            (r[0, 1] + r[1, 0]) / s,
            0.25 * s,
            (r[1, 2] + r[2, 1]) / s,
        )
    else:
        s = math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1]) * 2
        w, x, y, z = (
            (r[1, 0] - r[0, 1]) / s,
            (r[0, 2] + r[2, 0]) / s,
            (r[1, 2] + r[2, 1]) / s,
            0.25 * s,
        )
    return (x, y, z, w)
