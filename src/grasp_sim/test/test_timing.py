"""The trial's timing (grasp_plan.Timing, joint_speed) and the gripper's end-of-goal rule
(cell_sim.GripperWatch), shared by the executor and the in-process trial; the simulator's
stream rates (cell_sim.next_due)."""

import math

import numpy as np
import pytest

from grasp_executor.grasp_plan import Timing, joint_speed, motion_duration
from grasp_executor.trajectory import minimum_jerk
from grasp_sim.cell_sim import GripperWatch, next_due


@pytest.mark.parametrize('distance', [0.05, 0.3, 0.8, 2.0])
def test_a_planned_motion_keeps_under_the_speed_and_acceleration_limits(distance):
    timing = Timing(max_joint_speed=2.0, max_joint_acceleration=7.5, min_motion_time=0.2)
    start, goal = np.zeros(7), np.full(7, distance)
    duration = timing.duration(start, goal)
    times, positions, _ = minimum_jerk(start, goal, duration, 2001)
    t, q = np.asarray(times), np.asarray(positions)[:, 0]
    speed = np.gradient(q, t)
    acceleration = np.gradient(speed, t)
    assert duration >= 0.2
    assert speed.max() <= 2.0 * 1.001 and np.abs(acceleration).max() <= 7.5 * 1.01
    # and not slower than it must be: one of the limits (or the minimum) is reached
    assert speed.max() > 1.99 or np.abs(acceleration).max() > 7.4 or duration == pytest.approx(0.2)


def test_without_an_acceleration_limit_only_speed_and_the_minimum_count():
    assert motion_duration([0.0], [1.0], 1.0, 0.5) == pytest.approx(1.875)
    assert motion_duration([0.0], [0.1], 1.0, 0.5) == 0.5
    assert motion_duration([0.0], [0.5], 10.0, 0.1, max_acceleration=7.5) == pytest.approx(
        math.sqrt(5.774 * 0.5 / 7.5)
    )


def test_joint_speed_from_the_last_two_states_by_their_stamps():
    assert joint_speed([(1.0, np.zeros(7)), (1.01, np.r_[0.001, np.zeros(6)])]) == pytest.approx(
        0.1
    )
    assert joint_speed([(1.0, np.zeros(7))]) == math.inf  # one state: unknown
    assert joint_speed([(1.0, np.zeros(7)), (1.0, np.ones(7))]) == math.inf  # same stamp


def run_watch(watch, samples, limit=70.0, dt=0.002):
    for k, (gap, speed, effort) in enumerate(samples):
        done = watch.update(k * dt, gap, speed, effort, limit)
        if done is not None:
            return k * dt, done
    return None


def test_the_gripper_goal_ends_when_the_target_is_reached():
    watch = GripperWatch(target=0.08, start_time=0.0, timeout=5.0)
    samples = [(0.02 + 0.0002 * k, 0.1, 5.0) for k in range(400)]
    t, (gap, _, stalled, reached) = run_watch(watch, samples)
    assert reached and not stalled and abs(gap - 0.08) < 0.001 and t < 0.8


def test_the_gripper_goal_ends_stalled_on_a_part_only_after_standing_still():
    watch = GripperWatch(target=0.0, start_time=0.0, timeout=5.0)
    closing = [(0.08 - 0.0002 * k, -0.1, 10.0) for k in range(250)]  # 0.08 -> 0.03 in 0.5 s
    on_part = [(0.03, 0.0, 65.0)] * 200
    t, (gap, effort, stalled, reached) = run_watch(watch, closing + on_part)
    assert stalled and not reached and gap == 0.03 and effort == 65.0
    assert 0.5 + 0.05 <= t < 0.5 + 0.06  # still for 0.05 s after the fingers stopped


def test_a_gripper_that_does_not_move_ends_by_its_timeout_rules():
    still_early = GripperWatch(target=0.0, start_time=0.0, timeout=5.0)
    t, (_, _, stalled, reached) = run_watch(still_early, [(0.05, 0.0, 1.0)] * 1000)
    assert (
        not stalled and not reached and t == pytest.approx(0.5, abs=0.01)
    )  # still, weak: after 0.5 s
    moving = GripperWatch(target=0.0, start_time=0.0, timeout=1.0)
    t, _ = run_watch(moving, [(0.05, 0.01, 1.0)] * 1000)
    assert t == pytest.approx(1.0, abs=0.01)


def _published(rate, step, seconds, due=0.0):
    """Sim times at which a stream of ``rate`` Hz publishes over steps of ``step`` s."""
    times = []
    for k in range(1, int(round(seconds / step)) + 1):
        now = k * step
        if now + 1e-9 >= due:
            times.append(now)
            due = next_due(due, now, 1.0 / rate)
    return np.array(times)


@pytest.mark.parametrize(
    'rate, step', [(100.0, 1 / 240), (100.0, 1 / 480), (7.0, 1 / 480), (30.0, 1 / 240)]
)
def test_a_stream_keeps_its_rate_over_steps_that_are_no_multiple_of_its_period(rate, step):
    times = _published(rate, step, 10.0)
    assert len(times) == pytest.approx(10.0 * rate, abs=1)
    # never more than a step late against its grid, so never bunched or drifting
    lateness = times - np.floor(times * rate + 1e-6) / rate
    assert lateness.max() < step + 1e-9


def test_a_step_longer_than_the_period_drops_samples_instead_of_bunching_them():
    assert next_due(0.0, 0.035, 0.01) == pytest.approx(0.045)
    assert next_due(0.0, 0.005, 0.01) == pytest.approx(0.01)
