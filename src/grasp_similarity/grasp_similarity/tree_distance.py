"""Distances between rooted ordered trees whose nodes carry branch lengths (m). No rclpy.

The trees are Zhang & Roessler's medial-axis trees (grasp_vision.medial_axis_tree):
preorder parent indices, children in order, each node the length of the branch that
leads to it (0 at the root). Two distances, selectable:

- ``edit``: the ordered-tree edit distance of Zhang & Shasha (1989); deleting or
  inserting a node costs its branch length, relabelling costs the difference of the
  lengths. In C (``_ted``), with the pure-Python implementation as fallback.
- ``alignment``: the alignment distance of Jiang, Wang & Zhang (1995), which the paper
  used, with the same costs (pure Python, memoized). An alignment inserts nodes into
  both trees until they have the same shape; it is never below the edit distance.

``lower_bound`` is a cheap bound under both: any edit script or alignment matches some
nodes one to one (paying the length differences) and deletes or inserts the rest
(paying their lengths), so the cost of the best unconstrained matching of the two
length multisets -- sorted lengths, the shorter list padded with zeros, compared
element-wise -- never exceeds it.

``euler_bound`` is tighter and costs a string edit distance: the Euler string of a tree
(+length on entering a node, -length on leaving it) changes by two symbols of the same
cost under each edit operation, so half the string edit distance of the Euler strings
is at most the edit distance (Akutsu's bound for unit costs, here with lengths; the
alignment distance is above the edit distance, so it holds there too).
"""

import functools

import numpy as np

from grasp_vision import medial_axis_tree
from grasp_vision.medial_axis_tree import TreeError

try:
    from grasp_similarity import _ted
except ImportError:  # no compiled extension: the Python implementation
    _ted = None


class PreparedTree:
    """A validated tree with what the distances need, computed once."""

    def __init__(self, parent, length):
        parent = [int(p) for p in parent]
        length = [float(v) for v in length]
        medial_axis_tree.validate(parent, length)
        self.tree = medial_axis_tree.Tree(parent, length, [(0.0, 0.0)] * len(parent))
        self.children = self.tree.children()
        self.length = np.array(length)
        lengths, leftmost, keyroots = medial_axis_tree.postorder(self.tree)
        self.post_lengths = np.array(lengths, dtype=np.float64)
        self.post_leftmost = np.array(leftmost, dtype=np.int32)
        self.keyroots = np.array(keyroots, dtype=np.int32)
        self.sorted_lengths = np.sort(self.length)[::-1]
        euler, todo = [], [(0, False)]
        while todo:  # entering a node: +length; leaving it: -length
            node, leaving = todo.pop()
            euler.append(-self.length[node] if leaving else self.length[node])
            if not leaving:
                todo.append((node, True))
                todo.extend((child, False) for child in reversed(self.children[node]))
        self.euler = np.array(euler, dtype=np.float64)  # the root leaves with -0.0
        subtree = self.length.copy()
        for node in range(len(parent) - 1, 0, -1):  # preorder: children after parents
            subtree[parent[node]] += subtree[node]
        self.subtree_length = subtree

    def __len__(self):
        return len(self.length)


def prepare(tree):
    """A :class:`PreparedTree` from a PreparedTree, a medial_axis_tree.Tree, a
    grasp_msgs/MedialAxisTree or a (parent, length) pair; raises TreeError."""
    if isinstance(tree, PreparedTree):
        return tree
    if isinstance(tree, tuple):
        return PreparedTree(*tree)
    return PreparedTree(
        tree.parent, tree.length if hasattr(tree, 'length') else tree.branch_length
    )


def zhang_shasha(a, b):
    a, b = prepare(a), prepare(b)
    if _ted is not None:
        return _ted.zhang_shasha(
            a.post_lengths,
            a.post_leftmost,
            a.keyroots,
            b.post_lengths,
            b.post_leftmost,
            b.keyroots,
        )
    return medial_axis_tree.edit_distance(a.tree, b.tree)


def zhang_shasha_python(a, b):
    """The pure-Python Zhang-Shasha (the C extension's reference)."""
    return medial_axis_tree.edit_distance(prepare(a).tree, prepare(b).tree)


