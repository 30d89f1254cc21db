"""Sarsa(lambda) with eligibility traces over a B-spline Q, epsilon-greedy over a
discretized action set, and the paper's accumulating trails. No rclpy.

Q(s, a) is approximated on x = (s, a). A step (s, a, r, s', a'):

    delta = r + gamma * Q(s', a') - Q(s, a)        (r alone if s' is terminal)
    e     = gamma * lambda * e, then e_i = max(e_i, g_i) (replacing, Singh & Sutton
            1996) or e_i += g_i (accumulating); g = phi = dQ/dc at (s, a), or phi / sum(phi^2)
    c    += alpha * delta * e

Step 'gradient' (the paper's rule) puts phi into the traces. It moves Q at the visited
point by only alpha * delta * sum(phi^2): with linear B-splines in six dimensions
sum(phi^2) is as small as 0.5^6 = 0.016 between knots, and the orientation learner
learned almost nothing in fifty trials. Step 'normalized' (the default; normalized least
mean squares) puts phi / sum(phi^2) into the traces instead, so that every visited
(s, a) has its Q moved by alpha * delta * (gamma * lambda)^age wherever it lies.

Accumulating trails (Zhang & Roessler): when an episode reaches its goal through several
actions, their composition (for rotations a_k <> a_l = a_k + a_l wrapped into the
action range) is a shorter way from the first state; it is learned as one more
transition straight to the final reward.
"""

import dataclasses
import math

import numpy as np

from grasp_learner.bspline import BSplineApproximator


@dataclasses.dataclass
class SarsaParameters:
    alpha: float = 0.5
    gamma: float = 0.9
    lam: float = 0.7
    epsilon: float = 0.1
    trace: str = 'replacing'  # or accumulating
    step: str = 'normalized'  # or gradient (see the module docstring)
    ties: str = 'random'  # or least: among equally valued actions, the smallest (norm)

    def check(self):
        if not (
            0 < self.alpha <= 1
            and 0 <= self.gamma <= 1
            and 0 <= self.lam <= 1
            and 0 <= self.epsilon <= 1
        ):
            raise ValueError('need 0 < alpha <= 1 and gamma, lambda, epsilon in [0, 1]')
        if self.trace not in ('replacing', 'accumulating'):
            raise ValueError("trace must be 'replacing' or 'accumulating'")
        if self.step not in ('normalized', 'gradient'):
            raise ValueError("step must be 'normalized' or 'gradient'")
        if self.ties not in ('random', 'least'):
            raise ValueError("ties must be 'random' or 'least'")


def wrap_rotation(angle, half_range=math.pi / 2):
    """Wrap an angle into [-half_range, half_range] (a +-180 deg period for +-90 deg)."""
    period = 2 * half_range
    return (angle + half_range) % period - half_range


class SarsaLearner:
    def __init__(self, approximator, actions, parameters=None, seed=0, traces=None, mirror=None):
        """``mirror``: a weight permutation (``BSplineApproximator.mirror``) under which Q
        is known to be symmetric; every update is then made symmetric too (a step learned
        in one state-action also teaches its mirror image)."""
        self.q = approximator
        self.mirror = None if mirror is None else np.asarray(mirror, dtype=np.int64)
        self.actions = np.atleast_2d(np.asarray(actions, dtype=float))
        if (
            self.actions.shape[0] == 1
            and self.actions.shape[1] > 1
            and len(self.q.dimensions) - 1 == 1
        ):
            self.actions = self.actions.T
        self.parameters = parameters or SarsaParameters()
        self.parameters.check()
        self.rng = np.random.default_rng(seed)
        self.traces = (
            np.zeros_like(self.q.weights) if traces is None else np.asarray(traces, float).copy()
        )

    def _x(self, state, action):
        return np.concatenate([np.asarray(state, float), np.atleast_1d(np.asarray(action, float))])

    def q_value(self, state, action):
        return self.q.value(self._x(state, action))

    def greedy(self, state):
        """The best action; ties (an untrained Q is flat) are broken at random, or with
        ``ties`` 'least' at random among the smallest of them (a rotation that turns the
        least, a move that moves the least)."""
        values = np.array([self.q_value(state, a) for a in self.actions])
        best_value = values.max()
        best = np.flatnonzero(values >= best_value - 1e-12)
        if len(best) > 1 and self.parameters.ties == 'least':
            size = np.linalg.norm(self.actions[best], axis=1)
            best = best[size <= size.min() + 1e-12]
        choice = int(best[0] if len(best) == 1 else self.rng.choice(best))
        return self.actions[choice].copy(), float(values[choice])

    def select(self, state, greedy=False):
        """Epsilon-greedy action (and its Q value) in a state."""
        if not greedy and self.rng.random() < self.parameters.epsilon:
            action = self.actions[int(self.rng.integers(len(self.actions)))].copy()
            return action, self.q_value(state, action)
        return self.greedy(state)

    def learn(
        self,
        state,
        action,
        reward,
        next_state=None,
        next_action=None,
        terminal=False,
        episode_start=False,
    ):
        """One Sarsa step; returns the TD error. A terminal step clears the traces after
        it, an ``episode_start`` one before it (an episode that hit its step limit left
        them)."""
        p = self.parameters
        if not math.isfinite(reward):
            raise ValueError('reward must be finite')
        if episode_start:
            self.end_episode()
        x = self._x(state, action)
        indices, phi = self.q.basis(x)
        target = reward
        if not terminal:
            target += p.gamma * self.q.value(self._x(next_state, next_action))
        delta = target - float(phi @ self.q.weights[indices])
        self.traces *= p.gamma * p.lam
        g = phi / max(float(phi @ phi), 1e-12) if p.step == 'normalized' else phi
        if p.trace == 'replacing':
            self.traces[indices] = np.maximum(self.traces[indices], g)
        else:
            self.traces[indices] += g
        step = p.alpha * delta * self.traces
        if self.mirror is not None:
            step = 0.5 * (step + step[self.mirror])
        self.q.weights += step
        if terminal:
            self.traces[:] = 0.0
        return float(delta)

    def end_episode(self):
        self.traces[:] = 0.0

    def learn_trail(self, first_state, actions, final_reward, compose):
        """Accumulating trail: the composition of an episode's actions, from its first
        state straight to its final reward (a terminal one-step transition), the running
        episode's traces put aside. One action is learned alone the same way (a grasp the
        supervisor vetoed, learned as the failure it would be)."""
        if not actions:
            return 0.0
        composed = actions[0]
        for action in actions[1:]:
            composed = compose(composed, action)
        saved = self.traces.copy()
        self.traces[:] = 0.0
        delta = self.learn(first_state, composed, final_reward, terminal=True)
        self.traces = saved
        return delta


def compose_rotations(a, b):
    """a <> b for the orientation learner: rotations add, wrapped into [-90, 90] deg."""
    return np.array([wrap_rotation(float(np.atleast_1d(a)[0]) + float(np.atleast_1d(b)[0]))])


def compose_translations(a, b):
    """Translations of the grasp point add."""
    return np.asarray(a, float) + np.asarray(b, float)


def make_approximator(dimensions):
    return BSplineApproximator(dimensions)
