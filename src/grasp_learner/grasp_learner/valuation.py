"""Self-valuation of a grasp trial from the wrist F/T stream and the hand camera
(Zhang & Roessler). No rclpy.

The wrench stream is cut by the executor's phase events: the tare is the mean over the
last ``tare_window`` seconds before the descent (the hand hangs free at the pose it will
lift back to), the hold window runs from ``hold_skip`` seconds into the hold to the
lowering. Forces and torques are in the sensor frame, z along the approach axis, y along
the closing direction (the gripper normal). Differences against the tare cancel sensor
bias; means over windows cancel noise.

- lifted: the force along the approach axis stepped up by more than ``lift_threshold``;
- slipped/dropped: during the hold it fell back by more than ``slip_fraction`` of the
  step (compared over the first and last quarter of the window);
- hold torque T: torque about the gripper normal while holding, minus the tare;
- orientation penalty: -(Theta_diff + d_scale * D_diff) for a stable grip, else -P_const;
- position penalty: -|T| / torque_scale for a stable grip, else -position_const.
"""

import collections
import dataclasses
import math

import numpy as np

from grasp_common.angles import rpy_matrix
from grasp_vision.visual_valuation import d_diff, theta_diff

MOVE_ABOVE, DESCEND, CLOSE, LIFT, HOLD, LOWER = 1, 2, 3, 4, 5, 6
DONE, ABORTED = 9, 10  # grasp_msgs/TrialPhase


@dataclasses.dataclass
class ValuationParameters:
    tare_window: float = 0.15  # s
    hold_skip: float = 0.3  # s
    lift_threshold: float = 0.03  # N
    slip_fraction: float = 0.5
    d_scale: float = 100.0  # 1/m: 1 cm of displacement weighs like 1 rad
    p_const: float = 3.0  # larger than any Theta_diff + d_scale * D_diff
    torque_scale: float = 0.01  # N m
    position_const: float = 3.0
    isotropic_ratio: float = (
        0.85  # minor / major extent above which the least-inertia axis is undefined
    )
    # the lift step must stand this many standard deviations of the force's noise at rest
    # (the tare window): a wrench noisier than lift_threshold / noise_margin is not valued
    # (the simulator's 0.005 N is a third of that bound; a UR5e's 3.5 N, 230 times it)
    noise_margin: float = 2.0


@dataclasses.dataclass
class Valuation:
    lifted: bool = False
    stable: bool = False
    slipped: bool = False
    lift_force_step: float = 0.0
    hold_torque: float = 0.0
    theta_diff: float = 0.0
    d_diff: float = 0.0
    orientation_penalty: float = 0.0
    position_penalty: float = 0.0
    force_noise: float = 0.0  # N, the sample-to-sample noise's std at rest (the tare), the
    # largest axis (white_noise)
    torque_noise: float = 0.0  # N m, the same of the torque
    sensor_ok: bool = True  # False: the wrench was too noisy at rest for lift_threshold
    message: str = ''