def alignment(a, b):
    """Jiang-Wang-Zhang alignment distance with branch-length costs (m)."""
    a, b = prepare(a), prepare(b)
    ka, kb = a.children, b.children
    la, lb = a.length, b.length
    gone_a, gone_b = a.subtree_length, b.subtree_length  # a whole subtree deleted / inserted

    @functools.cache
    def tree(i, j):
        """Alignment of subtree a[i] with subtree b[j] (JWZ 1995, the three cases)."""
        best = forest(i, 0, len(ka[i]), j, 0, len(kb[j])) + abs(la[i] - lb[j])
        if kb[j]:  # j inserted above a[i]: a[i] aligned with one child of j, the rest inserted
            rest = sum(gone_b[c] for c in kb[j])
            best = min(best, lb[j] + min(rest - gone_b[c] + tree(i, c) for c in kb[j]))
        if ka[i]:  # i deleted: one of its children aligned with b[j], the rest deleted
            rest = sum(gone_a[c] for c in ka[i])
            best = min(best, la[i] + min(rest - gone_a[c] + tree(c, j) for c in ka[i]))
        return best

    @functools.cache
    def forest(p, plo, phi, q, qlo, qhi):
        """Alignment of the forest of children plo..phi-1 of a[p] with that of children
        qlo..qhi-1 of b[q]."""
        if plo == phi:
            return float(sum(gone_b[c] for c in kb[q][qlo:qhi]))
        if qlo == qhi:
            return float(sum(gone_a[c] for c in ka[p][plo:phi]))
        s, t = ka[p][phi - 1], kb[q][qhi - 1]
        best = min(
            forest(p, plo, phi - 1, q, qlo, qhi - 1) + tree(s, t),
            forest(p, plo, phi - 1, q, qlo, qhi) + gone_a[s],
            forest(p, plo, phi, q, qlo, qhi - 1) + gone_b[t],
        )
        # s deleted: its children join the alignment with a suffix of b's forest
        for k in range(qlo, qhi + 1):
            best = min(
                best,
                la[s] + forest(p, plo, phi - 1, q, qlo, k) + forest(s, 0, len(ka[s]), q, k, qhi),
            )
        # t inserted: its children take a suffix of a's forest
        for k in range(plo, phi + 1):
            best = min(
                best,
                lb[t] + forest(p, plo, k, q, qlo, qhi - 1) + forest(p, k, phi, t, 0, len(kb[t])),
            )
        return best

    return float(tree(0, 0))


def euler_bound(a, b):
    """Half the edit distance of the signed Euler strings (m): a lower bound of both
    tree distances. In C when the extension is there."""
    a, b = prepare(a), prepare(b)
    if _ted is not None:
        return 0.5 * _ted.euler_distance(a.euler, b.euler, float('inf'))
    return 0.5 * euler_string_distance_python(a, b)


def euler_string_distance_python(a, b):
    """The signed Euler strings' edit distance in Python (the C extension's reference)."""
    x, y = prepare(a).euler, prepare(b).euler
    row = np.concatenate([[0.0], np.cumsum(np.abs(y))])
    for u in x:
        diagonal, row[0] = row[0], row[0] + abs(u)
        for k, v in enumerate(y, start=1):
            up = row[k]
            row[k] = min(
                up + abs(u), row[k - 1] + abs(v), diagonal + abs(u - v)
            )  # other kind: |u| + |v|
            diagonal = up
    return float(row[-1])


def lower_bound(a, b):
    """Sorted-lengths bound (m) under both distances."""
    a, b = prepare(a), prepare(b)
    n = max(len(a), len(b))
    x = np.zeros(n)
    y = np.zeros(n)
    x[: len(a)] = a.sorted_lengths
    y[: len(b)] = b.sorted_lengths
    return float(np.abs(x - y).sum())


DISTANCES = {'edit': zhang_shasha, 'alignment': alignment}


def distance_function(name):
    if name not in DISTANCES:
        raise ValueError(f"unknown tree distance '{name}' (one of {', '.join(DISTANCES)})")
    return DISTANCES[name]


__all__ = [
    'PreparedTree',
    'TreeError',
    'prepare',
    'zhang_shasha',
    'zhang_shasha_python',
    'alignment',
    'lower_bound',
    'euler_bound',
    'distance_function',
]
