"""Nearest-neighbour query against a library of 10,000 stored medial-axis trees.
Run: ./cell bench similarity_query [--library 10000] [--queries 60]

The library: random rooted ordered trees of 2..40 nodes, branches 2..80 mm (seeded).
The queries: most are stored trees seen again (every length moved by 1 mm sensor noise,
a third with a spur added or removed), the rest new random trees. Printed: the time of
the exact search (sorted-lengths lower bound of all trees, then, in order of the bound
until it passes the best, the Euler-string bound and the exact Zhang-Shasha distance of
each candidate) at p50/p95, how many exact distances it needed, and brute force over
the whole library for the same queries. The search is multi-step (library.py): the
candidates that pass the Euler bound wait in a heap and get their exact distance in
order of it; "exact after each Euler bound" is the plain filter it replaced.
One core: the search is single-threaded.
"""

import argparse
import os
import sys
import time

import numpy as np

from grasp_similarity import tree_distance
from grasp_similarity.library import TreeLibrary


def random_tree(rng, n):
    parent = [-1] + [int(rng.integers(0, k)) for k in range(1, n)]
    kids = [[] for _ in range(n)]
    for k in range(1, n):
        kids[parent[k]].append(k)
    order, todo = [], [0]
    while todo:  # preorder
        u = todo.pop()
        order.append(u)
        todo.extend(reversed(kids[u]))
    index = {u: i for i, u in enumerate(order)}
    return [-1] + [index[parent[u]] for u in order[1:]], [0.0] + list(
        rng.uniform(0.002, 0.08, n - 1)
    )


def seen_again(rng, tree):
    parent, length = (
        list(tree[0]),
        [max(0.0, v + float(rng.normal(0, 0.001))) if k else 0.0 for k, v in enumerate(tree[1])],
    )
    if rng.random() < 1 / 3:
        leaves = [k for k in range(1, len(parent)) if k not in parent]
        if len(parent) > 2 and leaves and rng.random() < 0.5:  # a spur lost
            drop = leaves[int(rng.integers(len(leaves)))]
            keep = [k for k in range(len(parent)) if k != drop]
            index = {k: i for i, k in enumerate(keep)}
            parent = [-1] + [index[parent[k]] for k in keep[1:]]
            length = [length[k] for k in keep]
        else:  # a spur more, as the last node
            parent.append(int(rng.integers(len(parent))) if len(parent) > 1 else 0)
            length.append(float(rng.uniform(0.002, 0.006)))
            tree_distance.prepare((parent, length))
    return parent, length


def main():
    parser = argparse.ArgumentParser(prog='./cell bench similarity_query')
    parser.add_argument('--library', type=int, default=10000)
    parser.add_argument('--queries', type=int, default=60)
    parser.add_argument('--seed', type=int, default=0)
    args = parser.parse_args()
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})  # one core
    rng = np.random.default_rng(args.seed)
    started = time.perf_counter()
    library = TreeLibrary('edit', 0.015, 0.06, pivots=24)
    trees = [random_tree(rng, int(rng.integers(2, 41))) for _ in range(args.library)]
    for k, tree in enumerate(trees):
        library.add(f'object_{k}', tree, f'learner_{k}')
    print(
        f'library: {len(library)} trees, {np.mean([len(t[0]) for t in trees]):.1f} nodes on '
        'average '
        f'(built in {time.perf_counter() - started:.1f} s)'
    )
    kinds = ['seen again' if rng.random() < 0.8 else 'unrelated' for _ in range(args.queries)]
    queries = [
        tree_distance.prepare(
            seen_again(rng, trees[int(rng.integers(len(trees)))])
            if kind == 'seen again'
            else random_tree(rng, int(rng.integers(2, 41)))
        )
        for kind in kinds
    ]
    variants = {
        'brute force (C Zhang-Shasha)': dict(prune=False),
        'sorted-lengths bound': dict(pivots=False, euler=False),
        'sorted + 24 pivots': dict(euler=False),
        'sorted + Euler, exact after each Euler bound': dict(pivots=False, exact_every=1),
        'sorted + Euler strings, multi-step (default)': dict(pivots=False),
        'sorted + pivots + Euler strings': dict(),
    }
    times = {name: [] for name in variants}
    counts = {name: [] for name in variants}
    for q in queries:
        answers = set()
        for name, options in variants.items():
            t = time.perf_counter()
            match = library.nearest(q, **options)
            times[name].append((time.perf_counter() - t) * 1000)
            counts[name].append(
                match.exact_distances if options.get('prune', True) else len(library)
            )
            answers.add(round(match.distance, 12))
        if len(answers) != 1:
            print(f'MISMATCH between the variants: {answers}', file=sys.stderr)
            return 1
    kinds = np.array(kinds)
    print(
        f'{len(queries)} queries ({(kinds == "seen again").sum()} stored trees seen again with '
        'noise, '
        f'{(kinds == "unrelated").sum()} unrelated new trees); every variant returned the same '
        'exact distance'
    )
    print(
        f'  {"":46s} {"all p50":>8s} {"all p95":>8s} {"seen p95":>9s} {"new p95":>8s}  exact '
        'distances (median, max)'
    )
    for name in variants:
        t = np.array(times[name])
        c = np.array(counts[name])
        print(
            f'  {name:46s} {np.percentile(t, 50):6.1f}ms {np.percentile(t, 95):6.1f}ms '
            f'{np.percentile(t[kinds == "seen again"], 95):7.1f}ms '
            f'{np.percentile(t[kinds == "unrelated"], 95):6.1f}ms'
            f'  {int(np.median(c)):5d}, {int(c.max()):5d}'
        )
    pair = np.mean([_time_pair(queries[k], library.trees[k]) for k in range(20)])
    print(
        f'  brute force in pure Python ({pair * 1000:.1f} ms a pair): about '
        f'{pair * len(library):.0f} s a query'
    )
    return 0


def _time_pair(a, b):
    t = time.perf_counter()
    tree_distance.zhang_shasha_python(a, b)
    return time.perf_counter() - t


if __name__ == '__main__':
    sys.exit(main())
