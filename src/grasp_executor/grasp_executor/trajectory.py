"""Joint trajectory sampling, as joint_trajectory_controller does. No pybullet or rclpy."""

import bisect

import numpy as np


class TrajectoryError(ValueError):
    """A trajectory that cannot be executed; the message says why."""


class JointTrajectory:
    """Points ``(t, positions[, velocities])`` from a start time, sampled at any time.

    Between two points with velocities the positions follow a cubic Hermite spline,
    otherwise a straight line; before the first point the motion starts from the state
    the trajectory began in (like joint_trajectory_controller, which prepends it).
    """

    def __init__(self, start_time, start_positions, times, positions, velocities=None):
        times = np.asarray(times, dtype=float)
        positions = np.asarray(positions, dtype=float)
        if times.ndim != 1 or len(times) == 0:
            raise TrajectoryError('a trajectory needs at least one point')
        if positions.shape != (len(times), len(start_positions)):
            raise TrajectoryError(f'points must have {len(start_positions)} positions each')
        if not (np.all(np.isfinite(times)) and np.all(np.isfinite(positions))):
            raise TrajectoryError('trajectory has NaN or infinite values')
        if np.any(np.diff(times) <= 0) or times[0] < 0:
            raise TrajectoryError('time_from_start must be non-negative and increasing')
        self.start_time = float(start_time)
        self.times = np.concatenate([[0.0], times])
        self.positions = np.vstack([np.asarray(start_positions, dtype=float), positions])
        if velocities is not None:
            velocities = np.asarray(velocities, dtype=float)
            if velocities.shape != positions.shape or not np.all(np.isfinite(velocities)):
                raise TrajectoryError('velocities must match positions and be finite')
            self.velocities = np.vstack([np.zeros(len(start_positions)), velocities])
        else:
            self.velocities = None
        # the same numbers as Python floats: a simulator samples at every physics step,
        # where numpy's per-call cost on 7 joints was most of the time (sample's docstring)
        self._times = self.times.tolist()
        self._positions = self.positions.tolist()
        self._velocities = None if self.velocities is None else self.velocities.tolist()

    @property
    def end_time(self):
        return self.start_time + self.times[-1]

    def sample(self, t):
        """Desired ``(positions, velocities)`` at absolute time ``t``.

        Joint by joint in Python floats, each the same operations in the same order as
        on arrays (a cubic Hermite spline: ``h00 * p0 + h10 * v0 + h01 * p1 + h11 * v1``,
        ``v = velocity * h``): the same values to the bit as the array formula, without
        its per-call array overhead.
        """
        tau = t - self.start_time
        times, rows = self._times, self._positions
        if tau <= 0.0:
            return np.array(rows[0]), np.zeros(len(rows[0]))
        if tau >= times[-1]:
            return np.array(rows[-1]), np.zeros(len(rows[0]))
        k = bisect.bisect_right(times, tau) - 1
        t0, t1 = times[k], times[k + 1]
        h = t1 - t0
        s = (tau - t0) / h
        p0, p1 = rows[k], rows[k + 1]
        if self._velocities is None:
            return (
                np.array([a + s * (b - a) for a, b in zip(p0, p1, strict=True)]),
                np.array([(b - a) / h for a, b in zip(p0, p1, strict=True)]),
            )
        u0, u1 = self._velocities[k], self._velocities[k + 1]
        h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
        h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
        d00, d10 = 6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1
        d01, d11 = -6 * s**2 + 6 * s, 3 * s**2 - 2 * s
        position, velocity = [], []
        for a, b, ua, ub in zip(p0, p1, u0, u1, strict=True):
            va, vb = ua * h, ub * h
            position.append(h00 * a + h10 * va + h01 * b + h11 * vb)
            velocity.append((d00 * a + d10 * va + d01 * b + d11 * vb) / h)
        return np.array(position), np.array(velocity)


def minimum_jerk(start, goal, duration, points=10):
    """``(times, positions, velocities)`` of a minimum-jerk motion, for a trajectory message."""
    start, goal = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    s = np.linspace(0.0, 1.0, points + 1)[1:]
    shape = 10 * s**3 - 15 * s**4 + 6 * s**5
    rate = (30 * s**2 - 60 * s**3 + 30 * s**4) / duration
    positions = start + shape[:, None] * (goal - start)
    velocities = rate[:, None] * (goal - start)
    return s * duration, positions, velocities
