"""Grasp geometry of the supervisor, in the object's own frame. No rclpy.

A grasp is kept relative to the object as the hand camera sees it: ``u`` along the
least-inertia axis and ``v`` across it from the centre of area, and the line's yaw
relative to the axis. The object moves a little with every trial; the grasp moves
with it.
"""

import dataclasses
import math
import typing

import numpy as np

from grasp_learner.sarsa import wrap_rotation
from grasp_learner.valuation import ValuationParameters
from grasp_vision.contour_search import Contour


@dataclasses.dataclass
class ObjectGrasp:
    u: float = 0.0  # m along the axis from the centre of area
    v: float = 0.0  # m across it
    yaw: float = math.pi / 2  # rad, grasp line relative to the axis
    direction: float = 0.0  # rad, relative to the axis: the part's run at the grasp
    # point, along which the position learner moves it (the
    # axis itself, or the medial-axis branch: an L's leg)

    def in_table(self, centre, axis):
        """``(x, y, yaw)`` in the table frame for the object at ``centre`` with ``axis``."""
        c, s = math.cos(axis), math.sin(axis)
        return (
            centre[0] + c * self.u - s * self.v,
            centre[1] + s * self.u + c * self.v,
            axis + self.yaw,
        )

    def rotated(self, phi):
        """The orientation learner's action: rotate the line, wrapped into +-90 deg of the
        axis normal (a parallel gripper's line has a period of 180 deg)."""
        return dataclasses.replace(
            self, yaw=math.pi / 2 + wrap_rotation(self.yaw - math.pi / 2 + phi)
        )

    def translated(self, dx, dy, limit):
        """The position learner's action: move the grasp point by ``dx`` along the part
        (``direction``: the least-inertia axis, or the medial-axis branch the grasp was
        put on, an L's leg) and ``dy`` across it, within +-limit of the centre of area (in
        u and v). A move along the axis from a point on an L's leg (the axis runs 45 deg
        to both legs) would soon leave the leg."""
        c, s = math.cos(self.direction), math.sin(self.direction)
        du, dv = c * dx - s * dy, s * dx + c * dy
        # a move that would leave the box stops on its edge, on its own line (a move back
        # then returns to where it came from; clipping u and v apart would bend it)
        t = 1.0
        for position, step in ((self.u, du), (self.v, dv)):
            if abs(position + step) > limit and step != 0.0:
                t = min(t, max(0.0, (math.copysign(limit, step) - position) / step))
        u, v = self.u + t * du, self.v + t * dv
        return dataclasses.replace(
            self, u=max(-limit, min(limit, u)), v=max(-limit, min(limit, v))
        )


def initial_grasp(centre, axis, contour, positions, parent):
    """Algorithm 1's initial grasp point: the centre of area, or, where that lies off the
    silhouette (an L, a ring), the nearest point of the medial axis, so that the first
    grasps land on the part. The line runs across the least-inertia axis at the centre of
    area, and across the medial-axis branch at a point on it: an L's least-inertia axis
    runs 45 deg to both legs, and a line across it closes on a leg obliquely, turning the
    L in the fingers (measured: 30-45 deg) or landing a finger on the other leg.

    ``contour``: the silhouette's vertices ``(x, y)``; ``positions`` and ``parent``: the
    medial-axis tree's nodes (table frame) and preorder parents."""
    points = np.asarray(contour, dtype=float).reshape(-1, 2)
    if len(points) < 3 or len(positions) < 2:
        return ObjectGrasp()
    boundary = Contour(points)
    if boundary.contains(centre):
        return ObjectGrasp()
    c = np.asarray(centre, dtype=float)
    best, nearest, branch = math.inf, None, None
    for node in range(1, len(parent)):
        a, b = np.asarray(positions[parent[node]], float), np.asarray(positions[node], float)
        d = b - a
        t = float(np.clip(np.dot(c - a, d) / max(float(np.dot(d, d)), 1e-18), 0.0, 1.0))
        q = a + t * d
        distance = float(np.linalg.norm(q - c))
        if distance < best:
            best, nearest, branch = distance, q, d
    nearest, branch = _across_the_part(boundary, nearest, branch)
    u, v = to_object_frame(centre, axis, nearest)
    along = wrap_rotation(math.atan2(branch[1], branch[0]) - axis)
    return ObjectGrasp(float(u), float(v), math.pi / 2 + wrap_rotation(along), along)


