"""The supervisor's object-frame geometry, against hand-worked cases."""

import math

import numpy as np
import pytest

from grasp_common.store import Store
from grasp_learner.learner_core import ORIENTATION, PersistentLearner
from grasp_learner.supervisor_core import (
    ObjectGrasp,
    continue_axis,
    position_torque,
    to_object_frame,
)


def test_position_torque_is_the_same_whichever_way_the_hand_turned():
    # the centre of mass on the +x side (x: along the axis, yaw 0.3); the executor closed
    # along yaw or yaw + pi, and the sensor's y axis (closing direction) and with it the
    # reading flipped
    axis = 0.3
    reading = -0.0065  # N m, hand closing along axis - pi/2
    assert position_torque(reading, axis - math.pi / 2, axis) == pytest.approx(0.0065)
    assert position_torque(-reading, axis + math.pi / 2, axis) == pytest.approx(0.0065)
    # a grasp line along x cannot feel an offset along it
    assert position_torque(reading, axis, axis) == pytest.approx(0.0, abs=1e-12)


def test_position_moves_run_along_the_part():
    # on the axis (direction 0): x is along the axis, y across it (the u, v of the object frame)
    moved = ObjectGrasp(0.01, 0.0, math.pi / 2).translated(0.02, 0.005, 0.06)
    assert (moved.u, moved.v, moved.yaw, moved.direction) == pytest.approx(
        (0.03, 0.005, math.pi / 2, 0.0)
    )
    # on an L's leg, 45 deg to the axis, the line across it: x moves along the leg,
    # perpendicular to the line, whatever the line's rotation
    grasp = ObjectGrasp(0.0, -0.02, 3 * math.pi / 4, math.pi / 4)
    for g in (grasp, grasp.rotated(0.3)):
        moved = g.translated(0.01, 0.0, 0.06)
        step = np.subtract(moved.in_table((0.5, 0.1), 0.4)[:2], g.in_table((0.5, 0.1), 0.4)[:2])
        leg = 0.4 + math.pi / 4
        assert step == pytest.approx((0.01 * math.cos(leg), 0.01 * math.sin(leg)))
        assert (moved.yaw, moved.direction) == (g.yaw, g.direction)
    assert grasp.rotated(0.3).direction == grasp.direction
    assert ObjectGrasp(0.05, 0.0).translated(0.03, 0.0, 0.06).u == pytest.approx(0.06)

    # a move that meets the limit stops on its own line, so the move back returns
    def off_line(a, b):  # distance of b from the line of x moves through a
        return np.subtract((b.u, b.v), (a.u, a.v)) @ (
            -math.sin(a.direction),
            math.cos(a.direction),
        )

    far = grasp.translated(0.09, 0.0, 0.06)
    assert max(abs(far.u), abs(far.v)) == pytest.approx(0.06)
    assert off_line(grasp, far) == pytest.approx(0.0, abs=1e-12)
    assert off_line(grasp, far.translated(-0.09, 0.0, 0.06)) == pytest.approx(0.0, abs=1e-12)


def test_the_axis_continues_instead_of_flipping():
    assert continue_axis(-1.55, 1.55) == pytest.approx(-1.55 + math.pi)
    assert continue_axis(1.55, -1.55) == pytest.approx(1.55 - math.pi)
    assert continue_axis(0.2, 0.1) == pytest.approx(0.2)
    assert continue_axis(-1.5, 1.6 + math.pi) == pytest.approx(-1.5)


def test_object_frame_round_trip():
    grasp = ObjectGrasp(0.02, -0.005, 1.0)
    x, y, _ = grasp.in_table((0.5, 0.1), 0.7)
    assert to_object_frame((0.5, 0.1), 0.7, (x, y)) == pytest.approx((0.02, -0.005))


