"""The two learners of Zhang & Roessler as persistent Sarsa learners. No rclpy.

- orientation learner: state (L, Theta1..Theta4), action a rotation phi in [-90, 90] deg;
  one learner for every object (local criteria).
- position learner: state (D, T), action a translation (x, y) of the grasp point; one
  instance per object or object family, created fresh or as a copy of another.

Each step is committed to the store before the call returns.
"""

import copy
import math

import numpy as np

from grasp_learner.bspline import BSplineApproximator, Dimension
from grasp_learner.sarsa import (
    SarsaLearner,
    SarsaParameters,
    compose_rotations,
    compose_translations,
)

ORIENTATION = 'orientation'
POSITION = 'position'

# Sarsa(lambda) of both learners (the paper's alpha, gamma, lambda, epsilon)
SARSA = {
    'alpha': 0.5,
    'gamma': 0.9,
    'lam': 0.7,
    'epsilon': 0.1,
    'trace': 'replacing',
    'step': 'normalized',
}

DEFAULTS = {
    ORIENTATION: {
        # L (m), Theta1..4 (rad, directed: [0, pi)), phi (rad); phi linear (quadratic on 60
        # deg knots narrowed the Fig. 9 gain: docs/results/fig9_phi_quadratic)
        'dimensions': [[0.0, 0.08, 2, 2]]
        + [[0.0, math.pi, 2, 2]] * 4
        + [[-math.pi / 2, math.pi / 2, 6, 2]],
        # 7 rotations 30 deg apart, one on each knot of phi: every greedy turn keeps the grasp
        # on the first grasp's lattice (square to the axis, then 30 deg steps), where the
        # perpendicular stays one action away. With 13 rotations 15 deg apart the ones midway
        # between knots are never strictly greedy: once one 15 deg step had put ledge_bolt's
        # grasp 15 deg off, greedy 30 deg steps kept it on the 15 + 30 k lattice, off its one
        # locally optimal grasp (docs/results/orientation_actions, ledge_bolt_misses)
        'actions': [[a] for a in np.linspace(-math.pi / 2, math.pi / 2, 7)],
        'sarsa': dict(SARSA),
        'mirror': [],
        # Q of a new learner, flat: below a grip that reached the goal (penalties -0.3..0),
        # above a failed one (-3), so that the learner keeps to the first action it saw
        # reach the goal instead of trying every untried one first (Q = 0 lies above every
        # penalty; docs/results/learn_initial_q measures it)
        'initial_q': -1.0,
    },
    POSITION: {
        # D (m), T (N m, signed), x, y (m: along the part at the grasp point, across it: the
        # least-inertia axis or, on an L's leg, the leg; supervisor_core.ObjectGrasp). T's knots
        # 5 mN m apart: a hold torque of +-2..7 mN m (a ledge held 1-3 cm off its centre of
        # mass) must weigh on different basis functions by its sign; beyond +-10 mN m (a
        # heavy part) T is clipped, its sign kept. x linear on knots at the actions (10 mm):
        # each move has its own value (x quadratic over two 30 mm intervals smeared a 30 mm
        # overshoot's value onto the 10 mm move: docs/results/position_learner)
        'dimensions': [
            [0.0, 0.06, 3, 2],
            [-0.01, 0.01, 4, 2],
            [-0.03, 0.03, 6, 2],
            [-0.03, 0.03, 6, 2],
        ],
        'actions': [[x, 0.0] for x in np.linspace(-0.03, 0.03, 7)],
        'sarsa': dict(SARSA),
        # the least-inertia axis has no direction: the object frame turned by pi flips T,
        # x and y together (x runs at a fixed angle to the axis) and changes nothing else,
        # so Q is symmetric under that flip
        'mirror': [1, 2, 3],
        'initial_q': -1.0,
    },
}


def merged_config(kind, overrides=None):
    config = copy.deepcopy(DEFAULTS[kind])
    for key, value in (overrides or {}).items():
        if key not in config:
            raise ValueError(f"unknown learner setting '{key}'")
        config[key] = value
    return config


MAX_REWARD = 1e6  # |reward| above this is no penalty of the valuation's (they are O(1..10))


def _check_reward(reward):
    try:
        reward = float(reward)
    except (TypeError, ValueError):
        raise ValueError('reward must be finite') from None
    if not math.isfinite(reward):
        raise ValueError('reward must be finite')
    if abs(reward) > MAX_REWARD:
        raise ValueError(f'|reward| {abs(reward):.3g} is above {MAX_REWARD:g}: refused')


