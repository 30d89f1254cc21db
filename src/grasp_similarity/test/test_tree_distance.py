"""Tree distances and the library against hand-worked cases and brute force."""

import math

import numpy as np
import pytest

from grasp_common.store import Store, StoreError
from grasp_learner.learner_core import POSITION, PersistentLearner
from grasp_similarity import tree_distance as td
from grasp_similarity.library import CASE_A, CASE_B, CASE_C, TreeLibrary, decide

# r -> [x -> [b, c], d]  and  r -> [b, y -> [c, d]]: lengths x = y = 0.5, b = c = d = 1
T1 = ([-1, 0, 1, 1, 0], [0.0, 0.5, 1.0, 1.0, 1.0])
T2 = ([-1, 0, 0, 2, 2], [0.0, 1.0, 0.5, 1.0, 1.0])


def random_tree(rng, n):
    """A random rooted ordered tree with n nodes in preorder, lengths 2..50 mm."""
    parent = [-1] + [int(rng.integers(0, k)) for k in range(1, n)]
    kids = [[] for _ in range(n)]
    for k in range(1, n):
        kids[parent[k]].append(k)
    order = []

    def walk(u):
        order.append(u)
        for c in kids[u]:
            walk(c)

    walk(0)
    index = {u: i for i, u in enumerate(order)}
    return [-1] + [index[parent[u]] for u in order[1:]], [0.0] + list(
        rng.uniform(0.002, 0.05, n - 1)
    )


def test_hand_worked_edit_and_alignment():
    # edit: delete x (0.5) and insert y (0.5); an alignment cannot, as b and c are not
    # siblings under y's parent in the other tree: it pays 2.0
    assert td.zhang_shasha(T1, T2) == pytest.approx(1.0)
    assert td.zhang_shasha_python(T1, T2) == pytest.approx(1.0)
    assert td.alignment(T1, T2) == pytest.approx(2.0)
    assert td.zhang_shasha(T1, T1) == 0.0 and td.alignment(T2, T2) == 0.0
    # a root alone against a chain of two branches: insert both (their lengths)
    assert td.zhang_shasha(([-1], [0.0]), ([-1, 0, 1], [0.0, 0.02, 0.03])) == pytest.approx(0.05)
    # one branch longer: relabel by the difference
    assert td.zhang_shasha(([-1, 0], [0.0, 0.02]), ([-1, 0], [0.0, 0.035])) == pytest.approx(0.015)


def test_c_equals_python_and_bounds_hold_on_random_trees():
    rng = np.random.default_rng(1)
    for _ in range(300):
        a, b = (
            random_tree(rng, int(rng.integers(1, 14))),
            random_tree(rng, int(rng.integers(1, 14))),
        )
        edit = td.zhang_shasha(a, b)
        assert edit == pytest.approx(td.zhang_shasha_python(a, b), abs=1e-12)
        assert td.lower_bound(a, b) <= edit + 1e-12
        assert td.euler_bound(a, b) <= edit + 1e-12
        assert 2 * td.euler_bound(a, b) == pytest.approx(
            td.euler_string_distance_python(a, b), abs=1e-12
        )
        assert edit <= td.alignment(a, b) + 1e-12
        assert edit == pytest.approx(td.zhang_shasha(b, a), abs=1e-12)


def test_euler_bound_by_hand():
    # one branch longer: both its symbols change by 0.015, the bound is the distance
    assert td.euler_bound(([-1, 0], [0.0, 0.02]), ([-1, 0], [0.0, 0.035])) == pytest.approx(0.015)
    # two siblings (0.02, 0.03) against the chain 0.02 -> 0.03: the edit distance maps the
    # 0.03 branches and deletes and inserts the 0.02 ones (0.04); the Euler strings
    # (0, .02, -.02, .03, -.03, -0) and (0, .02, .03, -.03, -.02, -0) differ by moving
    # the -.02 symbol: 0.04, half of it 0.02
    siblings, chain = ([-1, 0, 0], [0.0, 0.02, 0.03]), ([-1, 0, 1], [0.0, 0.02, 0.03])
    assert td.zhang_shasha(siblings, chain) == pytest.approx(0.04)
    assert td.euler_bound(siblings, chain) == pytest.approx(0.02)
    # the C version stops early with a lower bound that reaches the limit
    a, b = td.prepare(siblings), td.prepare(([-1], [0.0]))
    if td._ted is not None:
        assert td._ted.euler_distance(a.euler, b.euler, 0.01) >= 0.01
        assert td._ted.euler_distance(a.euler, b.euler, 1.0) == pytest.approx(0.1)


@pytest.mark.skipif(td._ted is None, reason='no compiled extension')
def test_the_bounded_euler_distance_is_exact_below_its_limit_and_a_bound_above():
    rng = np.random.default_rng(3)
    for _ in range(300):
        a, b = (
            td.prepare(random_tree(rng, int(rng.integers(1, 16)))),
            td.prepare(random_tree(rng, int(rng.integers(1, 16)))),
        )
        exact = td.euler_string_distance_python(a, b)
        for limit in (0.5 * exact, 0.9 * exact, exact, 1.1 * exact, 3 * exact + 0.01):
            bounded = td._ted.euler_distance(a.euler, b.euler, limit)
            assert bounded <= exact + 1e-12  # never above: still a lower bound
            if exact < limit:
                assert bounded == pytest.approx(exact, abs=1e-12)
            else:
                assert bounded >= limit - 1e-12


