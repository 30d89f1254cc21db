"""One grasp trial in a plain pybullet process: the executor's phases without ROS.

The reference against which the ROS graph is measured (benchmarks) and the driver of
the physics tests. It plans with :mod:`grasp_plan` like ``grasp_executor`` does and
records the wrist wrench, the phase start times and the object's ground truth.
"""

import dataclasses

import numpy as np

from grasp_sim import grasp_plan
from grasp_sim.trajectory import minimum_jerk

PHASES = ('move_above', 'descend', 'close', 'lift', 'hold', 'lower', 'open', 'retreat', 'done')


@dataclasses.dataclass
class TrialRecord:
    phase_start: dict                  # phase name -> sim time
    times: np.ndarray                  # s, one row per step
    force: np.ndarray                  # N, wrist sensor frame
    torque: np.ndarray                 # N m
    joints: np.ndarray                 # rad, arm joints
    object_position: np.ndarray        # m, link frame origin, table frame
    object_orientation: np.ndarray     # quaternion (x, y, z, w)
    held_state: dict                   # ground truth at the end of the hold
    closed_gap: float                  # m
    executed_yaw: float = 0.0          # rad, the hand's yaw: the requested one or it + pi
    aborted: str = ''                  # why the trial stopped early (the descent met something), or ''

    def mean_wrench(self, start, end):
        """Mean (force, torque) over sim times [start, end)."""
        rows = (self.times >= start) & (self.times < end)
        return self.force[rows].mean(axis=0), self.torque[rows].mean(axis=0)


class PlainTrial:
    """Drives a :class:`CellSim` through grasp trials, stepping it directly."""

    def __init__(self, sim, kinematics, object_id=None, max_joint_speed=1.0, min_motion_time=0.5,
                 settle_time=0.3, points=10, contact_force=10.0, contact_window=0.1):
        self.sim = sim
        self.kinematics = kinematics
        self.object_id = object_id
        self.max_joint_speed = max_joint_speed
        self.min_motion_time = min_motion_time
        self.settle_time = settle_time
        self.points = points
        self.contact_force = contact_force      # N, the executor's descent guard (0: none)
        self.contact_window = contact_window    # s
        self._rows = []

    def _run(self, duration, guard=None):
        """Step for ``duration``; False when ``guard(force)`` stopped it early."""
        for _ in range(int(round(duration / self.sim.config.time_step))):
            self.sim.step()
            force, torque = self.sim.wrench()
            if self.object_id is not None:
                state = self.sim.object_state(self.object_id)
                position, orientation = state['position'], state['orientation']
            else:
                position, orientation = np.zeros(3), np.array([0, 0, 0, 1.0])
            self._rows.append((self.sim.time, force, torque, self.sim.arm_positions(), position, orientation))
            if guard is not None and guard(force):
                return False
        return True

    def _move(self, goal, guard=None):
        """A planned motion to ``goal``; False when ``guard`` stopped it (the arm then
        holds where it is)."""
        start = self.sim.arm_positions()
        duration = grasp_plan.motion_duration(start, goal, self.max_joint_speed, self.min_motion_time)
        times, positions, velocities = minimum_jerk(start, goal, duration, self.points)
        self.sim.follow(self.sim.config.arm_joints, times, positions, velocities)
        if not self._run(duration + self.settle_time, guard):
            self.sim.stop()
            return False
        return True

    def _contact_guard(self):
        """The executor's descent guard: the wrist force moved ``contact_force`` from the
        free hand's mean over the last ``contact_window``."""
        if self.contact_force <= 0 or not self._rows:
            return None
        recent = [r[1] for r in self._rows if r[0] >= self.sim.time - self.contact_window]
        free = np.mean(recent, axis=0)
        return lambda force: float(np.linalg.norm(force - free)) > self.contact_force

    def _gripper(self, gap, force, duration=1.0):
        self.sim.command_gripper(gap, force)
        self._run(duration)

    def run(self, x, y, yaw, approach_height=0.10, grasp_height=0.012, gripper_force=20.0,
            lift_height=0.10, hold_time=1.0, opening=0.08, on_hold=None):
        """One trial; ``on_hold(sim)`` is called at the end of the hold (e.g. to render)."""
        self._rows = []
        executed_yaw, above, at, lifted = grasp_plan.plan_grasp(self.kinematics, x, y, yaw, approach_height,
                                                     grasp_height, lift_height, self.sim.arm_positions())
        starts = {}
        starts['move_above'] = self.sim.time
        self._gripper(opening, 20.0, 0.2)
        self._move(above)
        starts['descend'] = self.sim.time
        if not self._move(at, self._contact_guard()):
            # as the executor does: stop, open, back off to the pose above; no grasp
            self._gripper(opening, 20.0, 0.2)
            self._move(above)
            starts['done'] = self.sim.time
            return self._record(starts, {}, self.sim.gripper_state()[0], executed_yaw,
                                'descend: contact on the wrist')
        starts['close'] = self.sim.time
        self._gripper(0.0, gripper_force)
        closed_gap = self.sim.gripper_state()[0]
        starts['lift'] = self.sim.time
        self._move(lifted)
        starts['hold'] = self.sim.time
        self._run(hold_time)
        if on_hold is not None:
            on_hold(self.sim)
        held = self.sim.object_state(self.object_id) if self.object_id is not None else {}
        starts['lower'] = self.sim.time
        self._move(at)
        starts['open'] = self.sim.time
        self._gripper(opening, 20.0, 0.5)
        starts['retreat'] = self.sim.time
        self._move(above)
        starts['done'] = self.sim.time
        return self._record(starts, held, closed_gap, executed_yaw)

    def _record(self, starts, held, closed_gap, executed_yaw, aborted=''):
        columns = list(zip(*self._rows))
        return TrialRecord(starts, np.array(columns[0]), np.array(columns[1]), np.array(columns[2]),
                           np.array(columns[3]), np.array(columns[4]), np.array(columns[5]), held, closed_gap,
                           executed_yaw, aborted)