class PersistentLearner:
    """A Sarsa learner whose weights and traces live in the store.

    Every update is applied to the learner's last committed state in the store and
    committed in the same transaction (``Store.update_learner``), and a selection first
    takes up any change another process committed since: any number of processes (the
    cells of a fleet, replicas of a knowledge node) may learn one learner at once without
    losing an update.

    What it holds in memory is the store's state at ``version``: the weights (all a
    selection reads) and, as a work buffer, the traces of the last update (the learner's
    own or an episode's: every update reads its traces from the store again).
    """

    def __init__(self, store, learner_id, kind, config=None, seed=0):
        self.store, self.learner_id, self.kind = store, learner_id, kind
        saved = store.load_learner_versioned(learner_id)
        if saved is None:
            config = merged_config(kind, config)
            q = BSplineApproximator([Dimension(*d) for d in config['dimensions']])
            # a new learner: Q starts flat at initial_q (0, optimistic, for learners
            # stored before the setting)
            q.weights[:] = config.get('initial_q', 0.0)
            store.create_learner(learner_id, kind, config, q.weights, np.zeros_like(q.weights))
            saved = store.load_learner_versioned(learner_id)  # the one that was created
        kind_saved, config, weights, traces, self.steps, self.version = saved
        self.last_commit = None
        if kind_saved != kind:
            raise ValueError(f"learner '{learner_id}' is a {kind_saved} learner, not {kind}")
        self.config = config
        dimensions = [Dimension(*d) for d in config['dimensions']]
        q = BSplineApproximator(dimensions, weights)
        flipped = config.get('mirror', [])  # learners stored before it: none
        self.sarsa = SarsaLearner(
            q,
            config['actions'],
            SarsaParameters(**config['sarsa']),
            seed=seed + self.steps,
            traces=traces,
            mirror=q.mirror(flipped) if flipped else None,
        )
        self.compose = compose_rotations if kind == ORIENTATION else compose_translations

    @property
    def state_size(self):
        return len(self.config['dimensions']) - len(self.config['actions'][0])

    def _check(self, state, action=None):
        state = np.asarray(state, float)
        if state.shape != (self.state_size,) or not np.all(np.isfinite(state)):
            raise ValueError(f'{self.kind} state must be {self.state_size} finite numbers')
        if action is not None:
            action = np.asarray(action, float)
            if action.shape != (len(self.config['actions'][0]),) or not np.all(
                np.isfinite(action)
            ):
                raise ValueError(
                    f'{self.kind} action must be {len(self.config["actions"][0])} finite numbers'
                )
        return state, action

    def _take_up(self, weights, traces, steps):
        if weights.shape != self.sarsa.q.weights.shape or traces.shape != weights.shape:
            raise ValueError(
                f"learner '{self.learner_id}': the store holds {weights.size} weights, "
                f'this learner has {self.sarsa.q.weights.size}'
            )
        self.sarsa.q.weights[:] = weights
        self.sarsa.traces[:] = traces
        self.steps = steps

    def refresh(self):
        """Take up what another process committed since this learner last read or wrote
        the store (one small query when nothing changed)."""
        if self.store.learner_version(self.learner_id) == self.version:
            return
        _, _, weights, traces, steps, self.version = self.store.load_learner_versioned(
            self.learner_id
        )
        self._take_up(weights, traces, steps)

    def select(self, state, greedy=False):
        state, _ = self._check(state)
        self.refresh()
        return self.sarsa.select(state, greedy)

    def _commit(self, update, step, episode=''):
        """Run a Sarsa update on the learner's last committed state (and ``episode``'s
        traces) and commit it in one transaction; ``step``: count it as a learning step."""

        def apply(weights, traces, steps):
            self._take_up(weights, traces, steps)
            delta = self._finite_update(update)
            return self.sarsa.q.weights, self.sarsa.traces, steps + step, delta

        try:
            delta, self.version = self.store.update_learner(self.learner_id, apply, episode)
        except BaseException:
            self.version = None  # what this process holds may be ahead of the store
            raise
        self.last_commit = self.version  # the store's version this update made
        self.steps += step
        return delta

    def learn(
        self,
        state,
        action,
        reward,
        next_state=None,
        next_action=None,
        terminal=False,
        episode_start=False,
        episode='',
    ):
        """One Sarsa step, committed; ``episode``: who runs the episode (a cell's name:
        its eligibility traces are its own; empty: the learner's one set of traces)."""
        state, action = self._check(state, action)
        if not terminal:
            next_state, next_action = self._check(next_state, next_action)
        _check_reward(reward)
        return self._commit(
            lambda: self.sarsa.learn(
                state, action, reward, next_state, next_action, terminal, episode_start
            ),
            step=1,
            episode=episode,
        )

    def _finite_update(self, update):
        """Run a Sarsa update; if it leaves a weight or trace non-finite, put both back as
        they were and refuse it (ValueError): nothing that is not finite is committed."""
        weights, traces = self.sarsa.q.weights.copy(), self.sarsa.traces.copy()
        with np.errstate(over='ignore', invalid='ignore'):
            delta = update()
        if (
            np.all(np.isfinite(self.sarsa.q.weights))
            and np.all(np.isfinite(self.sarsa.traces))
            and math.isfinite(delta)
        ):
            return delta
        self.sarsa.q.weights[:] = weights
        self.sarsa.traces[:] = traces
        raise ValueError(
            'the update would make the weights non-finite: refused, learner unchanged'
        )

    def learn_trail(self, first_state, actions, final_reward):
        """Learn an episode's composed actions from its first state (``actions``: a flat
        list, each of the action size, or a list of actions)."""
        first_state, _ = self._check(first_state)
        size = len(self.config['actions'][0])
        actions = np.asarray(actions, float).reshape(-1)
        if actions.size == 0 or actions.size % size or not np.all(np.isfinite(actions)):
            raise ValueError(
                f'trail actions must be a non-empty multiple of {size} finite numbers'
            )
        _check_reward(final_reward)
        return self._commit(
            lambda: self.sarsa.learn_trail(
                first_state, list(actions.reshape(-1, size)), final_reward, self.compose
            ),
            step=0,
        )

    def copy_to(self, new_id):
        self.refresh()
        self.store.save_learner(
            new_id,
            self.kind,
            self.config,
            self.sarsa.q.weights,
            np.zeros_like(self.sarsa.traces),
            0,
        )
        return PersistentLearner(self.store, new_id, self.kind)