def test_the_first_grasp_lands_on_the_part():
    from grasp_learner.supervisor_core import initial_grasp

    # an L: leg A along x, leg B up from its left end; medial axis: the corner to both ends
    outline = [
        (-0.0625, -0.0125),
        (0.0625, -0.0125),
        (0.0625, 0.0125),
        (-0.0375, 0.0125),
        (-0.0375, 0.1125),
        (-0.0625, 0.1125),
    ]
    nodes, parent = [(-0.05, 0.0), (0.05, 0.0), (-0.05, 0.1)], [-1, 0, 0]
    # a centre of area in the notch: the nearest axis point is (-0.02, 0.0) on leg A, 28 mm
    # away (leg B's axis is 30 mm away); in the object's frame, the axis along x
    grasp = initial_grasp((-0.02, 0.028), 0.0, outline, nodes, parent)
    assert (grasp.u, grasp.v, grasp.yaw) == pytest.approx((0.0, -0.028, math.pi / 2))
    # the same with the axis along y: u and v swap roles; the line still crosses leg A
    grasp = initial_grasp((-0.02, 0.028), math.pi / 2, outline, nodes, parent)
    assert (grasp.u, grasp.v) == pytest.approx((-0.028, 0.0))
    assert math.cos(grasp.yaw + math.pi / 2) == pytest.approx(0.0, abs=1e-9)
    # an axis 45 deg to the legs (an L's least-inertia axis): the line crosses leg A, not the axis
    grasp = initial_grasp((-0.02, 0.028), math.pi / 4, outline, nodes, parent)
    x, y, yaw = grasp.in_table((-0.02, 0.028), math.pi / 4)
    assert (x, y) == pytest.approx((-0.02, 0.0))
    assert math.cos(yaw) == pytest.approx(0.0, abs=1e-9)
    assert abs(grasp.yaw - math.pi / 2) <= math.pi / 2
    # and the position learner's moves run along leg A
    assert math.sin(math.pi / 4 + grasp.direction) == pytest.approx(0.0, abs=1e-9)
    # a tree whose junction node lies off the legs' centre lines (the true medial axis bends
    # near an L's corner; the tree's branches are straight): the point is centred on leg A
    # between its edges and the line squared to them, from the outline
    bent = [(-0.046, 0.004), (0.05, 0.0), (-0.05, 0.1)]
    grasp = initial_grasp((-0.02, 0.028), math.pi / 4, outline, bent, parent)
    x, y, yaw = grasp.in_table((-0.02, 0.028), math.pi / 4)
    assert y == pytest.approx(0.0, abs=1e-9) and x == pytest.approx(-0.02, abs=0.002)
    assert math.cos(yaw) == pytest.approx(0.0, abs=1e-9)
    assert math.sin(math.pi / 4 + grasp.direction) == pytest.approx(0.0, abs=1e-9)
    # a centre of area on the part: it stays the first grasp
    assert initial_grasp((0.0, 0.0), 0.3, outline, nodes, parent) == ObjectGrasp()
    # no tree: nothing better to go by
    assert initial_grasp((-0.02, 0.028), 0.0, outline, [(0.0, 0.0)], [-1]) == ObjectGrasp()


def test_trail_requests_are_checked_and_composed(tmp_path):
    learner = PersistentLearner(Store(str(tmp_path / 'cell.db')), 'orientation', ORIENTATION)
    state = [0.022, 1.4, 1.5, 1.5, 1.3]
    with pytest.raises(ValueError, match='multiple of 1'):
        learner.learn_trail(state, [], -0.1)
    with pytest.raises(ValueError, match='finite'):
        learner.learn_trail(state, [0.5, math.nan], -0.1)
    with pytest.raises(ValueError, match='reward must be finite'):
        learner.learn_trail(state, [0.5, 0.5], math.inf)
    composed = np.array([math.radians(60.0)])  # 30 deg + 30 deg, an action of the set
    before = learner.sarsa.q_value(state, composed)
    _, phi = learner.sarsa.q.basis(np.concatenate([state, composed]))
    learner.learn_trail(state, [math.radians(30.0), math.radians(30.0)], -0.05)
    # one terminal step on the composed action: the normalized step moves Q there by alpha * delta
    expected = before + 0.5 * (-0.05 - before)
    assert learner.sarsa.q_value(state, composed) == pytest.approx(expected)
    assert (
        learner.steps == 0
        and Store(str(tmp_path / 'cell.db')).load_learner('orientation')[2] is not None
    )


