"""The object library of Zhang & Roessler's section 6: stored medial-axis trees, each
with the position learner that learned the object, and the A/B/C decision. No rclpy.

Exact nearest-neighbour search, multi-step (Seidl & Kriegel 1998): a first lower bound
of the distance of every stored tree to the query is one vectorized operation; the
candidates are visited in order of it, each gets a second, tighter bound and waits in a
heap ordered by it; the exact distance is computed for the heap's smallest when nothing
cheaper can come first (or every ``EXACT_EVERY`` second bounds, so that the best
distance found, which cuts the bounds short, tightens early). The search stops as soon
as neither the next first bound nor the heap's smallest is below the best distance found,
so the answer is the same as brute force. The bounds:

- first, the sorted-lengths bound (tree_distance.lower_bound);
- second, the Euler-string bound (tree_distance.euler_bound), banded and abandoned as
  soon as it must reach the best distance;
- for the edit distance, which is a metric with these costs, optionally the pivot bound
  of LAESA (Mico, Oncina & Vidal 1994) in the first: with the exact distances of every
  stored tree to a few pivot trees kept, |d(q, p) - d(x, p)| <= d(q, x) by the triangle
  inequality.

Pivots are chosen (farthest first) once the library holds ``pivot_from`` trees. They are
off by default: benchmarks/similarity_query.py measured that they do not pay.
"""

import dataclasses

import numpy as np

from grasp_similarity import tree_distance

CASE_A, CASE_B, CASE_C = 0, 1, 2
EXACT_EVERY = 64  # Euler bounds without an exact distance before one is forced
CASE_NAMES = {CASE_A: 'A (reuse)', CASE_B: 'B (copy)', CASE_C: 'C (new)'}


@dataclasses.dataclass
class Match:
    found: bool
    object_name: str = ''
    learner_id: str = ''
    distance: float = float('inf')
    decision: int = CASE_C
    exact_distances: int = 0  # how many exact distances the search computed


def decide(distance, d_min, d_max):
    """Case A within d_min, B within d_max, C beyond (or nothing stored)."""
    if distance <= d_min:
        return CASE_A
    if distance <= d_max:
        return CASE_B
    return CASE_C


