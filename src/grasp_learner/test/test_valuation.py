"""Self-valuation on synthetic wrench streams with noise and bias injected."""

import math

import numpy as np
import pytest

from grasp_learner.valuation import (
    DESCEND,
    HOLD,
    LOWER,
    MOVE_ABOVE,
    ValuationParameters,
    in_valuation_frame,
    rotation_from_rpy,
    valuate,
)

PHASES = {MOVE_ABOVE: 0.0, DESCEND: 2.0, HOLD: 5.0, LOWER: 6.0}


def stream(weight=0.0836, torque=0.006, drop_at=None, noise=0.005, bias=(0.3, -0.2, 1.5), seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, 7.0, 1 / 240)
    force = np.tile([0.0, 0.0, 9.908], (len(t), 1)) + bias
    tq = np.tile([0.0, 0.0, 0.0], (len(t), 1)) + [0.01, 0.02, 0.0]
    held = (t >= 4.0) & (t < 6.5)
    if drop_at is not None:
        held &= t < drop_at
    force[held, 2] += weight
    tq[held, 1] += torque
    return t, force + rng.normal(0, noise, force.shape), tq + rng.normal(0, 0.0002, tq.shape)


def test_stable_lift_gives_the_torque_penalty():
    t, f, tq = stream()
    v = valuate(t, f, tq, PHASES, ((0.5, 0.0), 0.1), ((0.502, 0.0), 0.12))
    assert v.lifted and v.stable and not v.slipped
    assert v.lift_force_step == pytest.approx(0.0836, rel=0.05)
    assert v.hold_torque == pytest.approx(0.006, abs=0.0003)
    assert v.position_penalty == pytest.approx(-0.6, abs=0.05)
    assert v.orientation_penalty == pytest.approx(-(0.02 + 100 * 0.002), abs=1e-6)


def test_a_drop_during_the_hold_is_a_slip_with_the_constant_penalties():
    t, f, tq = stream(drop_at=5.6)
    v = valuate(t, f, tq, PHASES, ((0.5, 0.0), 0.1), ((0.5, 0.0), 0.1))
    p = ValuationParameters()
    assert v.slipped and not v.stable
    assert v.orientation_penalty == -p.p_const and v.position_penalty == -p.position_const


def test_nothing_lifted():
    t, f, tq = stream(weight=0.0, torque=0.0)
    v = valuate(t, f, tq, PHASES)
    assert not v.lifted and v.position_penalty == -ValuationParameters().position_const


def test_an_aborted_trial_gets_the_constant_penalties():
    t, f, tq = stream()
    v = valuate(t, f, tq, {MOVE_ABOVE: 0.0, DESCEND: 2.0})
    assert v.orientation_penalty == -ValuationParameters().p_const and 'hold' in v.message


def test_a_round_silhouette_has_no_axis_to_turn():
    t, f, tq = stream()
    # the axis 'turned' by 1.2 rad between two images of a disc (minor / major 0.98): only
    # the displacement counts; the same turn of an elongated part (0.3) is a real turn
    disc = valuate(t, f, tq, PHASES, ((0.5, 0.0), 0.1, 0.98), ((0.501, 0.0), 1.3, 0.97))
    bar = valuate(t, f, tq, PHASES, ((0.5, 0.0), 0.1, 0.3), ((0.501, 0.0), 1.3, 0.3))
    assert disc.theta_diff == 0.0 and disc.orientation_penalty == pytest.approx(-0.1)
    assert bar.theta_diff == pytest.approx(1.2) and bar.orientation_penalty == pytest.approx(-1.3)


def test_the_side_view_can_take_stability_away_but_never_give_it():
    from grasp_learner.valuation import Valuation, with_side_view

    held = Valuation(stable=True, orientation_penalty=-0.05, position_penalty=-0.1)
    hanging = with_side_view(held, 40.0)
    assert not hanging.stable and (hanging.orientation_penalty, hanging.position_penalty) == (
        -3.0,
        -3.0,
    )
    assert with_side_view(held, 95.0) == held
    dropped = Valuation(stable=False, orientation_penalty=-3.0, position_penalty=-3.0)
    assert with_side_view(dropped, 100.0) == dropped