def _across_the_part(boundary, point, branch):
    """Centre a point of the medial-axis tree on the part, and turn its branch to the
    part's run there, from the silhouette: the tree's branches are straight segments
    between nodes, and an L's junction node lies off both legs' centre lines (measured:
    4-5 mm, the true medial axis bends there), so a point on a leg 25 mm from it lay 3 mm
    off the leg's centre line and the line 2 deg off square, and the closing fingers
    pushed the L 4-6 mm. The part's run is taken square to the mean of the contour's
    internal normals where the line across the branch meets it, and the point put
    half-way between those two crossings."""
    point = np.asarray(point, float)
    for _ in range(2):
        across = np.array([-branch[1], branch[0]]) / max(float(np.linalg.norm(branch)), 1e-12)
        ends = [boundary.ray(point, side * across) for side in (1.0, -1.0)]
        if not boundary.contains(point) or any(e is None for e in ends):
            break
        normals = [boundary.internal_normal(arc) for _, arc in ends]
        if any(n is None for n in normals) or float(normals[0] @ normals[1]) > -0.9:
            break  # no parallel sides there (a corner, a round end)
        width = normals[1] - normals[0]  # from the first crossing inwards, twice
        branch = (
            np.array([width[1], -width[0]])
            if float(np.dot([width[1], -width[0]], branch)) >= 0
            else np.array([-width[1], width[0]])
        )
        point = (ends[0][0] + ends[1][0]) / 2
    return point, branch


def to_object_frame(centre, axis, point):
    """``(u, v)`` of a table point in the object's frame (inverse of in_table's offset)."""
    dx, dy = point[0] - centre[0], point[1] - centre[1]
    c, s = math.cos(axis), math.sin(axis)
    return c * dx + s * dy, -s * dx + c * dy


def distance_from_line(point, x, y, yaw):
    """Distance (m) of a table point from the grasp line through ``(x, y)`` along the
    closing direction ``yaw``: what the hold torque about that line depends on."""
    return abs(-(point[0] - x) * math.sin(yaw) + (point[1] - y) * math.cos(yaw))


def position_torque(sensor_torque, executed_yaw, x_yaw):
    """The hold torque in the position learner's frame: positive when the centre of mass
    lies on the +x side of the grasp line, +x pointing at table yaw ``x_yaw`` (the grasp's
    ``direction`` in the table: see :meth:`ObjectGrasp.translated`).

    The wrist sensor's y axis is the hand's closing direction; the executor may turn the
    hand by pi (the same grasp for a parallel gripper), which flips the sensor's sign. The
    position learner's actions are translations along x, so its state must be too: the
    reading is projected with the angle between closing direction and x (a line along x
    cannot feel an offset along it).
    """
    return sensor_torque * math.sin(executed_yaw - x_yaw)


def continue_axis(axis, previous):
    """``axis`` or ``axis + pi``, whichever is nearer ``previous``: an elongated object's
    least-inertia axis is only defined modulo pi, and its object frame must not flip from
    one observation to the next."""
    turn = math.remainder(axis - previous, 2 * math.pi)
    if abs(turn) > math.pi / 2:
        axis = axis + math.pi if turn < 0 else axis - math.pi
    return math.remainder(axis, 2 * math.pi)


# ------------------------------------------------------------------ Algorithm 1
# What an episode that missed its goal hands on to the next one: its last grasp (Algorithm
# 1 as written), the last grasp that held stably when the last one did not, or its best.
@dataclasses.dataclass
class TrialSettings:
    """How the supervisor looks and grasps: the node's parameters and the in-process cell's."""

    view_height: float = 0.40  # m
    second_view_area: float = 3.0e-5  # m^2
    approach_height: float = 0.10  # m
    grasp_offset: float = 0.007  # m above half the object's height
    gripper_force: float = 20.0  # N
    hold_time: float = 0.8  # s
    max_opening: float = 0.08  # m
    search_view: tuple = (0.52, 0.0, 0.45)  # m: x, y, height to look for the object


HAND_ON = ('last', 'stable', 'best')


