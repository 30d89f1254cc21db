"""Zhang & Roessler's Fig. 9: generalization of the orientation learner.

An orientation learner first trained on a simple ledge needs fewer steps to a locally
optimal grip on a new, more complex object than a fresh learner. Each episode starts
from a random rotation of the grasp line at the centre of area of the object at a random
pose and runs orientation steps (Algorithm 1's orientation episode: physics, images,
vision, self-valuation, Sarsa) until the grip is locally optimal or ``--max-steps``.
Both learners meet the same test poses and start rotations; over ``--seeds`` seeds.

Run: ./cell experiment fig9_orientation_transfer [--seeds 5] [--jobs 2]
Writes OUT/fig9.csv and OUT/fig9.png (default OUT: docs/results/fig9).
"""

import argparse
import csv
import math
import multiprocessing
import os
import sys
import tempfile
import time

import numpy as np

from grasp_evaluation.in_process_cell import InProcessCell
from grasp_learner.supervisor_core import (
    AlgorithmParameters,
    LearningOutcome,
    ObjectGrasp,
    orientation_episode,
)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def episode(cell, rng, max_steps, tolerance):
    """One orientation episode from a random pose and start rotation: steps taken, and
    whether it reached a locally optimal grip."""
    cell.place(rng)
    start = ObjectGrasp(yaw=math.pi / 2 + float(rng.uniform(-math.pi / 2, math.pi / 2)))
    out = LearningOutcome(grasp=start, observation=cell.first_look())
    params = AlgorithmParameters(orientation_tolerance=tolerance)
    try:
        steps, reached = orientation_episode(cell, out, params, max_steps)
    except RuntimeError:  # the object left the camera's view: the episode failed
        steps, reached = max_steps, False
    return steps, reached


def run(job):
    seed, condition, args = job
    with tempfile.TemporaryDirectory(prefix='fig9-') as directory:
        cell = InProcessCell(os.path.join(directory, 'cell.db'), seed=seed)
        try:
            started = time.monotonic()
            trained = []
            if condition == 'trained':
                cell.present(args.train_object)
                train_rng = np.random.default_rng(1000 + seed)
                trained = [
                    episode(cell, train_rng, args.max_steps, args.tolerance)
                    for _ in range(args.train_episodes)
                ]
            cell.present(args.test_object)
            test_rng = np.random.default_rng(2000 + seed)  # the same for both conditions
            tested = [
                episode(cell, test_rng, args.max_steps, args.tolerance)
                for _ in range(args.test_episodes)
            ]
            print(
                f'  seed {seed} {condition:7s}: training steps {[s for s, _ in trained]}, '
                f'test steps {[s for s, _ in tested]} ({cell.trials} trials, '
                f'{time.monotonic() - started:.0f} s)',
                flush=True,
            )
            return seed, condition, trained, tested
        finally:
            cell.close()


def main():
    parser = argparse.ArgumentParser(prog='./cell experiment fig9_orientation_transfer')
    parser.add_argument('--seeds', type=int, default=5)
    parser.add_argument('--train-object', default='ledge_5')
    parser.add_argument('--test-object', default='ledge_bolt')
    parser.add_argument('--train-episodes', type=int, default=15)
    parser.add_argument('--test-episodes', type=int, default=8)
    parser.add_argument(
        '--max-steps', type=int, default=6, help='orientation steps per episode at most'
    )
    parser.add_argument(
        '--tolerance', type=float, default=0.3, help='locally optimal: penalty above -this'
    )
    parser.add_argument('--jobs', type=int, default=2)
    parser.add_argument('--out', default=os.path.join(ROOT, 'docs', 'results', 'fig9'))
    args = parser.parse_args()
    jobs = [
        (seed, condition, args) for seed in range(args.seeds) for condition in ('trained', 'fresh')
    ]
    print(
        f'Fig. 9: orientation learner trained on {args.train_object} ({args.train_episodes} '
        'episodes) vs '
        f'fresh, on {args.test_object} ({args.test_episodes} episodes), {args.seeds} seeds',
        flush=True,
    )
    with multiprocessing.get_context('spawn').Pool(args.jobs) as pool:
        results = pool.map(run, jobs, chunksize=1)
    os.makedirs(args.out, exist_ok=True)
    steps = {
        c: np.array([[s for s, _ in r[3]] for r in results if r[1] == c], float)
        for c in ('trained', 'fresh')
    }
    reached = {
        c: np.array([[ok for _, ok in r[3]] for r in results if r[1] == c])
        for c in ('trained', 'fresh')
    }
    with open(os.path.join(args.out, 'fig9.csv'), 'w', newline='') as out:
        writer = csv.writer(out)
        writer.writerow(['seed', 'condition', 'phase', 'episode', 'steps', 'locally_optimal'])
        for seed, condition, trained, tested in results:
            for phase, rows in (('train', trained), ('test', tested)):
                for k, (s, ok) in enumerate(rows, 1):
                    writer.writerow([seed, condition, phase, k, s, ok])
    print(
        f'\n{"test episode":>12s} '
        + ' '.join(f'{k:>5d}' for k in range(1, args.test_episodes + 1))
        + '   mean'
    )
    for c in ('trained', 'fresh'):
        m = steps[c].mean(axis=0)
        print(
            f'{c:>12s} ' + ' '.join(f'{v:5.2f}' for v in m) + f'   {steps[c].mean():.2f} '
            f'(per-seed mean sd {steps[c].mean(axis=1).std(ddof=1):.2f}; '
            f'{100 * reached[c].mean():.0f} % of episodes locally optimal)'
        )
    plot(steps, args)
    print(f'wrote {args.out}/fig9.csv and fig9.png')
    return 0


def plot(steps, args):
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4))
    episodes = np.arange(1, args.test_episodes + 1)
    for c, colour in (('trained', 'tab:blue'), ('fresh', 'tab:orange')):
        mean, sd = steps[c].mean(axis=0), steps[c].std(axis=0, ddof=1)
        label = f'trained on {args.train_object}' if c == 'trained' else 'fresh learner'
        ax.plot(episodes, mean, marker='o', color=colour, label=label)
        ax.fill_between(episodes, mean - sd, mean + sd, color=colour, alpha=0.2)
    ax.set(
        xlabel=f'episode on {args.test_object}',
        ylabel='orientation steps to a locally optimal grip',
        title=f'Orientation learner generalization ({len(steps["fresh"])} seeds, mean ± sd)',
    )
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, 'fig9.png'), dpi=100)


if __name__ == '__main__':
    sys.exit(main())
