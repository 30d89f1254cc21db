"""One grasp trial in a plain pybullet process: the executor's phases without ROS.

The reference against which the ROS graph is measured (benchmarks) and the driver of
the physics tests. It plans with :mod:`grasp_plan` like ``grasp_executor`` does and
records the wrist wrench, the phase start times and the object's ground truth.
"""

import dataclasses

import numpy as np

from grasp_executor import grasp_plan
from grasp_executor.trajectory import minimum_jerk
from grasp_sim.cell_sim import GripperWatch

PHASES = ('move_above', 'descend', 'close', 'lift', 'hold', 'lower', 'open', 'retreat', 'done')


@dataclasses.dataclass
class TrialRecord:
    phase_start: dict  # phase name -> sim time
    times: np.ndarray  # s, one row per step
    force: np.ndarray  # N, wrist sensor frame
    torque: np.ndarray  # N m
    joints: np.ndarray  # rad, arm joints
    object_position: np.ndarray  # m, link frame origin, table frame
    object_orientation: np.ndarray  # quaternion (x, y, z, w)
    held_state: dict  # ground truth at the end of the hold
    closed_gap: float  # m
    executed_yaw: float = 0.0  # rad, the hand's yaw: the requested one or it + pi
    aborted: str = ''  # why the trial stopped early (the descent met something), or ''

    def mean_wrench(self, start, end):
        """Mean (force, torque) over sim times [start, end)."""
        rows = (self.times >= start) & (self.times < end)
        return self.force[rows].mean(axis=0), self.torque[rows].mean(axis=0)