@pytest.mark.parametrize(
    'tree, reason',
    [
        (([], []), 'empty tree'),
        (([0, 0], [0.0, 0.01]), 'root'),
        (([-1, 2, 1], [0.0, 0.01, 0.01]), 'not an earlier node'),
        (([-1, 0], [0.0, math.nan]), 'finite'),
        (([-1, 0], [0.0, -0.01]), 'non-negative'),
        (([-1, 0, 0], [0.0, 0.01]), 'branch lengths'),
    ],
)
def test_bad_trees_are_rejected_with_a_reason(tree, reason):
    with pytest.raises(td.TreeError, match=reason):
        td.prepare(tree)


@pytest.mark.parametrize('pivots', [0, 24])
def test_library_search_is_exact_and_prunes(pivots):
    rng = np.random.default_rng(2)
    library = TreeLibrary('edit', d_min=0.01, d_max=0.04, pivots=pivots)
    stored = [random_tree(rng, int(rng.integers(2, 30))) for _ in range(300)]
    for k, tree in enumerate(stored):
        library.add(f'object_{k}', tree, f'learner_{k}')
    for _ in range(20):
        parent, length = stored[int(rng.integers(len(stored)))]
        query = (parent, [v + float(rng.normal(0, 0.002)) * (v > 0) for v in length])
        query = (parent, [abs(v) for v in query[1]])
        fast, slow = library.nearest(query), library.nearest(query, prune=False)
        python = library.nearest(query, euler=False)
        assert (
            fast.distance == pytest.approx(slow.distance) and fast.object_name == slow.object_name
        )
        assert python.distance == pytest.approx(slow.distance)
        assert fast.exact_distances < 0.2 * len(stored)
    for _ in range(10):  # unrelated queries: the multi-step search has most to do
        query = random_tree(rng, int(rng.integers(2, 45)))  # may be larger than any stored
        if not pivots:
            assert library.bounds(query) == pytest.approx(
                [td.lower_bound(query, t) for t in stored], abs=1e-12
            )
        fast, slow = library.nearest(query), library.nearest(query, prune=False)
        assert fast.distance == pytest.approx(slow.distance, abs=1e-12)
        for every in (1, 1000):
            assert library.nearest(query, exact_every=every).distance == pytest.approx(
                slow.distance, abs=1e-12
            )


def test_decisions_and_persistence(tmp_path):
    assert [decide(d, 0.01, 0.04) for d in (0.0, 0.01, 0.02, 0.04, 0.05)] == [
        CASE_A,
        CASE_A,
        CASE_B,
        CASE_B,
        CASE_C,
    ]
    library = TreeLibrary('alignment', 0.01, 0.04)
    assert not library.nearest(T1).found
    library.add('ledge', ([-1, 0, 0], [0.0, 0.05, 0.05]), 'ledge')
    match = library.nearest(([-1, 0, 0], [0.0, 0.045, 0.05]))
    assert match.found and match.object_name == 'ledge' and match.decision == CASE_A
    assert match.distance == pytest.approx(0.005)
    store = Store(str(tmp_path / 'cell.db'))
    with pytest.raises(StoreError, match="no position learner 'ledge'"):
        store.save_object('ledge', [-1, 0, 0], [0.0, 0.05, 0.05], 'ledge')
    PersistentLearner(store, 'ledge', POSITION)
    store.save_object('ledge', [-1, 0, 0], [0.0, 0.05, 0.05], 'ledge')
    store.save_object('ledge', [-1, 0, 0], [0.0, 0.06, 0.05], 'ledge')  # replaced, not doubled
    store.close()
    assert Store(str(tmp_path / 'cell.db')).objects() == [
        ('ledge', [-1, 0, 0], [0.0, 0.06, 0.05], 'ledge')
    ]
    with pytest.raises(ValueError, match='unknown tree distance'):
        TreeLibrary('euclid')


def test_a_deep_chain_is_measured_without_recursion_and_bigger_trees_are_refused():
    from grasp_vision.medial_axis_tree import MAX_TREE_NODES

    n = MAX_TREE_NODES
    chain = (list(range(-1, n - 1)), [0.0] + [0.001] * (n - 1))
    library = TreeLibrary('edit', 0.015, 0.075)
    library.add('chain', chain, 'chain')
    match = library.nearest(([-1, 0, 0], [0.0, 0.05, 0.05]))
    assert match.found and math.isfinite(match.distance)
    assert td.zhang_shasha_python(td.prepare(chain), td.prepare(chain)) == 0.0
    with pytest.raises(td.TreeError, match='more than'):
        td.prepare((list(range(-1, n)), [0.0] * (n + 1)))


def test_absurd_branch_lengths_are_refused():
    with pytest.raises(td.TreeError, match='at most'):
        td.prepare(([-1, 0], [0.0, 1.5e308]))
