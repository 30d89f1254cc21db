"""The silhouette's medial axis as a rooted ordered tree with branch lengths, and the
ordered-tree edit distance between such trees. No rclpy.

Skeleton: scikit-image's ``skeletonize`` (Zhang-Suen thinning, topology-preserving and
one pixel wide, which makes the graph walk below simple) of the silhouette after a
Gaussian smoothing of its outline, on the metric top-view grid so that lengths are in
metres whatever the camera height. Spurs (end branches shorter than ``spur_ratio``
times the local half-width at their junction, plus an absolute floor relative to the
object size) are pruned repeatedly: noise on the outline grows short spurs whose length
is of the order of the half-width, while real limbs are much longer.
Tree: rooted at the middle of the skeleton's longest path (its metric centre); children
ordered counter-clockwise by the direction of their branch, starting, at the root, from
the child that carries the most skeleton and, below it, from the branch to the parent;
each node stores the length of the branch leading to it.
"""

import dataclasses
import itertools
import math

import cv2
import numpy as np
from skimage.morphology import skeletonize

from grasp_vision.silhouette import fill_holes, gaussian_filter

_NEIGHBOURS = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]


@dataclasses.dataclass
class Tree:
    """Rooted ordered tree in preorder: parent[0] == -1."""

    parent: list
    length: list  # m, branch leading to the node
    position: list  # (x, y) of the node, table frame

    def __len__(self):
        return len(self.parent)

    def children(self):
        kids = [[] for _ in self.parent]
        for node, parent in enumerate(self.parent):
            if parent >= 0:
                kids[parent].append(node)
        return kids


class TreeError(ValueError):
    """A tree whose parent indices or lengths are not a valid rooted ordered tree."""


MAX_TREE_NODES = 1000  # a part's medial-axis tree has tens of nodes; bounds the work per query
MAX_BRANCH_LENGTH = 10.0  # m: no branch of a graspable part is longer


def validate(parent, length):
    """Check a tree given as preorder parent indices and branch lengths (m)."""
    n = len(parent)
    if n == 0:
        raise TreeError('empty tree')
    if n > MAX_TREE_NODES:
        raise TreeError(f'{n} nodes: more than {MAX_TREE_NODES}')
    if len(length) != n:
        raise TreeError(f'{n} parents but {len(length)} branch lengths')
    if parent[0] != -1:
        raise TreeError('node 0 must be the root (parent -1)')
    for node in range(1, n):
        if not 0 <= parent[node] < node:
            raise TreeError(
                f'node {node}: parent {parent[node]} is not an earlier node '
                '(preorder; cycles and dangling parents are not trees)'
            )
    if not all(math.isfinite(v) and 0 <= v <= MAX_BRANCH_LENGTH for v in length):
        raise TreeError(
            f'branch lengths must be finite, non-negative and at most {MAX_BRANCH_LENGTH:g} m'
        )


# --------------------------------------------------------------- skeleton graph
def _skeleton_graph(skeleton):
    """Nodes (end points, junctions) and branches (pixel paths) of a 1-px skeleton."""
    rows, cols = np.nonzero(skeleton)
    pixels = list(set(zip(rows.tolist(), cols.tolist(), strict=True)))  # the walk's order
    if not pixels:
        return set(), []
    # the walk runs on pixel numbers (ints hash and compare faster than tuples: it is the
    # tree's inner loop); each pixel's neighbours, in _NEIGHBOURS order, from an index image
    rows, cols = (np.array(c) + 1 for c in zip(*pixels, strict=True))
    index = np.full((skeleton.shape[0] + 2, skeleton.shape[1] + 2), -1, np.int64)
    index[rows, cols] = np.arange(len(pixels))
    near = np.stack([index[rows + dr, cols + dc] for dr, dc in _NEIGHBOURS], axis=1)
    present = near >= 0
    degree = present.sum(axis=1)
    # Inside a branch every pixel has two neighbours: the walk takes the one it did not
    # come from. Those pairs come from arrays; only the nodes' lists are built one by one.
    each = np.arange(len(pixels))
    first = np.argmax(present, axis=1)
    after = present.copy()
    after[each, first] = False
    pair = np.stack([near[each, first], near[each, np.argmax(after, axis=1)]], axis=1).tolist()
    ends = np.flatnonzero(degree != 2).tolist()
    number = {pixels[k]: k for k in ends}
    if not number:  # a closed loop: cut it anywhere
        number = {min(pixels): pixels.index(min(pixels))}
    nodes = {p for p in number}  # grown as before: a set's order depends on its growth
    is_node = [False] * len(pixels)
    for k in number.values():
        is_node[k] = True
    branches, seen = [], set()
    for start in nodes:  # the set's order, as the paths were always found
        first = number[start]
        for nxt in [q for q in near[first].tolist() if q >= 0]:
            if (first, nxt) in seen:
                continue
            path, prev, cur = [first], first, nxt
            on_path = {first}
            while True:
                path.append(cur)
                on_path.add(cur)
                if is_node[cur]:
                    break
                # a branch pixel: its other neighbour, unless that is on the path already
                # (never step back onto the path: a blob of pixels would loop forever)
                a, b = pair[cur]
                other = b if a == prev else a
                if other in on_path:
                    break
                prev, cur = cur, other
            seen.add((first, path[1]))
            seen.add((path[-1], path[-2]))
            branches.append([pixels[k] for k in path])
    return nodes, branches