@dataclasses.dataclass
class AlgorithmParameters:
    steps_max: int = 30  # trials per goal at most
    orientation_steps: int = 4  # per orientation episode at most
    position_steps: int = 6  # per position episode at most
    orientation_tolerance: float = 0.3  # locally optimal: orientation penalty above -this
    torque_threshold: float = 0.002  # N m: globally optimal below
    lever_threshold: float = 0.0  # m: globally optimal also needs |T| / lift force step (the
    # centre of mass's distance from the grasp line, whatever the part weighs) below; 0: off
    grasp_limit: float = 0.06  # m: the grasp point stays this close to the centre
    hand_on: str = 'stable'  # what an episode that misses its goal hands on: HAND_ON
    start_on_part: bool = (
        True  # first grasp on the medial axis when the centre of area is off the part
    )
    position_unstable: int = 0  # a position episode ends after this many grips in a row that did
    # not hold (a local problem, the orientation learner's); 0: never
    optimal_after_orientation: bool = (
        True  # Algorithm 1's final test also after the orientation episode: a
    )
    # locally optimal grip that held with |T| under the threshold ends it
    optimal_needs_both: bool = (
        True  # the final test needs the local criterion too: a grip that held with
    )
    # |T| under the threshold but moved the object (the fingers closed on
    # it obliquely or off-centre and turned or pushed it) is not the optimal
    # grasp; False: the global alone (the paper's position test; Results)
    start_from_learned: bool = (
        True  # a known object's goal starts from its learned grasp, tried as it is first
    )
    shared_position_learner: str = ''  # a learner id: one position learner for every object
    # (its state (D, T) holds what the move depends on); '': one per object or family, chosen
    # by tree distance (Zhang & Roessler section 6)
    reorient_local: bool = True  # an orientation episode also when the grasp it starts from
    # was locally optimal in its last trial; False: the episode has met its goal with no
    # step, and the trial goes to the position learner (no gain measured on the train split:
    # docs/results/position_learner)
    veto_landing: bool = True  # a learner's grasp whose open fingers the hand camera sees
    # coming down on the part (features' fingers_clear false) is not executed: the learner
    # learns it as the failed trial it would be (the valuation's constant penalty) and
    # chooses again; a vetoed grasp is not a trial (docs/results/finger_veto)
    vetoes_max: int = 12  # vetoes per goal at most; then the learner's grasps are executed
    hold_view: bool = True  # a grip the wrist calls stable whose part the hand camera sees
    # hanging lower than a firm grip by more than hang_tolerance during the hold turned in
    # the fingers: not stable (grasp_vision/hold_view.py; docs/results/hold_view)
    hang_tolerance: float = 0.008  # m: where Kamon's side-view grade falls to 80
    grip_view: bool = True  # a grip the wrist calls stable whose part the hand camera sees
    # move in the fingers between the close and the hold by more than grip_shift_tolerance
    # turned or slid there: not stable (grasp_vision/grip_view.py; docs/results/grip_view)
    grip_shift_tolerance: float = 0.002  # m, chosen on the random_urdfs train split

    def __post_init__(self):
        if self.hand_on not in HAND_ON:
            raise ValueError(f"hand_on must be one of {', '.join(HAND_ON)}, not '{self.hand_on}'")


@dataclasses.dataclass
class LearningOutcome:
    grasp: ObjectGrasp = dataclasses.field(default_factory=ObjectGrasp)
    observation: object = None  # the last observation (the grasp's frame)
    steps: int = 0
    episodes: int = 0
    success: bool = False
    hold_torque: float = (
        0.0  # N m, position learner's frame (position_torque); at the end: the best's
    )
    orientation_penalties: list = dataclasses.field(default_factory=list)
    position_penalties: list = dataclasses.field(default_factory=list)
    orientation_steps_per_episode: list = dataclasses.field(default_factory=list)
    stable_grasp: tuple = None  # (grasp, hold torque, local) of the last trial that held stably
    local: bool = False  # the last trial of ``grasp`` was locally optimal (held, not moved)
    optimal: bool = False  # the last trial was optimal by both criteria (local and global)
    best: 'TrialScore' = None  # the goal's best trial by the cell's own valuation (grasp_score)
    last_grasp: ObjectGrasp = None  # the grasp of the goal's last trial
    vetoes: int = 0  # the learners' grasps not executed: the fingers would land on the part


