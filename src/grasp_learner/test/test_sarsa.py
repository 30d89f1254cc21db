"""Sarsa(lambda) on a small problem with a known optimum, and the accumulating trail."""

import math

import numpy as np
import pytest

from grasp_learner.bspline import BSplineApproximator, Dimension
from grasp_learner.sarsa import SarsaLearner, SarsaParameters, compose_rotations, wrap_rotation


def corridor_learner(trace, seed=0):
    # state: position 0..10 on a line; actions: step -1 or +1; goal at 10 (reward 0),
    # every step costs -1: the optimum is always +1
    q = BSplineApproximator([Dimension(0.0, 10.0, 10, 2), Dimension(-1.0, 1.0, 1, 2)])
    return SarsaLearner(
        q,
        [[-1.0], [1.0]],
        SarsaParameters(alpha=0.3, gamma=1.0, lam=0.8, epsilon=0.1, trace=trace),
        seed=seed,
    )


def run_episode(learner, start=0.0, limit=200):
    s = start
    a, _ = learner.select([s])
    for step in range(1, limit + 1):
        s2 = min(max(s + a[0], 0.0), 10.0)
        if s2 >= 10.0:
            learner.learn([s], a, -1.0, terminal=True)
            return step
        a2, _ = learner.select([s2])
        learner.learn([s], a, -1.0, [s2], a2)
        s, a = s2, a2
    learner.end_episode()
    return limit


@pytest.mark.parametrize('trace', ['replacing', 'accumulating'])
def test_learns_the_shortest_way_down_the_corridor(trace):
    learner = corridor_learner(trace)
    lengths = [run_episode(learner) for _ in range(60)]
    assert np.mean(lengths[:5]) > 15
    for s in range(10):
        action, _ = learner.select([float(s)], greedy=True)
        assert action[0] == 1.0, s
    assert learner.q_value([0.0], [1.0]) == pytest.approx(-10.0, abs=2.0)  # the true value


def test_terminal_step_target_is_the_reward_and_traces_clear():
    learner = corridor_learner('replacing')
    delta = learner.learn([9.0], [1.0], -1.0, terminal=True)
    assert delta == pytest.approx(-1.0)
    assert not learner.traces.any()


def test_an_episode_start_clears_what_an_episode_cut_short_left_in_the_traces():
    learner = corridor_learner('replacing')
    learner.learn([2.0], [1.0], -1.0, [3.0], [1.0])  # cut short: the traces stay
    left = learner.traces.copy()
    assert left.any()
    learner.learn([7.0], [-1.0], -1.0, [6.0], [-1.0], episode_start=True)
    indices, phi = learner.q.basis([7.0, -1.0])
    assert set(np.flatnonzero(learner.traces)) == set(indices[phi > 0])
    # the new episode's TD error did not move the old episode's state-action
    assert learner.q_value([2.0], [1.0]) == pytest.approx(-0.3)


def test_a_mirrored_learner_learns_each_step_for_its_mirror_image_too():
    q = BSplineApproximator([Dimension(-1.0, 1.0, 4, 2), Dimension(-1.0, 1.0, 2, 2)])
    learner = SarsaLearner(
        q, [[-1.0], [0.0], [1.0]], SarsaParameters(epsilon=0.0), mirror=q.mirror([0, 1])
    )
    learner.learn([0.3], [1.0], -1.0, [0.1], [-1.0])
    learner.learn([0.1], [-1.0], -0.2, terminal=True)
    for s, a in (([0.3], [1.0]), ([0.1], [-1.0]), ([0.7], [0.0])):
        assert learner.q_value(s, a) == pytest.approx(learner.q_value([-s[0]], [-a[0]]), abs=1e-12)
    assert learner.q_value([-0.3], [-1.0]) < 0.0  # never visited, learned from its mirror image


def test_wrap_and_compose_rotations():
    assert wrap_rotation(math.radians(100)) == pytest.approx(math.radians(-80))
    assert compose_rotations([math.radians(60)], [math.radians(50)])[0] == pytest.approx(
        math.radians(-70)
    )


