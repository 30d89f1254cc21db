"""How many episodes does the position learner need? Zhang & Roessler's position learner
(Sarsa over a B-spline Q of (D, T) and a translation), left to learn on parts whose centre
of mass lies off their centre of area, one goal of at most ``--budget`` trials per
presentation, as `./cell eval` allows.

Per seed, one fresh store and one position learner learn the train split's dense-insert
parts (``--objects``), presented in turn at random poses, ``--presentations`` times in all.
Every goal starts from Algorithm 1's initial grasp (not from the part's learned grasp:
``start_from_learned`` off), so that what improves is the learner, not the start. Per
goal: whether it reached the optimal grasp (``optimal``: held, not moved, |T| under the
threshold), the trials it took, and the true centre of mass's distance from the goal's
reported grasp line (ground truth, for the study only). A wrist-sensor check comes first:
on one part, the hold torque per unit of weight against the true centre of mass's offset
from the grasp line, for grasps 10 mm apart.

Run: ./cell experiment position_learner_episodes [--seeds 2] [--presentations 48]
[--set NAME=VALUE ...] [--position JSON] [--out DIR]. Writes DIR/episodes.csv, DIR/sensor.csv and
DIR/episodes.png (default DIR: docs/results/position_learner).
"""

import argparse
import csv
import glob
import json
import multiprocessing
import os
import tempfile
import time

import numpy as np

from grasp_evaluation.evaluation import add_algorithm_argument, algorithm_settings
from grasp_evaluation.in_process_cell import InProcessCell
from grasp_learner.supervisor_core import (
    AlgorithmParameters,
    distance_from_line,
    to_object_frame,
)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_OBJECTS = os.path.join(ROOT, 'var', 'objects', 'train', 'train_dense_insert_*.urdf')


def com_line_mm(cell, grasp, obs):
    x, y, yaw = grasp.in_table((obs.centroid.x, obs.centroid.y), obs.axis_angle)
    return 1000 * distance_from_line(cell.truth()['center_of_mass'], x, y, yaw)


def sensor_check(store, objects):
    """Rows (object, move_mm, offset_mm, torque_mNm, weight_N, torque/weight_mm)."""
    cell = InProcessCell(store, seed=7, object_dirs=[os.path.dirname(objects[0])])
    rows = []
    try:
        for name in objects[:2]:
            for move in (-0.01, 0.0, 0.01):
                cell.present(name)
                obs = cell.first_look()
                grasp = cell.initial_grasp(obs).translated(move, 0.0, 0.06)
                com = cell.truth()['center_of_mass']
                u, _ = to_object_frame((obs.centroid.x, obs.centroid.y), obs.axis_angle, com)
                valuation, _, torque = cell.trial(grasp, obs, 'sensor', 0, 0)
                weight = valuation.lift_force_step
                rows.append(
                    (
                        os.path.basename(name).removesuffix('.urdf'),
                        1000 * move,
                        1000 * (u - grasp.u),  # along the axis: what the torque is about
                        1000 * torque,
                        weight,
                        1000 * torque / weight if weight > 0 else float('nan'),
                    )
                )
    finally:
        cell.close()
    return rows


def run(job):
    seed, args = job
    started = time.monotonic()
    rows = []
    with tempfile.TemporaryDirectory(prefix='position-episodes-') as directory:
        cell = InProcessCell(
            os.path.join(directory, 'cell.db'),
            seed=seed,
            object_dirs=[os.path.dirname(args.objects[0])],
            algorithm=AlgorithmParameters(**dict(args.algorithm, start_from_learned=False)),
            learner_configs={'position': args.position} if args.position else None,
        )
        rng = np.random.default_rng(seed)
        try:
            for k in range(args.presentations):
                name = args.objects[k % len(args.objects)]
                cell.present(name)
                cell.place(rng)
                try:
                    out = cell.learn_grasp('study', steps_max=args.budget)
                except RuntimeError as error:  # the part left the camera's view
                    print(f'  seed {seed} #{k + 1}: {error}', flush=True)
                    continue
                rows.append(
                    (
                        seed,
                        k + 1,
                        os.path.basename(name).removesuffix('.urdf'),
                        out.steps,
                        out.success,
                        com_line_mm(cell, out.grasp, out.observation),
                        1000 * out.hold_torque,
                    )
                )
        finally:
            cell.close()
    print(f'  seed {seed}: {len(rows)} goals in {time.monotonic() - started:.0f} s', flush=True)
    return rows