class ScriptedCell:
    """Algorithm 1's cell with scripted valuations: rotations by the given actions, the
    penalties in order."""

    def __init__(self, actions, penalties, stable, torques=None):
        self.actions, self.penalties, self.stable = list(actions), list(penalties), list(stable)
        self.torques = None if torques is None else list(torques)
        self.learned, self.kinds, self.trails = [], [], []

    def initial_grasp(self, obs):
        return ObjectGrasp()

    def features(self, grasp, obs):
        from types import SimpleNamespace

        return SimpleNamespace(
            length=0.02,
            theta1=1.5,
            theta2=1.5,
            theta3=1.5,
            theta4=1.5,
            distance=0.0,
            fingers_clear=self.fingers_clear(grasp),
        )

    def fingers_clear(self, grasp):
        return True

    def select(self, kind, learner_id, state):
        return [self.actions[0]] if kind == 'orientation' else [0.01, 0.0]

    def trial(self, grasp, obs, kind, episode, step):
        from types import SimpleNamespace

        self.kinds.append(kind)
        self.actions.pop(0)
        penalty, stable = self.penalties.pop(0), self.stable.pop(0)
        torque = 0.01 * (1 + len(self.penalties)) if self.torques is None else self.torques.pop(0)
        v = SimpleNamespace(
            stable=stable,
            orientation_penalty=penalty,
            position_penalty=penalty,
            hold_torque=torque,
        )
        return v, obs, v.hold_torque

    def learn(self, kind, learner_id, transition):
        self.learned.append((kind, learner_id, *transition))

    def learn_trail(self, *args):
        self.trails.append(args)

    def report(self, *args):
        pass

    def cancelled(self):
        return False


class LandingCell(ScriptedCell):
    """The learner proposes the rotations of ``proposals`` in turn; a grasp whose yaw is in
    ``landing`` has the hand camera see its fingers come down on the part."""

    def __init__(self, proposals, landing, penalties, stable):
        super().__init__([0.0] * len(penalties), penalties, stable)
        self.proposals, self.landing, self.executed = list(proposals), landing, []

    def fingers_clear(self, grasp):
        return not any(math.isclose(grasp.yaw, y) for y in self.landing)

    def select(self, kind, learner_id, state):
        return [self.proposals[0] if self.proposals else 0.0]  # then: the Sarsa step's a'

    def trial(self, grasp, obs, kind, episode, step):
        self.executed.append(grasp.yaw)
        self.proposals.pop(0)
        return super().trial(grasp, obs, kind, episode, step)

    def learn_trail(self, *args):
        super().learn_trail(*args)
        if len(args[3]) == 1:  # a vetoed proposal: the learner chooses again
            self.proposals.pop(0)


class MirroredStartCell(ScriptedCell):
    """A known object's learned grasp at u = +20 mm lands a finger on the part; its twin
    across the centre of area (u = -20 mm) and the first grasp (u = 0) do not."""

    def __init__(self, clear):
        super().__init__([0.0], [-0.01], [True], torques=[0.0])
        self.clear, self.executed = clear, []

    def fingers_clear(self, grasp):
        return self.clear(grasp)

    def initial_grasp(self, obs):
        return ObjectGrasp(0.0, 0.0)

    def trial(self, grasp, obs, kind, episode, step):
        self.executed.append((kind, round(grasp.u, 3)))
        return super().trial(grasp, obs, kind, episode, step)


@pytest.mark.parametrize(
    'clear, veto, started',
    [
        (lambda g: g.u < 0.01, True, -0.02),  # the twin clears the part: the twin
        (lambda g: abs(g.u) < 0.01, True, 0.0),  # only the first grasp does: that one
        (lambda g: False, True, 0.02),  # none does: the learned grasp as it is
        (lambda g: g.u < 0.01, False, 0.02),  # no veto: the learned grasp as it is
    ],
)
def test_a_learned_start_grasp_on_the_part_is_tried_from_its_twin(clear, veto, started):
    from grasp_learner.supervisor_core import AlgorithmParameters, learn_grasp

    cell = MirroredStartCell(clear)
    params = AlgorithmParameters(steps_max=1, veto_landing=veto)
    out = learn_grasp(cell, None, 'x', params, ObjectGrasp(0.02, 0.0), try_first=True)
    assert cell.executed == [('start', started)] and out.success