def _path_length(path, resolution):
    """Length (m) of a pixel path ``[(row, col), ...]``: the sum of its steps' lengths."""
    points = np.fromiter(itertools.chain.from_iterable(path), float, 2 * len(path))
    steps = np.diff(points.reshape(-1, 2), axis=0)
    return float(np.sum(np.hypot(steps[:, 0], steps[:, 1]))) * resolution


class _PathLengths:
    """:func:`_path_length` of each path measured once for one tree: the tree measures a
    branch several times (as a spur, for the centre, for its children's order). A path
    and its reverse are measured apart: they sum their steps in other orders."""

    def __init__(self, resolution):
        self.resolution, self._known = resolution, {}

    def __call__(self, path):
        key = tuple(path)
        length = self._known.get(key)
        if length is None:
            length = self._known[key] = _path_length(path, self.resolution)
        return length


def skeleton_branches(
    grid, resolution, smoothing=0.001, spur_ratio=1.6, min_spur_fraction=0.08, lengths=None
):
    """Pruned skeleton of a top-view mask: list of pixel paths and the distance map.
    ``lengths``: a path's length in m (default: :func:`_path_length`)."""
    lengths = lengths or _PathLengths(resolution)
    sigma = smoothing / resolution
    smooth = gaussian_filter(grid.astype(float), sigma) > 0.5
    smooth = fill_holes(smooth)
    # the exact Euclidean distance to the background (Felzenszwalb's algorithm in
    # OpenCV: scipy's distance_transform_edt to float precision, several times faster)
    distance = (
        cv2.distanceTransform(smooth.astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
        * resolution
    )
    # thinning on the box of the shape and a ring of background only: each step looks at a
    # pixel's 3x3 neighbours, so the background beyond that ring changes nothing
    skeleton = np.zeros_like(smooth)
    rows, cols = np.nonzero(smooth.any(axis=1))[0], np.nonzero(smooth.any(axis=0))[0]
    if len(rows):
        box = (
            slice(max(rows[0] - 1, 0), rows[-1] + 2),
            slice(max(cols[0] - 1, 0), cols[-1] + 2),
        )
        skeleton[box] = skeletonize(smooth[box])
    size = math.sqrt(max(grid.sum(), 1)) * resolution
    while True:
        nodes, branches = _skeleton_graph(skeleton)
        degree = {}
        for path in branches:
            for end in (path[0], path[-1]):
                degree[end] = degree.get(end, 0) + 1
        spurs = []
        for path in branches:
            ends = [e for e in (path[0], path[-1]) if degree.get(e, 0) == 1]
            joints = [e for e in (path[0], path[-1]) if degree.get(e, 0) >= 3]
            if len(ends) == 1 and joints:
                length = lengths(path)
                width = distance[joints[0]]
                if length < spur_ratio * width or length < min_spur_fraction * size:
                    spurs.append((length, path, ends[0]))
        if not spurs:
            return branches, distance
        # all spurs at once: pruning one of a pair first would merge the other into a
        # longer branch that no longer looks like a spur
        for _, path, end in spurs:
            for p in path[1:] if path[0] != end else path[:-1]:
                skeleton[p] = False
            skeleton[end] = False


def _farthest(adjacency, start):
    """Dijkstra over the branch graph: (farthest node, its distance, predecessor map)."""
    import heapq

    dist, previous, queue = {start: 0.0}, {start: None}, [(0.0, start)]
    while queue:
        d, node = heapq.heappop(queue)
        if d > dist[node]:
            continue
        for path, length in adjacency.get(node, []):
            other = path[-1]
            if d + length < dist.get(other, math.inf):
                dist[other], previous[other] = d + length, (node, path)
                heapq.heappush(queue, (d + length, other))
    far = max(dist, key=dist.get)
    return far, dist[far], previous


def _centre_split(branches, resolution, lengths=None):
    """Split the skeleton at the middle of its longest path (the tree's metric centre,
    a canonical root that noise moves only a little); returns (root pixel, branches)."""
    lengths = lengths or _PathLengths(resolution)
    adjacency = {}
    for path in branches:
        length = lengths(path)
        adjacency.setdefault(path[0], []).append((path, length))
        adjacency.setdefault(path[-1], []).append((path[::-1], length))
    a, _, _ = _farthest(adjacency, branches[0][0])
    b, diameter, previous = _farthest(adjacency, a)
    walk, node = [], b
    while previous[node] is not None:
        node, path = previous[node]
        walk.append(path)
    walk.reverse()  # paths from a to b
    remaining = diameter / 2.0
    for path in walk:
        length = lengths(path)
        if remaining <= length:
            steps = np.hypot(*np.diff(np.array(path, float), axis=0).T) * resolution
            k = int(np.searchsorted(np.cumsum(steps), remaining)) + 1
            k = min(max(k, 0), len(path) - 1)
            key = path if path in branches else path[::-1]
            rest = [q for q in branches if q is not key and q != key]
            if 0 < k < len(path) - 1:
                rest += [path[: k + 1][::-1], path[k:]]
                return path[k], rest
            return path[k], rest + [path]
        remaining -= length
    return walk[-1][-1], branches


def contract(tree, min_length):
    """Merge away branches shorter than ``min_length`` (junction clusters, pixel noise)
    and pass-through nodes with a single child, keeping the children's order."""
    kids = tree.children()
    parent, length, position = [-1], [0.0], [tree.position[0]]

    def visit(node, new_index):
        for child in _expanded(node):
            extra = 0.0
            # a pass-through chain collapses into one branch
            while len(_expanded(child)) == 1 and tree.length[child] >= min_length:
                extra += tree.length[child]
                child = _expanded(child)[0]
            parent.append(new_index)
            length.append(tree.length[child] + extra)
            position.append(tree.position[child])
            visit(child, len(parent) - 1)

    def _expanded(node):
        """Children, with too-short non-leaf children replaced by their own children."""
        out = []
        for child in kids[node]:
            if tree.length[child] < min_length:
                out += _expanded(child)
            else:
                out.append(child)
        return out

    visit(0, 0)
    return Tree(parent, length, position)


def medial_axis_tree(
    silhouette, smoothing=0.001, spur_ratio=1.6, min_spur_fraction=0.08, min_branch=0.002
):
    """The rooted ordered medial-axis tree of a :class:`Silhouette`."""
    r = silhouette.resolution
    lengths = _PathLengths(r)
    branches, _ = skeleton_branches(
        silhouette.grid, r, smoothing, spur_ratio, min_spur_fraction, lengths
    )
    x0, y0 = silhouette.grid_origin

    def xy(p):
        return (x0 + p[1] * r, y0 + p[0] * r)

    if not branches:  # a blob: a single node
        return Tree([-1], [0.0], [tuple(silhouette.centroid)])
    root, branches = _centre_split(branches, r, lengths)
    adjacency = {}
    for path in branches:
        adjacency.setdefault(path[0], []).append(path)
        adjacency.setdefault(path[-1], []).append(path[::-1])
    parent, length, position = [-1], [0.0], [xy(root)]

    def direction(path):
        k = min(len(path) - 1, max(1, int(0.005 / r)))
        (r0, c0), (r1, c1) = path[0], path[k]
        return math.atan2((r1 - r0), (c1 - c0))

    visited = {root}

    def subtree_length(path, seen):
        """Total skeleton length beyond a branch (to pick a canonical first child)."""
        total, stack = lengths(path), [(path[-1], path)]
        seen = set(seen) | {path[0], path[-1]}
        while stack:
            pixel, incoming = stack.pop()
            for p in adjacency.get(pixel, []):
                if p != incoming[::-1] and p[-1] not in seen:
                    seen.add(p[-1])
                    total += lengths(p)
                    stack.append((p[-1], p))
        return total

    def visit(node_pixel, node_index, incoming):
        out = [
            p
            for p in adjacency.get(node_pixel, [])
            if (incoming is None or p != incoming[::-1]) and p[-1] not in visited
        ]
        visited.update(p[-1] for p in out)
        if incoming is None:
            # counter-clockwise from the child carrying the most skeleton: stable where
            # the least-inertia axis is not (near-isotropic shapes like a T)
            heaviest = max(out, key=lambda p: subtree_length(p, visited)) if out else None
            reference = direction(heaviest) - 1e-9 if heaviest else 0.0
        else:
            reference = direction(incoming[::-1])
        out.sort(key=lambda p: (direction(p) - reference) % (2 * math.pi))
        for p in out:
            parent.append(node_index)
            length.append(lengths(p))
            position.append(xy(p[-1]))
            visit(p[-1], len(parent) - 1, p)

    visit(root, 0, None)
    return contract(Tree(parent, length, position), min_branch)


# --------------------------------------------------------------- edit distance
def postorder(tree):
    """(lengths, leftmost leaf, keyroots) of a tree in postorder (0-based), as the
    Zhang-Shasha algorithm wants them."""
    kids = tree.children()
    order, leftmost = [], {}
    stack = [(0, False)]  # iterative: a deep chain must not exhaust Python's stack
    while stack:
        node, expanded = stack.pop()
        if expanded:
            order.append(node)
            leftmost[node] = leftmost[kids[node][0]] if kids[node] else node
        else:
            stack.append((node, True))
            stack.extend((child, False) for child in reversed(kids[node]))
    index = {node: k for k, node in enumerate(order)}
    lml = [index[leftmost[node]] for node in order]
    labels = [tree.length[node] for node in order]
    last = {}
    for k, m in enumerate(lml):
        last[m] = k  # the keyroot of each leftmost leaf: its highest node
    return labels, lml, sorted(last.values())


def edit_distance(a, b):
    """Zhang-Shasha ordered-tree edit distance with branch-length costs (m):
    deleting or inserting a node costs its branch length, relabelling costs the
    difference of the lengths."""
    la, lmla, kra = postorder(a)
    lb, lmlb, krb = postorder(b)
    td = np.zeros((len(la), len(lb)))
    for i in kra:
        for j in krb:
            ioff, joff = lmla[i] - 1, lmlb[j] - 1
            m, n = i - ioff + 1, j - joff + 1
            fd = np.zeros((m, n))
            for x in range(1, m):
                fd[x, 0] = fd[x - 1, 0] + la[x + ioff]
            for y in range(1, n):
                fd[0, y] = fd[0, y - 1] + lb[y + joff]
            for x in range(1, m):
                for y in range(1, n):
                    xi, yj = x + ioff, y + joff
                    if lmla[xi] == lmla[i] and lmlb[yj] == lmlb[j]:
                        fd[x, y] = min(
                            fd[x - 1, y] + la[xi],
                            fd[x, y - 1] + lb[yj],
                            fd[x - 1, y - 1] + abs(la[xi] - lb[yj]),
                        )
                        td[xi, yj] = fd[x, y]
                    else:
                        p, q = lmla[xi] - 1 - ioff, lmlb[yj] - 1 - joff
                        fd[x, y] = min(
                            fd[x - 1, y] + la[xi], fd[x, y - 1] + lb[yj], fd[p, q] + td[xi, yj]
                        )
    return float(td[-1, -1])
