"""Does the node graph a user runs learn as well as ``./cell eval``'s in-process cell, on the
same objects, in the same order, at the same poses (issue 43, item 5)?

Per seed: a plan with ``./cell eval``'s order of presentations and its poses
(``evaluation.pose_for``), then ``./cell learn --plan PLAN --final --steps BUDGET`` on a
fresh store: the nodes over DDS, each presentation one learn_grasp goal of at most BUDGET
trials, then the learned grasp once more from the presentation's pose, graded by the side
camera (eval's final trial). Then the same objects, seeds and budget through
``./cell eval --strategies zhang``, unless ``--no-eval``. Prints final success by
presentation number and seed for both, and writes OUT/graph_seed_S/learn.csv,
OUT/plan_seed_S.csv and OUT/eval/ (eval's report).

Run: ./cell experiment graph_presentations --split random_urdfs_test --limit 10 \\
         --iterations 3 --seeds 0 1 --out docs/results/graph_presentations
"""

import argparse
import csv
import os
import subprocess
import sys
import types

import numpy as np

from grasp_evaluation.evaluation import pose_for
from grasp_evaluation.figures import read_presentations
from grasp_sim import world_files
from grasp_sim.cell_sim import SimConfig
from grasp_sim.world_files import DEFAULT_DIR

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CELL = os.path.join(ROOT, 'cell')


def plan_rows(objects, iterations, seed):
    """eval's presentations of one seed: its order (run_job) and its poses (pose_for)."""
    cell = types.SimpleNamespace(sim=types.SimpleNamespace(config=SimConfig()))
    rows = []
    for iteration in range(iterations):
        order = np.random.default_rng([seed, iteration]).permutation(len(objects))
        for k in order:
            x, y, yaw = pose_for(cell, seed, iteration, int(k))
            rows.append(
                dict(presentation=iteration + 1, object=objects[int(k)], x=x, y=y, yaw=yaw)
            )
    return rows


def by_presentation(rows, key):
    """``{presentation: (successes, presentations)}`` of ``rows`` (dicts of strings)."""
    out = {}
    for r in rows:
        done, n = out.get(int(r['presentation']), (0, 0))
        out[int(r['presentation'])] = (done + (r[key] in ('True', True)), n + 1)
    return out


def line(label, counts):
    done = sum(d for d, _ in counts.values())
    total = sum(n for _, n in counts.values())
    each = ', '.join(f'#{p} {d}/{n}' for p, (d, n) in sorted(counts.items()))
    return f'  {label:22s} {done}/{total} = {done / max(total, 1):.2f}   ({each})'


def main():
    parser = argparse.ArgumentParser(prog='./cell experiment graph_presentations')
    parser.add_argument('--split', default='random_urdfs_test', choices=world_files.SPLIT_NAMES)
    parser.add_argument('--world', default=DEFAULT_DIR)
    parser.add_argument('--limit', type=int, default=10)
    parser.add_argument('--iterations', type=int, default=3)
    parser.add_argument('--seeds', type=int, nargs='+', default=[0, 1])
    parser.add_argument('--budget', type=int, default=5)
    parser.add_argument('--no-eval', action='store_true', help='the graph only')
    parser.add_argument('--out', default='/tmp/graph_presentations')
    args = parser.parse_args()
    manifest = world_files.ensure_split(args.world, args.split, log=print)[: args.limit]
    objects = [os.path.abspath(r['urdf']) for r in manifest]
    os.makedirs(args.out, exist_ok=True)
    graph = {}
    for seed in args.seeds:
        plan = os.path.join(args.out, f'plan_seed_{seed}.csv')
        with open(plan, 'w', newline='') as out:
            writer = csv.DictWriter(out, fieldnames=['presentation', 'object', 'x', 'y', 'yaw'])
            writer.writeheader()
            writer.writerows(plan_rows(objects, args.iterations, seed))
        learned = os.path.join(args.out, f'graph_seed_{seed}')
        command = [CELL, 'learn', '--plan', plan, '--final', '--steps', str(args.budget)]
        print(' '.join(command[1:]), '--out', learned, flush=True)
        done = subprocess.run([*command, '--out', learned], cwd=ROOT)
        if done.returncode != 0:
            print(f'graph_presentations: ./cell learn failed ({done.returncode})', file=sys.stderr)
            return 1
        with open(os.path.join(learned, 'learn.csv'), newline='') as rows:
            graph[seed] = list(csv.DictReader(rows))
    evaluated = {}
    if not args.no_eval:
        eval_out = os.path.join(args.out, 'eval')
        command = [
            CELL, 'eval', '--split', args.split, '--world', args.world, '--limit',
            str(args.limit), '--iterations', str(args.iterations), '--budget', str(args.budget),
            '--seeds', *map(str, args.seeds), '--strategies', 'zhang', '--out', eval_out,
        ]  # fmt: skip
        print(' '.join(command[1:]), flush=True)
        if subprocess.run(command, cwd=ROOT).returncode != 0:
            print('graph_presentations: ./cell eval failed', file=sys.stderr)
            return 1
        for r in read_presentations(os.path.join(eval_out, 'presentations.csv')):
            evaluated.setdefault(int(r['seed']), []).append(dict(r, presentation=r['iteration']))
    print(f'\nfinal success (graded 80 or more), {len(objects)} objects of {args.split}:')
    for seed in args.seeds:
        print(f' seed {seed}')
        print(line('node graph', by_presentation(graph[seed], 'final_success')))
        if seed in evaluated:
            rows = evaluated[seed]
            graded = [dict(r, graded=float(r['final_grade']) >= 80) for r in rows]
            print(line('in-process, graded', by_presentation(graded, 'graded')))
            print(line('in-process, + truth', by_presentation(rows, 'final_success')))
    return 0


if __name__ == '__main__':
    sys.exit(main())