@pytest.mark.parametrize(
    'veto, vetoes_max, executed, vetoes',
    [
        (True, 12, [0.2], 2),  # both landing proposals vetoed, the third executed
        (True, 1, [0.6], 1),  # one veto allowed: the second landing proposal runs
        (False, 12, [0.4], 0),  # no veto: the first proposal runs as it is
    ],
)
def test_a_grasp_whose_fingers_land_on_the_part_is_learned_without_a_trial(
    veto, vetoes_max, executed, vetoes
):
    from grasp_learner.supervisor_core import (
        AlgorithmParameters,
        LearningOutcome,
        orientation_episode,
    )

    half = math.pi / 2
    # rotations 0.4 and 0.6 from the start put a finger on the part; 0.2 does not
    cell = LandingCell([0.4, 0.6, 0.2], [half + 0.4, half + 0.6], [-0.1], [True])
    out = LearningOutcome(grasp=ObjectGrasp(), observation=None)
    params = AlgorithmParameters(veto_landing=veto, vetoes_max=vetoes_max)
    steps, reached = orientation_episode(cell, out, params, 1)
    assert steps == 1 and reached and out.vetoes == vetoes
    assert cell.executed == pytest.approx([half + e for e in executed])
    # each veto learned alone, as a trial that never held: the valuation's constant penalty
    assert [(t[0], t[3], t[4]) for t in cell.trails] == [
        ('orientation', [[a]], -3.0) for a in (0.4, 0.6)[:vetoes]
    ]
    # the executed step is the episode's first Sarsa step
    assert len(cell.learned) == 1 and cell.learned[0][3] == pytest.approx(executed)
    assert cell.learned[0][-1]  # episode_start


@pytest.mark.parametrize(
    'hand_on, penalties, stable, turned',
    [
        # penalties -1.0, -0.5 (the best, still not locally optimal), -3.0 (did not hold)
        ('last', [-1.0, -0.5, -3.0], [True, True, False], 3),
        ('best', [-1.0, -0.5, -3.0], [True, True, False], 2),
        ('stable', [-1.0, -0.5, -3.0], [True, True, False], 2),
        # every grip held, the first best: 'stable' keeps the last, 'best' the first
        ('stable', [-0.5, -1.0, -1.2], [True, True, True], 3),
        ('best', [-0.5, -1.0, -1.2], [True, True, True], 1),
        # none held: nothing stable to go back to
        ('stable', [-3.0, -3.0, -3.0], [False, False, False], 3),
    ],
)
def test_an_episode_that_misses_hands_on_what_hand_on_says(hand_on, penalties, stable, turned):
    from grasp_learner.supervisor_core import (
        AlgorithmParameters,
        LearningOutcome,
        orientation_episode,
    )

    # three rotations of 0.2 rad
    cell = ScriptedCell([0.2, 0.2, 0.2, 0.2], penalties, stable)
    out = LearningOutcome(grasp=ObjectGrasp(), observation=None)
    steps, reached = orientation_episode(cell, out, AlgorithmParameters(hand_on=hand_on), 3)
    assert (steps, reached) == (3, False) and len(cell.learned) == 3
    assert [learned[-1] for learned in cell.learned] == [True, False, False]  # episode_start
    assert out.grasp.yaw == pytest.approx(math.pi / 2 + turned * 0.2)


def test_an_unknown_hand_on_is_refused():
    from grasp_learner.supervisor_core import AlgorithmParameters, learn_grasp

    with pytest.raises(ValueError, match='hand_on must be one of last, stable, best'):
        learn_grasp(ScriptedCell([], [], []), None, 'x', AlgorithmParameters(hand_on='first'))


@pytest.mark.parametrize('limit, steps', [(0, 5), (2, 3)])
def test_a_position_episode_whose_grips_do_not_hold_goes_back_to_the_orientation_learner(
    limit, steps
):
    from grasp_learner.supervisor_core import (
        AlgorithmParameters,
        LearningOutcome,
        position_episode,
    )

    # held, then nothing holds: with the limit at 2 the episode ends on the second miss in a row
    cell = ScriptedCell(
        [0.0] * 6, [-0.5, -3.0, -3.0, -3.0, -3.0], [True, False, False, False, False]
    )
    out = LearningOutcome(grasp=ObjectGrasp(), observation=None)
    reached = position_episode(cell, out, 'p', AlgorithmParameters(position_unstable=limit), 5)
    assert not reached and out.steps == steps and len(cell.learned) == steps
    assert [learned[-1] for learned in cell.learned] == [True] + [False] * (steps - 1)