def write_csv(path, header, rows):
    """``rows`` under the space-separated column names ``header``."""
    with open(path, 'w', newline='') as f:
        writer = csv.writer(f)
        writer.writerow(header.split())
        writer.writerows(rows)


def rolling(values, window):
    values = np.asarray(values, float)
    return np.array([values[max(0, i - window + 1) : i + 1].mean() for i in range(len(values))])


def plot(rows, path, window):
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.6))
    for seed in sorted({r[0] for r in rows}):
        mine = [r for r in rows if r[0] == seed]
        k = [r[1] for r in mine]
        a.plot(k, rolling([r[4] for r in mine], window), label=f'seed {seed}')
        b.plot(k, rolling([r[5] for r in mine], window), label=f'seed {seed}')
    a.set(xlabel='presentation', ylabel=f'optimal within the budget (mean of {window})')
    b.set(xlabel='presentation', ylabel=f'centre of mass to grasp line, mm (mean of {window})')
    a.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def main():
    parser = argparse.ArgumentParser(prog='./cell experiment position_learner_episodes')
    parser.add_argument('--objects', nargs='+', default=sorted(glob.glob(DEFAULT_OBJECTS)))
    parser.add_argument('--seeds', type=int, default=2)
    parser.add_argument('--presentations', type=int, default=48)
    parser.add_argument('--budget', type=int, default=5, help='trials per goal at most')
    parser.add_argument('--window', type=int, default=8, help='goals per point of the plot')
    add_algorithm_argument(parser)
    parser.add_argument(
        '--position',
        type=json.loads,
        default=None,
        metavar='JSON',
        help='position learner settings over learner_core.DEFAULTS, e.g. '
        '\'{"dimensions": [[0, 0.06, 3, 2], [-0.01, 0.01, 4, 2], [-0.03, 0.03, 6, 2], '
        "[-0.03, 0.03, 6, 2]]}'",
    )
    parser.add_argument('--jobs', type=int, default=2)
    parser.add_argument('--out', default=os.path.join(ROOT, 'docs', 'results', 'position_learner'))
    args = parser.parse_args()
    if not args.objects:
        parser.error(f'no objects (run ./cell objects generate first: {DEFAULT_OBJECTS})')
    try:
        args.algorithm = algorithm_settings(args.algorithm)
    except ValueError as error:
        parser.error(str(error))
    os.makedirs(args.out, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix='position-sensor-') as directory:
        sensor = sensor_check(os.path.join(directory, 'cell.db'), args.objects)
    write_csv(
        os.path.join(args.out, 'sensor.csv'),
        'object move_mm com_offset_mm torque_mNm weight_N torque_per_weight_mm',
        sensor,
    )
    for row in sensor:
        print(
            '  sensor: {} move {:+.0f} mm: offset {:+.1f} mm, T {:+.2f} mN m, '
            'W {:.3f} N, T/W {:+.1f} mm'.format(*row)
        )
    with multiprocessing.get_context('spawn').Pool(args.jobs) as pool:
        results = pool.map(run, [(seed, args) for seed in range(args.seeds)], chunksize=1)
    rows = [row for rows in results for row in rows]
    write_csv(
        os.path.join(args.out, 'episodes.csv'),
        'seed presentation object trials optimal com_line_mm torque_mNm',
        rows,
    )
    plot(rows, os.path.join(args.out, 'episodes.png'), args.window)
    third = max(1, args.presentations // 3)
    for name, part in (
        ('first', [r for r in rows if r[1] <= third]),
        ('last', [r for r in rows if r[1] > args.presentations - third]),
    ):
        if part:
            print(
                f'{name} {third} presentations: optimal {np.mean([r[4] for r in part]):.2f}, '
                f'trials {np.mean([r[3] for r in part]):.2f}, centre of mass to line median '
                f'{np.median([r[5] for r in part]):.1f} mm'
            )
    print(f'wrote {args.out}/episodes.csv, sensor.csv and episodes.png')


if __name__ == '__main__':
    main()