class TreeLibrary:
    def __init__(
        self, distance='edit', d_min=0.015, d_max=0.075, max_nodes=64, pivots=0, pivot_from=200
    ):
        if not 0 <= d_min <= d_max:
            raise ValueError('need 0 <= d_min <= d_max')
        self.distance_name = distance
        self.distance = tree_distance.distance_function(distance)
        self.d_min, self.d_max = d_min, d_max
        self.names, self.learners, self.trees = [], [], []
        self._index = {}
        self._sorted = np.zeros((0, max_nodes))
        # the alignment distance is not a metric: no pivots for it
        self._pivot_count = pivots if distance == 'edit' else 0
        self._pivot_from = max(pivot_from, pivots)
        self._pivots = []  # prepared pivot trees
        self._to_pivots = np.zeros((0, 0))  # (n, pivots) exact distances
        self._pack = None  # the trees as arrays for the C search
        self._widest = 0  # nodes of the largest tree stored

    def __len__(self):
        return len(self.names)

    def add(self, name, tree, learner_id):
        """Store or replace ``name``; raises TreeError for a bad tree."""
        prepared = tree_distance.prepare(tree)
        if not name or not learner_id:
            raise ValueError('object name and learner id must not be empty')
        self._widen(len(prepared), 2 * len(prepared))
        row = np.zeros(self._sorted.shape[1])
        row[: len(prepared)] = prepared.sorted_lengths
        to_pivots = np.array([self.distance(prepared, p) for p in self._pivots])
        self._widest = max(self._widest, len(prepared))
        if name in self._index:
            k = self._index[name]
            self.trees[k], self.learners[k], self._sorted[k] = prepared, learner_id, row
            self._pack = None
            if self._pivots:
                self._to_pivots[k] = to_pivots
        else:
            self._index[name] = len(self.names)
            self.names.append(name)
            self.learners.append(learner_id)
            self.trees.append(prepared)
            self._grow(row, to_pivots)
        if not self._pivots and self._pivot_count and len(self.trees) >= self._pivot_from:
            self._choose_pivots()
        return prepared

    def _widen(self, needed, columns):
        """Zero-pad the sorted-lengths rows to ``columns`` when they hold fewer than
        ``needed``."""
        if needed > self._sorted.shape[1]:
            grown = np.zeros((len(self._sorted), columns))
            grown[:, : self._sorted.shape[1]] = self._sorted
            self._sorted = grown

    def _grow(self, row, to_pivots):
        n = len(self.trees)
        if n > len(self._sorted):  # amortized growth of the arrays
            capacity = max(16, 2 * len(self._sorted))
            grown = np.zeros((capacity, self._sorted.shape[1]))
            grown[: len(self._sorted)] = self._sorted
            self._sorted = grown
            pivots = np.zeros((capacity, self._to_pivots.shape[1]))
            pivots[: len(self._to_pivots)] = self._to_pivots
            self._to_pivots = pivots
        self._sorted[n - 1] = row
        if self._pivots:
            self._to_pivots[n - 1] = to_pivots

    def _packed(self):
        """The library's trees as concatenated arrays for the C search, cached; trees
        added since are appended (a replaced tree rebuilds it)."""
        done = 0 if self._pack is None else self._pack[0]
        if done != len(self.trees):
            new = self.trees[done:]
            parts = [
                [t.post_lengths for t in new],
                [t.post_leftmost for t in new],
                [t.keyroots for t in new],
                [t.euler for t in new],
            ]
            nodes = np.cumsum([len(t) for t in new]).astype(np.int32)
            keyroots = np.cumsum([len(t.keyroots) for t in new]).astype(np.int32)
            if self._pack is None:
                old = [
                    np.zeros(0),
                    np.zeros(0, np.int32),
                    np.zeros(0, np.int32),
                    np.zeros(0),
                    np.zeros(1, np.int32),
                    np.zeros(1, np.int32),
                ]
            else:
                old = list(self._pack[1:])
            arrays = [np.concatenate([old[k]] + parts[k]).astype(old[k].dtype) for k in range(4)]
            arrays.append(np.concatenate([old[4], old[4][-1] + nodes]))
            arrays.append(np.concatenate([old[5], old[5][-1] + keyroots]))
            self._pack = (len(self.trees), *arrays)
        return self._pack[1:]

    def _nearest_c(self, query, bounds, order, euler, pivot_distances, exact_every):
        index, distance, _, trees = tree_distance._ted.search(
            query.post_lengths,
            query.post_leftmost,
            query.keyroots,
            query.euler,
            *self._packed(),
            np.ascontiguousarray(order, dtype=np.int32),
            np.ascontiguousarray(bounds, dtype=np.float64),
            float('inf'),
            bool(euler),
            int(exact_every),
        )
        return self._match(index, distance, pivot_distances + trees)

    def _choose_pivots(self):
        """Farthest-first pivots among the stored trees; their distances to all."""
        n = len(self.trees)
        chosen = [0]
        nearest = np.array([self.distance(self.trees[0], t) for t in self.trees])
        while len(chosen) < self._pivot_count:
            k = int(np.argmax(nearest))
            chosen.append(k)
            nearest = np.minimum(nearest, [self.distance(self.trees[k], t) for t in self.trees])
        self._pivots = [self.trees[k] for k in chosen]
        self._to_pivots = np.zeros((len(self._sorted), len(chosen)))
        for j, p in enumerate(self._pivots):
            self._to_pivots[:n, j] = [self.distance(p, t) for t in self.trees]

    def bounds(self, query, pivots=True):
        """Lower bounds of the distance of every stored tree to ``query``; also the exact
        distances to the pivots computed on the way."""
        query = tree_distance.prepare(query)
        n = len(self.trees)
        # columns past the largest stored tree are zero: only as many as needed
        width = max(self._widest, len(query))
        self._widen(width, width)
        q = np.zeros(width)
        q[: len(query)] = query.sorted_lengths
        if tree_distance._ted is not None and n:
            bounds = np.empty(n)
            tree_distance._ted.sorted_bounds(self._sorted[:n], q, bounds)
        else:
            bounds = np.abs(self._sorted[:n, :width] - q).sum(axis=1)
        if self._pivots and pivots:
            dq = np.array([self.distance(query, p) for p in self._pivots])
            bounds = np.maximum(bounds, np.abs(self._to_pivots[:n] - dq).max(axis=1))
        return bounds

    def nearest(self, query, prune=True, pivots=True, euler=True, exact_every=EXACT_EVERY):
        """The stored object nearest ``query`` (exact), with the A/B/C decision.
        ``prune``: order by lower bounds and stop early (else brute force); ``pivots``:
        use the pivot bound; ``euler``: the Euler-string bound as the second (else the
        exact distance in order of the first); ``exact_every``: force an exact distance
        after this many second bounds (1: after each, as a plain filter would)."""
        query = tree_distance.prepare(query)
        if not self.names:
            return Match(found=False)
        if prune:
            bounds = self.bounds(query, pivots)
            order = np.argsort(bounds)
        else:
            bounds, order = None, range(len(self.names))
        if prune and self.distance_name == 'edit' and tree_distance._ted is not None:
            return self._nearest_c(
                query, bounds, order, euler, len(self._pivots) if pivots else 0, exact_every
            )
        best, best_k = float('inf'), -1
        computed = len(self._pivots) if prune and pivots else 0
        for k in order:
            if prune and bounds[k] >= best:
                break
            if (
                prune
                and euler
                and best < float('inf')
                and tree_distance.euler_bound(query, self.trees[k]) >= best
            ):
                continue
            d = self.distance(query, self.trees[k])
            computed += 1
            if d < best:
                best, best_k = d, int(k)
        return self._match(best_k, best, computed)

    def _match(self, index, distance, computed):
        """The stored object ``index`` found at ``distance`` after ``computed`` exact
        distances."""
        return Match(
            True,
            self.names[index],
            self.learners[index],
            distance,
            decide(distance, self.d_min, self.d_max),
            computed,
        )
