"""Transfer pays (Zhang & Roessler section 6): on a new object of a known family, a
position learner started by the similarity library (case A or B) reaches the optimal
grasp in fewer trials than a fresh one.

Per seed: the cell learns ``--family`` (ledge_bolt, centre of mass 23 mm off the centre
of area) over ``--presentations`` presentations at random poses; the store is then
copied, and the new object ``--new`` (ledge_bolt_5) is learned twice from the same
state at the same poses: once with the library choosing the position learner, once with
a fresh position learner (the orientation learner is the same trained one in both).
Trials to the optimal grasp (stable, |T| under the threshold), capped at ``--steps``.

Run: ./cell experiment transfer_position_learner [--seeds 5] [--jobs 2]
Writes OUT/transfer.csv and OUT/transfer.png (default OUT: docs/results/transfer).
"""

import argparse
import csv
import multiprocessing
import os
import sqlite3
import sys
import tempfile
import time

import numpy as np

from grasp_evaluation.in_process_cell import InProcessCell, grasp_error
from grasp_similarity.library import CASE_NAMES

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def learn_new(store, seed, args, similarity):
    cell = InProcessCell(store, seed=seed + 100)  # the same simulator seed for both conditions
    try:
        poses = np.random.default_rng(3000 + seed)
        trials = []
        for _ in range(args.tests):
            cell.present(args.new)
            cell.place(poses)
            name = args.new if similarity else f'{args.new}_fresh'
            try:
                out = cell.learn_grasp(name, steps_max=args.steps, similarity=similarity)
            except RuntimeError as error:  # the object left the camera's view (knocked off)
                print(f'  seed {seed}: {name}: {error}; counted as not reached', flush=True)
                trials.append((args.steps + 1, False, float('nan'), 'lost', float('nan')))
                continue
            _, com = grasp_error(cell, out)
            trials.append(
                (
                    out.steps if out.success else args.steps + 1,
                    out.success,
                    com,
                    CASE_NAMES[out.match.decision] if out.match else 'fresh',
                    out.match.distance if out.match and out.match.found else float('nan'),
                )
            )
        return trials
    finally:
        cell.close()


def run(job):
    seed, args = job
    started = time.monotonic()
    with tempfile.TemporaryDirectory(prefix='transfer-') as directory:
        trained = os.path.join(directory, 'trained.db')
        cell = InProcessCell(trained, seed=seed)
        training = []
        try:
            for _ in range(args.presentations):
                cell.present(args.family)
                try:
                    out = cell.learn_grasp(args.family, steps_max=args.steps, similarity=True)
                    training.append((out.steps, out.success))
                except RuntimeError as error:  # the object left the camera's view
                    print(f'  seed {seed}: {args.family}: {error}', flush=True)
                    training.append((args.steps, False))
        finally:
            cell.close()
        results = {}
        for condition, similarity in (('library', True), ('fresh', False)):
            copy = os.path.join(directory, f'{condition}.db')
            with sqlite3.connect(trained) as source, sqlite3.connect(copy) as target:
                source.backup(target)
            results[condition] = learn_new(copy, seed, args, similarity)
    print(
        f'  seed {seed}: training on {args.family} {training}; {args.new}: library '
        f'{[(t[0], t[3]) for t in results["library"]]}, fresh {[t[0] for t in results["fresh"]]} '
        f'({time.monotonic() - started:.0f} s)',
        flush=True,
    )
    return seed, training, results


def main():
    parser = argparse.ArgumentParser(prog='./cell experiment transfer_position_learner')
    parser.add_argument('--seeds', type=int, default=5)
    parser.add_argument('--family', default='ledge_bolt')
    parser.add_argument('--new', default='ledge_bolt_5')
    parser.add_argument('--presentations', type=int, default=5)
    parser.add_argument('--tests', type=int, default=2, help='presentations of the new object')
    parser.add_argument('--steps', type=int, default=12)
    parser.add_argument('--jobs', type=int, default=2)
    parser.add_argument('--out', default=os.path.join(ROOT, 'docs', 'results', 'transfer'))
    parser.add_argument('--plot-only', action='store_true', help='plot OUT/transfer.csv again')
    args = parser.parse_args()
    if args.plot_only:
        return plot_csv(args)
    print(
        f'Transfer: position learner for {args.new} from the library (trained on {args.family}, '
        f'{args.presentations} presentations) vs fresh; {args.seeds} seeds, {args.tests} '
        'presentations each, '
        f'at most {args.steps} trials',
        flush=True,
    )
    with multiprocessing.get_context('spawn').Pool(args.jobs) as pool:
        results = pool.map(run, [(seed, args) for seed in range(args.seeds)], chunksize=1)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, 'transfer.csv'), 'w', newline='') as out:
        writer = csv.writer(out)
        writer.writerow(
            [
                'seed',
                'condition',
                'presentation',
                'trials_to_optimal',
                'optimal',
                'grasp_to_centre_of_mass_mm',
                'case',
                'tree_distance_mm',
            ]
        )
        for seed, _, conditions in results:
            for condition, rows in conditions.items():
                for k, (trials, ok, com, case, distance) in enumerate(rows, 1):
                    writer.writerow(
                        [
                            seed,
                            condition,
                            k,
                            trials,
                            ok,
                            round(com * 1000, 1),
                            case,
                            round(distance * 1000, 1),
                        ]
                    )
    summary = {}
    for condition in ('library', 'fresh'):
        per_seed = np.array([[t[0] for t in r[2][condition]] for r in results], float)
        ok = np.array([[t[1] for t in r[2][condition]] for r in results])
        summary[condition] = per_seed
        print(
            f'  {condition:8s}: trials to the optimal grasp {per_seed.mean():.2f} ± '
            f'{per_seed.mean(axis=1).std(ddof=1):.2f} '
            f'(mean ± sd over seeds; {args.steps + 1} = not reached), optimal in '
            f'{100 * ok.mean():.0f} %'
        )
    plot(summary, args)
    print(f'wrote {args.out}/transfer.csv and transfer.png')
    return 0


def plot_csv(args):
    with open(os.path.join(args.out, 'transfer.csv')) as f:
        rows = list(csv.DictReader(f))
    summary = {}
    for condition in ('library', 'fresh'):
        seeds = sorted({int(r['seed']) for r in rows})
        summary[condition] = np.array(
            [
                [
                    float(r['trials_to_optimal'])
                    for r in rows
                    if int(r['seed']) == s and r['condition'] == condition
                ]
                for s in seeds
            ]
        )
        print(
            f'  {condition:8s}: {summary[condition].mean():.2f} ± '
            f'{summary[condition].mean(axis=1).std(ddof=1):.2f}'
        )
    plot(summary, args)
    return 0


def plot(summary, args):
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 4))
    names = list(summary)
    means = [summary[n].mean(axis=1) for n in names]
    ax.boxplot(
        means,
        tick_labels=[f'{n}\n(case A/B)' if n == 'library' else 'fresh learner' for n in names],
    )
    for k, m in enumerate(means, 1):
        ax.scatter(np.full(len(m), k), m, color='k', zorder=3)
    ax.set(
        ylabel=f'trials to the optimal grasp on {args.new}',
        title=f'Position learner transfer ({len(means[0])} seeds)',
    )
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, 'transfer.png'), dpi=100)


if __name__ == '__main__':
    sys.exit(main())
