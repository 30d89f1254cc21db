"""Medial-axis trees of synthetic silhouettes and the tree edit distance."""

import math

import numpy as np
import pytest
from synthetic import camera, rectangle, render

from grasp_vision import medial_axis_tree as mat
from grasp_vision import silhouette


def tree_of(polygons, noise=0.0, seed=0):
    cam = camera()
    rgb, depth = render(cam, polygons, noise=noise, seed=seed)
    return mat.medial_axis_tree(silhouette.extract(rgb, depth, cam))


def test_a_ledge_is_a_root_with_two_branches_along_its_length():
    tree = tree_of([rectangle(0.0, 0.0, 0.1, 0.022, 0.5)], noise=4.0)
    assert tree.parent == [-1, 0, 0]
    assert tree.length[1] == pytest.approx(tree.length[2], abs=0.004)
    assert sum(tree.length) == pytest.approx(0.1 - 0.022, abs=0.012)


def test_a_t_has_one_junction_with_three_limbs():
    tree = tree_of([rectangle(0.0, 0.0, 0.15, 0.022, 0.0), rectangle(0.0, 0.05, 0.022, 0.1, 0.0)])
    kids = tree.children()
    assert sum(1 for k in kids if not k) == 3  # three limbs end in leaves
    # rooted at the junction, or on a limb with the junction one node below
    assert sorted(len(k) for k in kids) in ([0, 0, 0, 3], [0, 0, 0, 2, 2])


def test_noise_does_not_grow_branches():
    sizes = {
        len(tree_of([rectangle(0.0, 0.0, 0.1, 0.022, 0.3)], noise=10.0, seed=s)) for s in range(5)
    }
    assert sizes == {3}


def tree(parent, length):
    return mat.Tree(parent, length, [(0.0, 0.0)] * len(parent))


def test_edit_distance_hand_worked():
    a = tree([-1, 0, 0], [0.0, 1.0, 2.0])
    assert mat.edit_distance(a, a) == 0.0
    assert mat.edit_distance(a, tree([-1, 0, 0], [0.0, 1.0, 3.0])) == pytest.approx(1.0)
    assert mat.edit_distance(a, tree([-1, 0], [0.0, 1.0])) == pytest.approx(2.0)  # delete a leaf
    # insert a node between root and a leaf: cost of its length
    assert mat.edit_distance(a, tree([-1, 0, 1, 0], [0.0, 0.5, 1.0, 2.0])) == pytest.approx(0.5)
    # order matters: swapping the children of an ordered tree costs
    assert mat.edit_distance(a, tree([-1, 0, 0], [0.0, 2.0, 1.0])) == pytest.approx(2.0)


def test_edit_distance_is_symmetric_and_obeys_the_triangle_inequality():
    rng = np.random.default_rng(1)
    trees = []
    for _ in range(6):
        n = int(rng.integers(2, 8))
        parent = [-1] + [int(rng.integers(0, k)) for k in range(1, n)]
        trees.append(tree(parent, [0.0] + list(rng.uniform(0.01, 0.1, n - 1))))
    d = np.array([[mat.edit_distance(a, b) for b in trees] for a in trees])
    assert np.allclose(d, d.T)
    for i in range(6):
        for j in range(6):
            assert np.all(d[i, j] <= d[i, :] + d[:, j] + 1e-12)


@pytest.mark.parametrize(
    'parent, length, message',
    [
        ([], [], 'empty'),
        ([0, 0], [0.0, 1.0], 'root'),
        ([-1, 2, 1], [0.0, 1.0, 1.0], 'earlier node'),
        ([-1, 0], [0.0, math.nan], 'finite'),
        ([-1, 0], [0.0], 'branch lengths'),
    ],
)
def test_bad_trees_are_rejected(parent, length, message):
    with pytest.raises(mat.TreeError, match=message):
        mat.validate(parent, length)


def test_skeleton_walk_ends_on_pixel_blobs():
    # thick clusters (not one pixel wide) once made the branch walk circle forever
    rng = np.random.default_rng(0)
    for _ in range(100):
        pixels = rng.random((12, 12)) < 0.5
        _, branches = mat._skeleton_graph(pixels)
        for path in branches:
            assert len(path) == len(set(path)) or path[0] == path[-1]


def test_a_tree_measures_each_path_as_it_is_walked():
    # the tree's memo of branch lengths gives each path, and its reverse, what measuring
    # it afresh gives, to the bit
    from grasp_vision.medial_axis_tree import _path_length, _PathLengths

    rng = np.random.default_rng(5)
    lengths = _PathLengths(0.0007)
    steps = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]
    for _ in range(200):
        path = [(50, 50)]
        for k in rng.integers(0, 8, rng.integers(1, 90)):
            path.append((path[-1][0] + steps[k][0], path[-1][1] + steps[k][1]))
        for walked in (path, path[::-1], list(path)):
            assert lengths(walked) == _path_length(walked, 0.0007)
