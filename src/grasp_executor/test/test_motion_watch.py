"""MotionWatch: the executor's test for an arm its driver stopped (no force needed)."""

import numpy as np
import pytest

from grasp_executor.grasp_plan import MotionWatch

START, GOAL = np.array([0.0, 0.5]), np.array([0.3, 0.2])
DURATION, WINDOW, RATE = 0.8, 0.1, 100.0


def minimum_jerk(tau):
    tau = np.clip(tau, 0.0, 1.0)
    return 10 * tau**3 - 15 * tau**4 + 6 * tau**5


def first_alarm(arm, sent=10.0, until=3.0, lag=0.0):
    """Feed joint states of ``arm(t since sent)`` (fraction of the way) as they would
    arrive ``lag`` s late; the time since ``sent`` of the first alarm, or None."""
    watch = MotionWatch(sent, DURATION, START, GOAL, WINDOW, tolerance=0.01)
    stamps = np.arange(sent - 1.0, sent + until, 1.0 / RATE)
    history = []
    for now in stamps:
        history = [(t, START + arm(t - sent) * (GOAL - START)) for t in stamps if t <= now - lag][
            -300:
        ]
        if watch.stopped_short(history):
            return now - sent
    return None


def test_a_motion_that_follows_its_plan_raises_no_alarm():
    assert first_alarm(lambda t: minimum_jerk((t - 0.03) / DURATION)) is None


def test_a_plan_that_began_late_or_states_that_arrive_late_raise_no_alarm():
    # the trajectory reached the driver 0.3 s after it was sent; joint states 0.2 s late
    assert first_alarm(lambda t: minimum_jerk((t - 0.3) / DURATION)) is None
    assert first_alarm(lambda t: minimum_jerk(t / DURATION), lag=0.2) is None
    assert first_alarm(lambda t: minimum_jerk((t - 0.3) / DURATION), lag=0.2) is None


def test_an_arm_stopped_half_way_is_seen_in_the_middle_of_the_motion():
    stop = 0.45
    alarm = first_alarm(lambda t: minimum_jerk(min(t, stop) / DURATION))
    assert alarm is not None and stop + WINDOW - 1e-6 <= alarm < DURATION


@pytest.mark.parametrize('stop', [0.6, 0.0])
def test_an_arm_stopped_near_the_end_or_before_it_moved_is_seen_after_the_plan(stop):
    # 0.6 s of 0.8: 10 % of the way (31 mrad) short, still by the end of the middle check
    alarm = first_alarm(lambda t: minimum_jerk(min(t, stop) / DURATION))
    assert alarm is not None and DURATION < alarm < DURATION + 0.5


def test_an_arm_that_arrived_within_tolerance_raises_no_alarm():
    # 0.78 s of 0.8: 0.03 % short, within the goal tolerance
    assert first_alarm(lambda t: minimum_jerk(min(t, 0.78) / DURATION)) is None