def test_the_trail_teaches_the_composed_action():
    q = BSplineApproximator(
        [Dimension(0.0, 1.0, 1, 2), Dimension(-math.pi / 2, math.pi / 2, 6, 2)]
    )
    learner = SarsaLearner(
        q,
        np.linspace(-math.pi / 2, math.pi / 2, 13)[:, None],
        SarsaParameters(alpha=1.0, epsilon=0.0),
    )
    composed = compose_rotations([math.radians(30)], [math.radians(30)])
    # state and composed action on knots: one basis function is 1, so alpha = 1 sets Q exactly
    learner.learn_trail([0.0], [[math.radians(30)], [math.radians(30)]], 1.0, compose_rotations)
    assert learner.q_value([0.0], composed) == pytest.approx(1.0, abs=1e-9)
    assert learner.greedy([0.0])[0][0] == pytest.approx(math.radians(60))


@pytest.mark.parametrize('step', ['normalized', 'gradient'])
def test_the_step_between_knots(step):
    # (s, a) in the middle of a cell of five linear B-spline dimensions: sum(phi^2) = 0.5^5
    q = BSplineApproximator([Dimension(0.0, 1.0, 1, 2)] * 4 + [Dimension(-1.0, 1.0, 1, 2)])
    learner = SarsaLearner(q, [[0.0]], SarsaParameters(alpha=0.5, epsilon=0.0, step=step))
    state = [0.5, 0.5, 0.5, 0.5]
    learner.learn(state, [0.0], -1.0, terminal=True)
    moved = learner.q_value(state, [0.0])
    if step == 'normalized':
        assert moved == pytest.approx(-0.5)  # alpha * delta, wherever the point lies
    else:
        assert moved == pytest.approx(-0.5 * 0.5**5)  # the paper's gradient step: sum(phi^2) of it
    with pytest.raises(ValueError, match='step must be'):
        SarsaParameters(step='newton').check()


def rotation_learner(ties, seed=0):
    """One state; 13 rotations 15 deg apart on phi knots 30 deg apart (the orientation
    learner's action grid)."""
    q = BSplineApproximator(
        [Dimension(0.0, 1.0, 1, 2), Dimension(-math.pi / 2, math.pi / 2, 6, 2)]
    )
    q.weights[:] = -1.0  # the orientation learner's initial_q
    return SarsaLearner(
        q,
        np.linspace(-math.pi / 2, math.pi / 2, 13)[:, None],
        SarsaParameters(alpha=0.5, epsilon=0.0, ties=ties),
        seed=seed,
    )


def test_ties_least_takes_the_smallest_of_equally_valued_actions():
    # a reward at +15 deg, midway between the knots at 0 and 30 deg, raises both knots
    # alike: 0, 15 and 30 deg tie exactly
    chosen = {}
    for ties in ('random', 'least'):
        chosen[ties] = set()
        for seed in range(20):
            learner = rotation_learner(ties, seed)
            learner.learn([0.0], [math.radians(15)], -0.27, terminal=True)
            values = [learner.q_value([0.0], [math.radians(d)]) for d in (0, 15, 30)]
            assert max(values) - min(values) < 1e-12
            chosen[ties].add(round(math.degrees(learner.greedy([0.0])[0][0])))
    assert chosen['least'] == {0}
    assert chosen['random'] == {0, 15, 30}


def test_ties_least_keeps_a_strictly_better_action_and_breaks_equal_sizes_at_random():
    learner = rotation_learner('least')
    learner.learn([0.0], [math.radians(60)], 0.0, terminal=True)  # on its knot: 60 deg best
    assert learner.greedy([0.0])[0][0] == pytest.approx(math.radians(60))
    signs = {np.sign(rotation_learner('least', seed).greedy([0.0])[0][0]) for seed in range(20)}
    assert signs == {0.0}  # a flat Q: no turn at all
    with pytest.raises(ValueError, match='ties'):
        SarsaParameters(ties='smallest').check()
