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