@dataclasses.dataclass
class TrialScore:
    """One trial as the cell valued it, and its rank (:func:`grasp_score`)."""

    grasp: ObjectGrasp
    score: tuple
    stable: bool
    hold_torque: float  # N m, position learner's frame
    orientation_penalty: float
    step: int  # 1-based trial number within the goal
    optimal: bool  # by both criteria


def grasp_score(valuation, torque, params):
    """Rank of a trial by the cell's own valuation, higher is better: a grip that held
    (lifted, no slip) above one that did not; then one that did not move the object (the
    local criterion: a grip that turned or pushed the part may hang with a small torque
    about a pivot it made); then the least hold torque |T| (the centre of mass nearest the
    grasp line); then the least movement (orientation penalty)."""
    if not valuation.stable:
        return (0, 0, -math.inf, -math.inf)
    penalty = float(valuation.orientation_penalty)
    return (1, int(penalty > -params.orientation_tolerance), -abs(float(torque)), penalty)


def _score(out, params, valuation):
    """After a trial: keep it as the goal's best when it ranks above the best so far."""
    out.last_grasp = out.grasp
    score = grasp_score(valuation, out.hold_torque, params)
    if out.best is None or score > out.best.score:
        out.best = TrialScore(
            out.grasp,
            score,
            bool(valuation.stable),
            float(out.hold_torque),
            float(valuation.orientation_penalty),
            out.steps,
            out.optimal,
        )


def _remember(out, params, best, grasp, penalty, stable):
    """After a trial: note the last stable grasp; return the episode's best so far."""
    if stable:
        out.stable_grasp = (grasp, out.hold_torque, out.local)
    if params.hand_on == 'best' and (best is None or penalty > best[0]):
        return (penalty, grasp, out.hold_torque, out.local)
    return best


def _hand_on(out, params, best, last_stable):
    """An episode missed its goal: set what the next one starts from."""
    if params.hand_on == 'best' and best is not None:
        _, out.grasp, out.hold_torque, out.local = best
    elif params.hand_on == 'stable' and not last_stable and out.stable_grasp is not None:
        out.grasp, out.hold_torque, out.local = out.stable_grasp


def _locally_optimal(valuation, params):
    """The local criterion: the grip held and the object did not move."""
    return (
        bool(valuation.stable)
        and float(valuation.orientation_penalty) > -params.orientation_tolerance
    )


def _globally_optimal(valuation, params):
    """The global criterion: the grip held with the hold torque under the threshold (and,
    with ``lever_threshold``, the torque per unit of the part's weight, as the wrist felt
    it when the part left the table: the centre of mass's distance from the grasp line)."""
    if not valuation.stable or abs(valuation.hold_torque) >= params.torque_threshold:
        return False
    if params.lever_threshold <= 0.0:
        return True
    weight = float(getattr(valuation, 'lift_force_step', 0.0))
    return weight > 0.0 and abs(valuation.hold_torque) < params.lever_threshold * weight


def _position_state(cell, out):
    """The position learner's state (D, T) of the grasp in ``out``."""
    return [cell.features(out.grasp, out.observation).distance, out.hold_torque]


def orientation_state(features):
    return [features.length, features.theta1, features.theta2, features.theta3, features.theta4]


class Transition(typing.NamedTuple):
    """One Sarsa step of a learner: (s, a, r, s', a'); ``terminal`` ends the episode,
    ``episode_start`` marks its first step (the learner clears what an episode cut short
    left in its traces)."""

    state: list
    action: list
    reward: float
    next_state: list
    next_action: list
    terminal: bool
    episode_start: bool = False


