"""Joint trajectory sampling and minimum-jerk profiles."""

import math

import numpy as np
import pytest

from grasp_executor.trajectory import JointTrajectory, TrajectoryError, minimum_jerk


def test_linear_segments_start_from_the_current_state():
    trajectory = JointTrajectory(10.0, [0.0, 1.0], [1.0, 3.0], [[1.0, 1.0], [1.0, 3.0]])
    assert trajectory.sample(9.0)[0] == pytest.approx([0.0, 1.0])
    assert trajectory.sample(10.5)[0] == pytest.approx([0.5, 1.0])
    assert trajectory.sample(12.0)[0] == pytest.approx([1.0, 2.0])
    position, velocity = trajectory.sample(20.0)
    assert position == pytest.approx([1.0, 3.0]) and velocity == pytest.approx([0.0, 0.0])
    assert trajectory.end_time == pytest.approx(13.0)


def test_hermite_segments_meet_the_points_and_their_velocities():
    times, positions, velocities = minimum_jerk([0.0], [1.0], 2.0, points=8)
    trajectory = JointTrajectory(0.0, [0.0], times, positions, velocities)
    for t, p, v in zip(times, positions, velocities, strict=True):
        position, velocity = trajectory.sample(t - 1e-9)
        assert position == pytest.approx(p, abs=1e-6)
        assert velocity == pytest.approx(v, abs=1e-4)
    # between points the spline follows the minimum-jerk curve closely
    s = 0.3
    exact = 10 * s**3 - 15 * s**4 + 6 * s**5
    assert trajectory.sample(0.6)[0][0] == pytest.approx(exact, abs=2e-3)


def test_minimum_jerk_ends_at_rest_within_the_speed_bound():
    times, positions, velocities = minimum_jerk([0.0, 0.0], [1.0, -2.0], 1.5, points=20)
    assert times[-1] == pytest.approx(1.5)
    assert positions[-1] == pytest.approx([1.0, -2.0])
    assert velocities[-1] == pytest.approx([0.0, 0.0])
    assert np.max(np.abs(velocities[:, 1])) <= 1.875 * 2.0 / 1.5 + 1e-9


@pytest.mark.parametrize(
    'times, positions, message',
    [
        ([], [], 'at least one point'),
        ([1.0, 1.0], [[0.0], [1.0]], 'increasing'),
        ([1.0], [[math.nan]], 'NaN'),
        ([1.0], [[0.0, 1.0]], 'positions each'),
    ],
)
def test_bad_trajectories_are_rejected(times, positions, message):
    with pytest.raises(TrajectoryError, match=message):
        JointTrajectory(0.0, [0.0], times, positions)


def _array_sample(trajectory, t):
    """The spline on arrays, as sample computed it before it took Python floats."""
    tau = t - trajectory.start_time
    k = int(np.searchsorted(trajectory.times, tau, side='right')) - 1
    t0, t1 = trajectory.times[k], trajectory.times[k + 1]
    h = t1 - t0
    s = (tau - t0) / h
    p0, p1 = trajectory.positions[k], trajectory.positions[k + 1]
    if trajectory.velocities is None:
        return p0 + s * (p1 - p0), (p1 - p0) / h
    v0, v1 = trajectory.velocities[k] * h, trajectory.velocities[k + 1] * h
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    d00, d10 = 6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1
    d01, d11 = -6 * s**2 + 6 * s, 3 * s**2 - 2 * s
    position = h00 * p0 + h10 * v0 + h01 * p1 + h11 * v1
    velocity = (d00 * p0 + d10 * v0 + d01 * p1 + d11 * v1) / h
    return position, velocity


@pytest.mark.parametrize('with_velocities', [True, False])
def test_sampling_in_floats_gives_the_array_formula_to_the_bit(with_velocities):
    # the simulator samples at every physics step: its trajectories (and so the physics)
    # must not change with the way the spline is evaluated
    rng = np.random.default_rng(7)
    for _ in range(20):
        start, goal = rng.uniform(-2.5, 2.5, 7), rng.uniform(-2.5, 2.5, 7)
        times, positions, velocities = minimum_jerk(start, goal, rng.uniform(0.3, 2.0))
        begin = rng.uniform(0.0, 50.0)
        trajectory = JointTrajectory(
            begin, start, times, positions, velocities if with_velocities else None
        )
        for t in begin + rng.uniform(1e-6, times[-1] - 1e-6, 50):
            for got, want in zip(trajectory.sample(t), _array_sample(trajectory, t), strict=True):
                assert got.tobytes() == want.tobytes()