def valuate(times, forces, torques, phases, before=None, after=None, params=None):
    """Value one trial. ``phases`` maps phase numbers to start times; ``before`` and
    ``after`` are ``(centre_xy, axis_angle)`` of the object before and after, or None,
    optionally with a third element, the silhouette's minor / major extent: where either
    exceeds ``isotropic_ratio`` (a disc, a square), the least-inertia axis is not defined
    by the shape, it turns with noise from one image to the next, and Theta_diff is not
    counted (a grip that did not move a standing cylinder would be valued 'moved')."""
    p = params or ValuationParameters()
    times, forces, torques = (
        np.asarray(times, float),
        np.asarray(forces, float),
        np.asarray(torques, float),
    )
    v = Valuation()
    if any(k not in phases for k in (DESCEND, HOLD, LOWER)):
        v.message = 'trial did not reach the hold'
        v.orientation_penalty, v.position_penalty = -p.p_const, -p.position_const
        return v
    tare = (times >= phases[DESCEND] - p.tare_window) & (times < phases[DESCEND])
    if tare.sum() < 3:  # samples lost on a busy machine: the last ones before the descent
        before = np.flatnonzero((times < phases[DESCEND]) & (times >= phases[DESCEND] - 1.0))
        tare = np.zeros_like(tare)
        tare[before[-36:]] = True
    hold = (times >= phases[HOLD] + p.hold_skip) & (times < phases[LOWER])
    if tare.sum() < 3 or hold.sum() < 8:
        v.message = f'too few wrench samples (tare {tare.sum()}, hold {hold.sum()})'
        v.orientation_penalty, v.position_penalty = -p.p_const, -p.position_const
        return v
    # the sensor's word on itself: valued all the same (one disturbed tare is no broken
    # sensor; the supervisor stops a goal whose trials are noisy several times running)
    v.force_noise, v.torque_noise = white_noise(forces[tare]), white_noise(torques[tare])
    v.sensor_ok = v.force_noise * p.noise_margin <= p.lift_threshold
    free_force, free_torque = forces[tare].mean(axis=0), torques[tare].mean(axis=0)
    held_force = forces[hold, 2] - free_force[2]
    v.lift_force_step = float(held_force.mean())
    v.lifted = v.lift_force_step > p.lift_threshold
    quarter = max(2, len(held_force) // 4)
    start, end = held_force[:quarter].mean(), held_force[-quarter:].mean()
    v.slipped = bool(v.lifted and (start - end) > p.slip_fraction * start)
    v.stable = v.lifted and not v.slipped
    v.hold_torque = float(torques[hold, 1].mean() - free_torque[1])
    if before is not None and after is not None:
        round_shape = any(len(o) > 2 and o[2] > p.isotropic_ratio for o in (before, after))
        v.theta_diff = 0.0 if round_shape else theta_diff(before[1], after[1])
        v.d_diff = d_diff(before[0], after[0])
    seen = before is not None and after is not None
    v.orientation_penalty = (
        -(v.theta_diff + p.d_scale * v.d_diff) if v.stable and seen else -p.p_const
    )
    v.orientation_penalty = max(v.orientation_penalty, -p.p_const)
    v.position_penalty = -abs(v.hold_torque) / p.torque_scale if v.stable else -p.position_const
    v.position_penalty = max(v.position_penalty, -p.position_const)
    v.message = 'stable' if v.stable else ('slipped' if v.slipped else 'not lifted')
    if not v.sensor_ok:
        v.message += '; ' + noise_message(v, p)
    return v


def noise_message(v, params=None):
    """What a valuation's noise figures say against the lift threshold."""
    p = params or ValuationParameters()
    return (
        f'wrench too noisy at rest: force std {v.force_noise:.4f} N, torque std '
        f'{v.torque_noise:.5f} N m; lift_threshold {p.lift_threshold:g} N needs a force std '
        f'under {p.lift_threshold / p.noise_margin:.4f} N (noise_margin {p.noise_margin:g})'
    )


def white_noise(samples):
    """The standard deviation of a stream's sample-to-sample noise, on its largest axis:
    from successive differences (a white noise of std s differs by s * sqrt(2)), so that a
    slow sway of the arm or a settling part, which the tare window may still hold, does not
    count as the sensor's noise."""
    steps = np.diff(np.asarray(samples, float), axis=0)
    if len(steps) < 2:
        return 0.0
    return float((steps.std(axis=0) / math.sqrt(2.0)).max())


rotation_from_rpy = rpy_matrix  # grasp_common.angles: about x, then y, then z


def in_valuation_frame(force, torque, rotation):
    """A wrench measured in the sensor's frame, in the valuation's (z along the approach,
    y along the closing direction): ``rotation`` takes sensor-frame vectors to it. The
    sensor's origin is taken to be the valuation frame's (a mount turned, not shifted)."""
    return rotation @ np.asarray(force, float), rotation @ np.asarray(torque, float)


def with_side_view(v, grade, success_grade=80.0, params=None):
    """The valuation with the side camera's word on stability (the ``hybrid`` strategy):
    a grip the wrist calls stable whose part the side camera sees hanging lower than a
    firm grip holds it (Kamon's grade under ``success_grade``: it tilted or turned in the
    fingers, which the wrench does not show, as a part that hangs about the grasp line
    pulls with little torque) is not stable; its penalties become the constants."""
    if not v.stable or grade >= success_grade:
        return v
    return _hanging(v, f'held, but hanging (side view grade {grade:.0f})', params)


def with_hold_view(v, hang, tolerance, params=None):
    """The valuation with the hand camera's view of the hold (``hold_view.hang``: how far
    the part hangs below a firm grip, m): a grip the wrist calls stable whose part hangs
    more than ``tolerance`` lower turned in the fingers during the lift, which the wrench
    does not show; it is not stable, its penalties become the constants. ``hang`` None (no
    view of the part in the hold) leaves the valuation as it is."""
    if not v.stable or hang is None or hang <= tolerance:
        return v
    return _hanging(v, f'held, but hanging {hang * 1000:.0f} mm low (hand camera)', params)


def with_grip_view(v, shift, tolerance, params=None):
    """The valuation with the hand camera's view of the grip (``grip_view.grip_shift``:
    how far, m, the part moved in the fingers between the close and the hold): a grip the
    wrist calls stable whose part moved more than ``tolerance`` turned or slid in the
    fingers during the lift, which neither the wrench nor the lowest point shows of a part
    that rolls about the grasp line; it is not stable, its penalties become the constants.
    ``shift`` None (no comparable views) leaves the valuation as it is."""
    if not v.stable or shift is None or shift <= tolerance:
        return v
    moved = 'out of view' if not np.isfinite(shift) else f'{shift * 1000:.1f} mm'
    return _hanging(v, f'held, but moved in the fingers ({moved}, hand camera)', params)


def _hanging(v, message, params):
    p = params or ValuationParameters()
    return dataclasses.replace(
        v,
        stable=False,
        orientation_penalty=-p.p_const,
        position_penalty=-p.position_const,
        message=message,
    )


class PendingTrials:
    """Each trial's phase events paired with the object's views before and after it.

    A trial is ready to value when it ended (``DONE``) and a usable view stamped at or
    after its end has come, or at once when it was ``ABORTED``. The phases and the views
    come on two topics, and a message lost on a busy machine and sent again comes late:
    the view after a trial may arrive before the trial's ``DONE``, so both orders are
    looked for (in trigger mode no later view comes to make up for it).
    Times are in seconds; ``tag`` is kept as the trial's latest (the node's stamp)."""

    def __init__(self, views=50):
        self.trials = {}
        self.views = collections.deque(maxlen=views)  # (time, usable, view), arrival order

    def phase(self, trial_id, phase, time, tag=None):
        """Record a phase event; returns ``[(trial_id, trial, after)]`` now ready, where
        ``trial`` has ``phases`` (phase -> time), ``before`` (a view or None) and ``tag``."""
        trial = self.trials.setdefault(trial_id, {'phases': {}, 'before': None})
        trial['phases'][phase] = time
        trial['tag'] = tag
        if phase == MOVE_ABOVE:
            usable = [v for t, ok, v in self.views if ok and t <= time]
            trial['before'] = usable[-1] if usable else None
        if phase == ABORTED:
            return [self._take(trial_id, None)]
        if phase == DONE:
            after = [v for t, ok, v in self.views if ok and t >= time]
            if after:
                return [self._take(trial_id, after[0])]
        return []

    def view(self, time, usable, view):
        """Record a view of the object; returns the trials it makes ready (as ``phase``)."""
        self.views.append((time, usable, view))
        if not usable:
            return []
        ended = [
            k for k, trial in self.trials.items() if trial['phases'].get(DONE, np.inf) <= time
        ]
        return [self._take(k, view) for k in ended]

    def _take(self, trial_id, after):
        return trial_id, self.trials.pop(trial_id), after