@typing.runtime_checkable
class Cell(typing.Protocol):
    """What Algorithm 1 (:func:`learn_grasp`) drives: the sensors, the executor and the
    learners. The supervisor node implements it through ROS, the in-process cell
    (grasp_evaluation.in_process_cell) without DDS, the unit tests with scripted valuations."""

    def initial_grasp(self, obs) -> 'ObjectGrasp':
        """The first grasp on the object seen in ``obs`` (see :func:`initial_grasp`)."""

    def features(self, grasp, obs):
        """The vision's grasp features (``length``, ``theta1..4``, ``distance``) of an
        :class:`ObjectGrasp` on the object seen in ``obs``."""

    def select(self, kind, learner_id, state) -> list:
        """An action of learner ``kind`` ('orientation' or 'position') for ``state``."""

    def learn(self, kind, learner_id, transition: 'Transition'):
        """One Sarsa transition, committed before it returns."""

    def learn_trail(self, kind, learner_id, first_state, actions, final_reward):
        """An episode's composed actions from its first state (accumulating trails)."""

    def trial(self, grasp, obs, kind, episode, step) -> tuple:
        """One grasp trial: ``(valuation, obs_after, torque)``: the valuation's ``stable``,
        ``orientation_penalty``, ``position_penalty``, ``hold_torque`` (sensor frame), and
        ``torque`` in the position learner's frame (:func:`position_torque`)."""

    def report(self, outcome, kind, penalty):
        """Called after every step."""

    def cancelled(self) -> bool:
        """Whether the goal was cancelled."""


def learn_grasp(cell, observation, learner_id, params, grasp=None, try_first=False):
    """Zhang & Roessler's Algorithm 1 on one object.

    ``cell``: a :class:`Cell`. With ``params.start_on_part`` the first grasp is the cell's
    ``initial_grasp``, else the centre of area across the least-inertia axis.

    Orientation episodes run until the grip is locally optimal (stable, the object did not
    move) or ``orientation_steps``; position episodes until globally optimal (stable, hold
    torque under the threshold) or ``position_steps``; alternating until optimal or
    ``steps_max``. The final test: the position episode's goal (stable, the hold torque
    under the threshold), or with ``optimal_needs_both`` a grip optimal by both criteria
    (the object not moved either): a position episode that reached its goal with an
    object that moved (the closing fingers turned or pushed it) then hands over to the
    orientation learner again. With ``optimal_after_orientation`` the final test is also
    made after the orientation episode, so that a grasp found optimal there is not moved
    away from. A goal reached in several steps is also learned as an accumulating trail.

    With ``try_first`` the start ``grasp`` (a known object's learned grasp, or another
    scheme's proposal) is tried as it is before the learners act on it, and the goal ends
    there when that trial is optimal by both criteria; no learner learns from that trial.

    The outcome's ``grasp`` and ``hold_torque`` are those of the goal's best trial by the
    cell's own valuation (:func:`grasp_score`), not of its last (``last_grasp``).
    """
    if grasp is None:
        grasp = cell.initial_grasp(observation) if params.start_on_part else ObjectGrasp()
    elif params.veto_landing:
        grasp = _clear_start(cell, observation, grasp)
    out = LearningOutcome(grasp=grasp, observation=observation)
    if (
        try_first
        and params.steps_max > 0
        and not cell.cancelled()
        and first_trial(cell, out, params)
    ):
        out.success = True
        return _finish(out)
    while out.steps < params.steps_max and not cell.cancelled():
        out.episodes += 1
        steps_before = out.steps
        orientation_episode(
            cell, out, params, min(params.orientation_steps, params.steps_max - out.steps)
        )
        if params.optimal_after_orientation and out.optimal:
            out.success = True
            break
        if position_episode(
            cell, out, learner_id, params, min(params.position_steps, params.steps_max - out.steps)
        ) and (out.optimal or not params.optimal_needs_both):
            out.success = True
            break
        if out.steps == steps_before:  # no learner could act (position_steps 0, a skip)
            break
    return _finish(out)


def _clear_start(cell, observation, grasp):
    """A given start grasp (a known object's learned grasp, another scheme's proposal) whose
    open fingers the hand camera sees coming down on the part: its twin across the centre
    of area, when that one's fingers clear the part, else the cell's first grasp on the
    part when that one's do, else the grasp as it is. The object frame's axis is the
    least-inertia axis, defined modulo pi: an object presented again may come with its
    frame turned by pi, and a grasp learned in one frame lands on the part's mirror image
    in the other (an L's learned grip, off its diagonal axis, at the bend's inside)."""
    if cell.features(grasp, observation).fingers_clear:
        return grasp
    for other in (
        ObjectGrasp(-grasp.u, -grasp.v, grasp.yaw, grasp.direction),
        cell.initial_grasp(observation),
    ):
        if cell.features(other, observation).fingers_clear:
            return other
    return grasp