def test_the_hold_view_takes_stability_from_a_part_that_hangs_low():
    from grasp_learner.valuation import Valuation, with_hold_view

    held = Valuation(stable=True, orientation_penalty=-0.05, position_penalty=-0.02)
    hanging = with_hold_view(held, 0.046, 0.008)
    assert not hanging.stable and (hanging.orientation_penalty, hanging.position_penalty) == (
        -3.0,
        -3.0,
    )
    assert '46 mm' in hanging.message
    assert with_hold_view(held, 0.004, 0.008) == held  # within the tolerance
    assert with_hold_view(held, None, 0.008) == held  # the part not in view: no word
    dropped = Valuation(stable=False, orientation_penalty=-3.0, position_penalty=-3.0)
    assert with_hold_view(dropped, 0.0, 0.008) == dropped


def test_the_view_after_a_trial_counts_whichever_topic_comes_first():
    from grasp_learner.valuation import ABORTED, DONE, PendingTrials

    for view_first in (False, True):
        pending = PendingTrials()
        assert pending.view(0.5, True, 'before') == []
        assert pending.phase('t1', MOVE_ABOVE, 1.0) == []
        assert pending.view(2.0, True, 'during') == []  # the trial has not ended
        ready = []
        if view_first:  # the DONE event sent again after a loss, behind the view after
            ready += pending.view(9.5, False, 'empty table')
            ready += pending.view(10.0, True, 'after')
        ready += pending.phase('t1', DONE, 9.0, tag='stamp of DONE')
        if not view_first:
            ready += pending.view(9.5, False, 'empty table')  # not usable: wait for more
            ready += pending.view(10.0, True, 'after')
        assert len(ready) == 1
        trial_id, trial, after = ready[0]
        assert (trial_id, after, trial['before']) == ('t1', 'after', 'before')
        assert trial['phases'] == {MOVE_ABOVE: 1.0, DONE: 9.0}
        assert trial['tag'] == 'stamp of DONE'
        assert pending.trials == {} and pending.view(11.0, True, 'later') == []
    ((trial_id, trial, after),) = pending.phase('t2', ABORTED, 12.0)
    assert trial_id == 't2' and after is None and trial['before'] is None


def test_a_wrench_too_noisy_for_the_lift_threshold_is_not_valued():
    # 0.02 N of noise against a 0.03 N lift step threshold (2 std of the noise: 0.015 N)
    t, f, tq = stream(noise=0.02)
    v = valuate(t, f, tq, PHASES)
    assert not v.sensor_ok and v.force_noise == pytest.approx(0.02, rel=0.3)
    assert 'wrench too noisy at rest: force std' in v.message and 'under 0.0150 N' in v.message
    assert v.lifted  # valued all the same: the supervisor decides on several trials
    quiet = valuate(*stream(noise=0.005), PHASES)  # the simulator's
    assert quiet.sensor_ok and quiet.lifted and quiet.force_noise < 0.0075
    # a slow sway in the tare window is not the sensor's noise
    t, f, tq = stream(noise=0.005)
    f[:, 2] += 0.05 * np.sin(2 * np.pi * 1.0 * t)
    assert valuate(t, f, tq, PHASES).force_noise < 0.0075


def test_a_rotated_sensor_mount_is_turned_into_the_valuation_frame():
    # a sensor mounted turned by 90 deg about the approach axis: its x is the closing y
    rotation = rotation_from_rpy((0.0, 0.0, math.pi / 2))
    force, torque = in_valuation_frame((1.0, 0.0, 2.0), (0.0, -0.5, 0.0), rotation)
    assert force == pytest.approx([0.0, 1.0, 2.0]) and torque == pytest.approx([0.5, 0.0, 0.0])
    flipped = rotation_from_rpy((math.pi, 0.0, 0.0))  # z pointing the other way
    assert flipped @ np.array([0.0, 0.0, 1.0]) == pytest.approx([0.0, 0.0, -1.0])
    turned = rotation_from_rpy((0.1, -0.2, 0.3))
    assert turned @ turned.T == pytest.approx(np.eye(3))
