"""The safety envelope and the speed scale (grasp_plan.Envelope, Timing.speed_scale)."""

import pytest

from grasp_executor.grasp_plan import Envelope, Timing


def test_a_goal_outside_the_box_or_below_the_keep_out_is_refused_with_the_reason():
    box = Envelope(x=(0.3, 0.7), y=(-0.2, 0.2), z_max=0.6, keep_out=0.003)
    assert box.refusal(0.5, 0.0, 0.006, 0.1) == ''
    assert box.refusal(0.3, 0.2, 0.003, 0.6) == ''  # the bounds belong to the box
    assert 'outside the workspace x 0.3..0.7' in box.refusal(0.75, 0.0, 0.006, 0.1)
    assert 'y -0.2..0.2' in box.refusal(0.5, -0.21, 0.006, 0.1)
    assert 'below the keep-out height 0.003 m' in box.refusal(0.5, 0.0, 0.002, 0.1)
    assert 'above the workspace top 0.6 m' in box.refusal(0.5, 0.0, 0.006, 0.61)
    assert 'outside' in box.refusal(float('nan'), 0.0, 0.006, 0.1)  # NaN is never inside


def test_an_empty_box_is_refused_at_once():
    with pytest.raises(ValueError, match='workspace: an empty box'):
        Envelope(x=(0.7, 0.3))
    with pytest.raises(ValueError, match='empty box'):
        Envelope(z_max=0.0, keep_out=0.01)


def test_the_speed_scale_stretches_every_motion_and_one_changes_nothing():
    start, goal = [0.0] * 7, [0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    full, quarter = Timing(), Timing(speed_scale=0.25)
    assert Timing(speed_scale=1.0).duration(start, goal) == full.duration(start, goal)
    # speed-limited (1.875 rad / 2 rad/s, 0.94 s): four times as long at a quarter
    assert quarter.duration(start, goal) == pytest.approx(4 * full.duration(start, goal))
    # acceleration-limited (0.1 rad: sqrt(5.774 * 0.1 / 7.5), 0.28 s, under min_motion_time
    # at full speed): the acceleration scales by the square, the duration by 4 again
    short = [0.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0]
    assert quarter.duration(start, short) == pytest.approx(4 * (5.774 * 0.1 / 7.5) ** 0.5)
    for bad in (0.0, -0.5, 1.5):
        with pytest.raises(ValueError, match='speed_scale must lie in'):
            Timing(speed_scale=bad)