def _finish(out):
    """The goal's answer is its best trial's grasp."""
    if out.best is not None:
        out.grasp, out.hold_torque = out.best.grasp, out.best.hold_torque
    return out


def _valued_trial(cell, out, params, kind):
    """One trial of ``out.grasp`` (a ``kind`` step); updates ``out`` (the observation after
    it, the hold torque, the step count, whether it is locally and globally optimal, the
    goal's best) and returns ``(valuation, globally optimal)``."""
    episode = out.episodes if kind != 'start' else 0
    valuation, out.observation, out.hold_torque = cell.trial(
        out.grasp, out.observation, kind, episode, out.steps
    )
    out.steps += 1
    out.local = _locally_optimal(valuation, params)
    global_ = _globally_optimal(valuation, params)
    out.optimal = out.local and global_
    _score(out, params, valuation)
    return valuation, global_


def first_trial(cell, out, params):
    """The start grasp tried as it is (see learn_grasp's ``try_first``); True when optimal."""
    valuation, _ = _valued_trial(cell, out, params, 'start')
    cell.report(out, 'start', float(valuation.position_penalty))
    return out.optimal


def orientation_episode(cell, out, params, max_steps):
    """Orientation steps until the grip is locally optimal (stable, the object did not
    move) or ``max_steps``; updates ``out``; returns the number of steps taken and
    whether the goal was reached. A grasp whose last trial was locally optimal has met the
    episode's goal already: no step (unless ``params.reorient_local``)."""
    if out.local and not params.reorient_local:
        out.orientation_steps_per_episode.append(0)
        return 0, True
    trail, best, stable = [], None, True
    for _ in range(max(0, max_steps)):
        if cell.cancelled():
            break
        state = orientation_state(cell.features(out.grasp, out.observation))
        action, out.grasp = _unvetoed(
            cell, out, params, 'orientation', '', state, lambda g, a: g.rotated(a[0])
        )
        trail.append((state, action))
        valuation, _ = _valued_trial(cell, out, params, 'orientation')
        penalty = float(valuation.orientation_penalty)
        out.orientation_penalties.append(penalty)
        stable, local = bool(valuation.stable), out.local
        best = _remember(out, params, best, out.grasp, penalty, stable)
        next_state = orientation_state(cell.features(out.grasp, out.observation))
        next_action = list(cell.select('orientation', '', next_state))
        cell.learn(
            'orientation',
            '',
            Transition(state, action, penalty, next_state, next_action, local, len(trail) == 1),
        )
        cell.report(out, 'orientation', penalty)
        if local:
            if len(trail) > 1:
                cell.learn_trail('orientation', '', trail[0][0], [a for _, a in trail], penalty)
            break
    else:
        local = False
        _hand_on(out, params, best, stable)
    out.orientation_steps_per_episode.append(len(trail))
    return len(trail), bool(trail) and local


# what a vetoed grasp is learned as: the valuation of a trial that never reached the hold
_VALUATION = ValuationParameters()
_VETO_PENALTY = {'orientation': -_VALUATION.p_const, 'position': -_VALUATION.position_const}


def _unvetoed(cell, out, params, kind, learner_id, state, move):
    """The ``kind`` learner's action in ``state`` and the grasp it makes of ``out.grasp``
    (``move(grasp, action)``). With ``params.veto_landing``, a grasp whose open fingers the
    hand camera sees coming down on the part (its features' ``fingers_clear`` false) is
    not executed: the learner learns it alone, as the trial it would be (fingers on the
    part stop the descent: no hold, the valuation's constant penalty), its episode's
    traces left as they were, and chooses again; at most ``params.vetoes_max`` vetoes per
    goal."""
    while True:
        action = list(cell.select(kind, learner_id, state))
        grasp = move(out.grasp, action)
        if (
            not params.veto_landing
            or out.vetoes >= params.vetoes_max
            or cell.features(grasp, out.observation).fingers_clear
        ):
            return action, grasp
        out.vetoes += 1
        cell.learn_trail(kind, learner_id, state, [action], _VETO_PENALTY[kind])