@pytest.mark.parametrize(
    'after_orientation, steps, kinds',
    [(True, 2, ['orientation'] * 2), (False, 3, ['orientation'] * 2 + ['position'])],
)
def test_a_grip_optimal_by_both_criteria_after_the_orientation_episode_ends_the_goal(
    after_orientation, steps, kinds
):
    from grasp_learner.supervisor_core import AlgorithmParameters, learn_grasp

    # the second rotation: locally optimal (-0.1), held, 1 mN m: optimal by both criteria;
    # without the test after the orientation episode the position learner moves it (held, 1 mN m)
    cell = ScriptedCell(
        [0.3, 0.3, 0.3], [-1.0, -0.1, -0.1], [True, True, True], [0.004, 0.001, 0.001]
    )
    out = learn_grasp(
        cell,
        None,
        'p',
        AlgorithmParameters(steps_max=6, optimal_after_orientation=after_orientation),
        grasp=ObjectGrasp(),
    )
    assert out.success and out.steps == steps and cell.kinds == kinds


@pytest.mark.parametrize('needs_both, steps', [(True, 4), (False, 2)])
def test_a_grip_under_the_torque_threshold_that_moved_the_object_is_not_the_optimal_grasp(
    needs_both, steps
):
    from grasp_learner.supervisor_core import AlgorithmParameters, learn_grasp

    # orientation (moved), position: held at 1 mN m but the object moved (-1.0: it pivoted and
    # hung); orientation (not moved, 4 mN m), position: held at 1 mN m, not moved
    cell = ScriptedCell(
        [0.3] * 5, [-1.0, -1.0, -0.1, -0.1], [True] * 4, [0.004, 0.001, 0.004, 0.001]
    )
    params = AlgorithmParameters(
        steps_max=4, orientation_steps=1, position_steps=1, optimal_needs_both=needs_both
    )
    out = learn_grasp(cell, None, 'p', params, grasp=ObjectGrasp())
    assert out.success and out.steps == steps


def test_the_goal_answers_with_its_best_trial_not_its_last():
    from grasp_learner.supervisor_core import AlgorithmParameters, learn_grasp

    # orientation: the second rotation is locally optimal (held, not moved, 3 mN m); position:
    # held at 2.5 mN m, then dropped (not stable), then held but moved the object at 0.5 mN m
    cell = ScriptedCell(
        [0.3] * 6,
        [-1.0, -0.1, -0.1, -3.0, -1.5],
        [True, True, True, False, True],
        [0.004, 0.003, 0.0025, 0.0, 0.0005],
    )
    params = AlgorithmParameters(steps_max=5, orientation_steps=2, position_steps=3)
    out = learn_grasp(cell, None, 'p', params, grasp=ObjectGrasp())
    assert not out.success and out.steps == 5
    # the third trial: held, did not move it, least |T| among those
    assert out.best.step == 3 and out.hold_torque == pytest.approx(0.0025)
    assert (out.grasp.u, out.grasp.yaw) == pytest.approx((0.01, math.pi / 2 + 0.6))
    assert (out.last_grasp.u, out.last_grasp.yaw) == pytest.approx((0.03, math.pi / 2 + 0.6))


def test_grasp_score_ranks_held_then_unmoved_then_torque():
    from types import SimpleNamespace as V

    from grasp_learner.supervisor_core import AlgorithmParameters, grasp_score

    p = AlgorithmParameters()
    dropped = grasp_score(V(stable=False, orientation_penalty=-3.0), 0.0, p)
    moved = grasp_score(V(stable=True, orientation_penalty=-0.8), 0.0001, p)
    unmoved_heavy = grasp_score(V(stable=True, orientation_penalty=-0.1), 0.004, p)
    unmoved_light = grasp_score(V(stable=True, orientation_penalty=-0.2), -0.001, p)
    assert dropped < moved < unmoved_heavy < unmoved_light