class InProcessTrial:
    """Drives a :class:`CellSim` through grasp trials, stepping it directly, with the
    executor's timing (:class:`grasp_plan.Timing`) and the gripper's own end-of-goal rule
    (:class:`cell_sim.GripperWatch`)."""

    def __init__(
        self,
        sim,
        kinematics,
        object_id=None,
        timing=None,
        points=10,
        contact_force=10.0,
        contact_window=0.1,
        gripper_timeout=5.0,
    ):
        self.sim = sim
        self.kinematics = kinematics
        self.object_id = object_id
        self.timing = timing or grasp_plan.Timing()
        self.points = points
        self.contact_force = contact_force  # N, the executor's descent guard (0: none)
        self.contact_window = contact_window  # s
        self.gripper_timeout = gripper_timeout  # s
        self._rows = []

    def _step(self):
        self.sim.step()
        force, torque = self.sim.wrench()
        if self.object_id is not None:
            position, orientation = (np.array(v) for v in self.sim.object_pose(self.object_id))
        else:
            position, orientation = np.zeros(3), np.array([0, 0, 0, 1.0])
        self._rows.append(
            (self.sim.time, force, torque, self.sim.arm_positions(), position, orientation)
        )
        return force

    def _run(self, duration, guard=None):
        """Step for ``duration``; False when ``guard(force)`` stopped it early."""
        for _ in range(int(round(duration / self.sim.config.time_step))):
            force = self._step()
            if guard is not None and guard(force):
                return False
        return True

    def _joint_speed(self):
        return float(np.max(np.abs(self.sim.joint_state()[2][: len(self.sim.config.arm_joints)])))

    def move(self, goal, guard=None, still=0.0):
        """A planned motion to ``goal``, then until the arm is settled (below
        ``timing.settle_speed``, at most ``timing.settle_timeout``) and for at least
        ``still`` s; none when the arm already stands there. False when ``guard`` stopped
        it (the arm then holds where it is)."""
        t = self.timing
        start = self.sim.arm_positions()
        if t.arrived(start, goal) and self._joint_speed() < t.settle_speed and still <= 0:
            return True
        duration = t.duration(start, goal)
        times, positions, velocities = minimum_jerk(start, goal, duration, self.points)
        self.sim.follow(self.sim.config.arm_joints, times, positions, velocities)
        if not self._run(duration, guard):
            self.sim.stop()
            return False
        ended = self.sim.time
        while self.sim.time - ended < t.settle_timeout and not (
            t.arrived(self.sim.arm_positions(), goal) and self._joint_speed() < t.settle_speed
        ):
            self._step()
        return self._run(max(0.0, still - (self.sim.time - ended)), guard)

    def _contact_guard(self):
        """The executor's descent guard: the wrist force moved ``contact_force`` from the
        free hand's mean over the last ``contact_window``."""
        if self.contact_force <= 0 or not self._rows:
            return None
        recent = [r[1] for r in self._rows if r[0] >= self.sim.time - self.contact_window]
        free = np.mean(recent, axis=0)
        return lambda force: float(np.linalg.norm(force - free)) > self.contact_force

    def _gripper(self, gap, force):
        """Command the fingers and step until the gripper's controller counts the goal done;
        the closed gap."""
        target = self.sim.command_gripper(gap, force)
        watch = GripperWatch(target, self.sim.time, self.gripper_timeout)
        while True:
            self._step()
            done = watch.update(
                self.sim.time, *self.sim.gripper_state(), self.sim.gripper_force_limit
            )
            if done is not None:
                return done[0]

    def run(
        self,
        x,
        y,
        yaw,
        approach_height=0.10,
        grasp_height=0.012,
        gripper_force=20.0,
        lift_height=0.10,
        hold_time=1.0,
        opening=0.08,
        on_hold=None,
        on_closed=None,
    ):
        """One trial, phase by phase as ``grasp_executor`` runs it; ``on_closed(sim)`` is
        called when the fingers have closed, before the lift (e.g. for the grip view), and
        ``on_hold(sim)`` at the end of the hold (e.g. to render)."""
        self._rows = []
        executed_yaw, above, at, lifted = grasp_plan.plan_grasp(
            self.kinematics,
            x,
            y,
            yaw,
            approach_height,
            grasp_height,
            lift_height,
            self.sim.arm_positions(),
        )
        starts = {}
        starts['move_above'] = self.sim.time
        self._gripper(opening, 20.0)
        self.move(above, still=self.timing.still_before_descent)
        starts['descend'] = self.sim.time
        if not self.move(at, self._contact_guard(), still=self.timing.still_before_close):
            # as the executor does: stop, open, back off to the pose above; no grasp
            self._gripper(opening, 20.0)
            self.move(above)
            starts['done'] = self.sim.time
            return self._record(
                starts,
                {},
                self.sim.gripper_state()[0],
                executed_yaw,
                'descend: contact on the wrist',
            )
        starts['close'] = self.sim.time
        closed_gap = self._gripper(0.0, gripper_force)
        starts['lift'] = self.sim.time  # standing still_before_lift first, as the executor
        if on_closed is not None:
            on_closed(self.sim)
        self._run(self.timing.still_before_lift)
        self.move(lifted, still=self.timing.still_before_hold)
        starts['hold'] = self.sim.time
        self._run(hold_time)
        if on_hold is not None:
            on_hold(self.sim)
        held = self.sim.object_state(self.object_id) if self.object_id is not None else {}
        starts['lower'] = self.sim.time
        self.move(at)
        starts['open'] = self.sim.time
        self._gripper(opening, 20.0)
        starts['retreat'] = self.sim.time
        self.move(above)
        starts['done'] = self.sim.time
        return self._record(starts, held, closed_gap, executed_yaw)

    def _record(self, starts, held, closed_gap, executed_yaw, aborted=''):
        columns = list(zip(*self._rows, strict=True))
        return TrialRecord(
            starts,
            np.array(columns[0]),
            np.array(columns[1]),
            np.array(columns[2]),
            np.array(columns[3]),
            np.array(columns[4]),
            np.array(columns[5]),
            held,
            closed_gap,
            executed_yaw,
            aborted,
        )