def position_episode(cell, out, learner_id, params, max_steps):
    """Position steps until the grasp is globally optimal (stable, hold torque under the
    threshold), ``max_steps``, or ``params.position_unstable`` grips in a row that did not
    hold; updates ``out``; returns whether it is optimal."""
    trail, best, stable, unstable = [], None, True, 0
    for _ in range(max(0, max_steps)):
        if cell.cancelled():
            break
        state = _position_state(cell, out)
        action, out.grasp = _unvetoed(
            cell,
            out,
            params,
            'position',
            learner_id,
            state,
            lambda g, a: g.translated(a[0], a[1], params.grasp_limit),
        )
        trail.append((state, action))
        valuation, optimal = _valued_trial(cell, out, params, 'position')
        penalty = float(valuation.position_penalty)
        out.position_penalties.append(penalty)
        stable = bool(valuation.stable)
        best = _remember(out, params, best, out.grasp, penalty, stable)
        next_state = _position_state(cell, out)
        next_action = list(cell.select('position', learner_id, next_state))
        cell.learn(
            'position',
            learner_id,
            Transition(state, action, penalty, next_state, next_action, optimal, len(trail) == 1),
        )
        cell.report(out, 'position', penalty)
        if optimal:
            if len(trail) > 1:
                cell.learn_trail(
                    'position', learner_id, trail[0][0], [a for _, a in trail], penalty
                )
            return True
        unstable = 0 if stable else unstable + 1
        if params.position_unstable and unstable >= params.position_unstable:
            break
    _hand_on(out, params, best, stable)
    return False


def observe(look, obs, view_offset, second_view_area):
    """Look at the object seen in ``obs`` again; returns ``(observation, view_offset)``.

    ``look(x, y, yaw)`` centres the hand camera over a table point and returns the
    vision's observation (``centroid.x/y``, ``axis_angle``, ``occluded_area``,
    ``has_view_point``, ``view_point.x/y``). A part standing above the rest (a bolt on a
    ledge) hides the object behind it in perspective; when the vision reports more than
    ``second_view_area`` (m^2) so hidden, the camera is centred over the tall parts, and
    that offset (in the object's frame) is kept for the next looks. The axis continues
    the previous one rather than flipping by pi.
    """
    x, y, _ = ObjectGrasp(view_offset[0], view_offset[1], 0.0).in_table(
        (obs.centroid.x, obs.centroid.y), obs.axis_angle
    )
    seen = look(x, y, obs.axis_angle)
    seen.axis_angle = continue_axis(seen.axis_angle, obs.axis_angle)
    if seen.has_view_point and seen.occluded_area > second_view_area:
        view_offset = to_object_frame(
            (seen.centroid.x, seen.centroid.y),
            seen.axis_angle,
            (seen.view_point.x, seen.view_point.y),
        )
        axis = seen.axis_angle
        seen = look(seen.view_point.x, seen.view_point.y, axis)
        seen.axis_angle = continue_axis(seen.axis_angle, axis)
    return seen, view_offset


def learned_grasp_record(best):
    """A goal's best trial as the store keeps it (Store.save_grasp), or None when no
    trial held: a grasp that held nothing is not worth starting from."""
    if best is None or not best.stable:
        return None
    g = best.grasp
    return dict(
        u=g.u,
        v=g.v,
        yaw=g.yaw,
        direction=g.direction,
        hold_torque=best.hold_torque,
        orientation_penalty=best.orientation_penalty,
        stable=True,
    )


def grasp_from_record(record):
    """The :class:`ObjectGrasp` of a stored learned grasp."""
    return ObjectGrasp(
        float(record['u']), float(record['v']), float(record['yaw']), float(record['direction'])
    )


CASE_A, CASE_B, CASE_C = 0, 1, 2  # grasp_msgs/QuerySimilarObject


def position_learner_for(name, found, decision, similar_learner, create, shared=''):
    """Zhang & Roessler section 6: which position learner learns object ``name``, given
    the similarity library's answer. Case A reuses the nearest object's learner; B
    creates one for ``name`` as a copy of it; C (or nothing found) a fresh one.
    ``create(learner_id, copy_from)`` makes the learner (keeping one that exists). With
    ``shared`` (a learner id: ``AlgorithmParameters.shared_position_learner``) every object
    is learned by that one learner, whatever the library says."""
    if shared:
        create(shared, '')
        return shared
    if found and decision == CASE_A:
        return similar_learner
    create(name, similar_learner if found and decision == CASE_B else '')
    return name