@pytest.mark.parametrize(
    'penalty, torque, steps, learned', [(-0.1, 0.001, 1, 0), (-0.1, 0.004, 2, 1)]
)
def test_a_known_grasp_is_tried_as_it_is_first(penalty, torque, steps, learned):
    from grasp_learner.supervisor_core import AlgorithmParameters, learn_grasp

    # the start grasp (u = 10 mm) optimal: one trial, nothing learned; else the learners go on
    cell = ScriptedCell([0.0, 0.3, 0.3], [penalty, -0.1], [True, True], [torque, 0.001])
    start = ObjectGrasp(0.01, 0.0)
    out = learn_grasp(
        cell, None, 'p', AlgorithmParameters(steps_max=4), grasp=start, try_first=True
    )
    assert out.success and out.steps == steps and len(cell.learned) == learned
    assert cell.kinds[0] == 'start'
    assert out.grasp.u == pytest.approx(0.01)


def test_distance_from_the_grasp_line_by_hand():
    from grasp_learner.supervisor_core import distance_from_line

    # a line through (0.5, 0) closing along y (yaw pi/2): a point 20 mm along x is 20 mm off it
    assert distance_from_line((0.52, 0.3), 0.5, 0.0, math.pi / 2) == pytest.approx(0.02)
    assert distance_from_line((0.5, -0.1), 0.5, 0.0, math.pi / 2) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize(
    'reorient, kinds', [(False, ['start', 'position']), (True, ['start', 'orientation'])]
)
def test_a_locally_optimal_start_grasp_goes_straight_to_the_position_learner(reorient, kinds):
    from grasp_learner.supervisor_core import AlgorithmParameters, learn_grasp

    # the start grasp held and did not move the part (-0.1), 4 mN m: the orientation
    # episode's goal is met, so the next trial is the position learner's (or, with
    # reorient_local, one more rotation first); the second trial is optimal either way
    cell = ScriptedCell([0.0, 0.3, 0.3], [-0.1, -0.1], [True, True], [0.004, 0.001])
    params = AlgorithmParameters(steps_max=4, reorient_local=reorient)
    out = learn_grasp(cell, None, 'p', params, grasp=ObjectGrasp(0.01, 0.0), try_first=True)
    assert out.success and cell.kinds == kinds
    assert [learned[0] for learned in cell.learned] == [kinds[1]]


def test_no_step_at_all_ends_the_goal_instead_of_looping():
    from grasp_learner.supervisor_core import AlgorithmParameters, learn_grasp

    # locally optimal start, not globally; no position step allowed: nothing can act
    cell = ScriptedCell([0.0], [-0.1], [True], [0.004])
    params = AlgorithmParameters(steps_max=4, position_steps=0, reorient_local=False)
    out = learn_grasp(cell, None, 'p', params, grasp=ObjectGrasp(), try_first=True)
    assert not out.success and out.steps == 1


@pytest.mark.parametrize(
    'lever_threshold, weight, optimal',
    [
        (0.0, 0.2, True),  # off: 1.5 mN m is under the 2 mN m threshold
        (0.005, 0.2, False),  # a 20 g part: 1.5 mN m is 7.5 mm off its centre of mass
        (0.01, 0.2, True),
        (0.005, 0.5, True),  # a 51 g part: 3 mm
        (0.005, 0.0, False),  # no weight felt: no lever known, not optimal
    ],
)
def test_the_lever_threshold_judges_the_torque_by_the_parts_weight(
    lever_threshold, weight, optimal
):
    from types import SimpleNamespace as V

    from grasp_learner.supervisor_core import AlgorithmParameters, _globally_optimal

    valuation = V(stable=True, hold_torque=-0.0015, lift_force_step=weight)
    params = AlgorithmParameters(lever_threshold=lever_threshold)
    assert _globally_optimal(valuation, params) is optimal


@pytest.mark.parametrize(
    'found, decision, shared, learner, created',
    [
        (True, 0, '', 'ledge_5', []),  # case A: the nearest object's learner as it is
        (True, 1, '', 'new', [('new', 'ledge_5')]),  # B: a copy of it
        (True, 2, '', 'new', [('new', '')]),  # C: a fresh one
        (False, 0, '', 'new', [('new', '')]),  # an empty library: a fresh one
        (True, 0, 'all', 'all', [('all', '')]),  # shared: one learner, whatever was found
        (False, 2, 'all', 'all', [('all', '')]),
    ],
)
def test_the_position_learner_by_case_or_shared(found, decision, shared, learner, created):
    from grasp_learner.supervisor_core import position_learner_for

    made = []
    chosen = position_learner_for(
        'new', found, decision, 'ledge_5', lambda *a: made.append(a), shared
    )
    assert chosen == learner and made == created
