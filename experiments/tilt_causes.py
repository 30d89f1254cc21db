"""Why do held parts tilt in the fingers? One trial of Algorithm 1's first grasp on each
object of a split, with the ground truth beside what the cell saw (issue 43).

Per object and pose (seeded): the part's tilt in the hold, the true centre of mass's
height above the table against the height the fingers closed at (half the seen top plus
the grasp offset: ``InProcessCell.trial``), its distance from the grasp line, the seen top
height, and the cell's own word (stable, grade, the grip view's shift). Then the tilt by
the centre of mass's height over the fingers, in bins, and the grip view against the
tilt. Tuning on this is for train splits only.

Run: ./cell experiment tilt_causes [--split random_urdfs_train] [--limit 40] [--poses 2]
[--seed 5] [--out FILE.csv]
"""

import argparse
import csv
import math
import os
import sys
import tempfile

import numpy as np

from grasp_evaluation.in_process_cell import InProcessCell
from grasp_sim import world_files

COLUMNS = (
    'object',
    'family',
    'pose',
    'top_mm',
    'grasp_mm',
    'com_z_mm',
    'com_over_fingers_mm',
    'com_line_mm',
    'held',
    'tilt_deg',
    'stable',
    'grade',
    'grip_shift_mm',
)
BINS = (-math.inf, -5.0, 0.0, 5.0, 10.0, math.inf)  # mm of centre of mass over the fingers


def trials(cell, rows, poses, rng):
    """Yield one COLUMNS row per object and pose."""
    c = cell.sim.config
    for row in rows:
        cell.present(row['urdf'])
        for pose_index in range(poses):
            pose = (
                float(rng.uniform(*c.spawn_x)),
                float(rng.uniform(*c.spawn_y)),
                float(rng.uniform(-math.pi, math.pi)),
            )
            try:
                cell.place_at(pose)
                obs = cell.first_look()
                com_z = float(cell.truth()['center_of_mass'][2])
                v, _, _ = cell.trial(cell.initial_grasp(obs), obs, 'tilt', 0, 0)
            except RuntimeError as error:  # out of view or reach: noted, not counted
                print(f'  {row["name"]} pose {pose_index}: {error}', file=sys.stderr)
                continue
            t = cell.trial_log[-1]
            grasp_z = max(0.006, 0.5 * obs.centroid.z + cell.settings.grasp_offset)
            yield dict(
                object=row['name'],
                family=row['family'],
                pose=pose_index,
                top_mm=round(1000 * obs.centroid.z, 1),
                grasp_mm=round(1000 * grasp_z, 1),
                com_z_mm=round(1000 * com_z, 1),
                com_over_fingers_mm=round(1000 * (com_z - grasp_z), 1),
                com_line_mm=round(t['com_line_truth_mm'], 1),
                held=bool(t['held_truth']),
                tilt_deg=round(t['tilt_truth_deg'], 2),
                stable=bool(v.stable),
                grade=round(t['grade'], 1),
                grip_shift_mm=round(1000 * t['grip_shift'], 2),
            )


def summary(rows):
    """Lines: per bin of the centre of mass's height over the fingers, the held trials,
    the median tilt and the share tilted more than 5 degrees."""
    lines = ['| CoM over the fingers (mm) | held trials | median tilt (deg) | tilted > 5 deg |']
    lines.append('|---|---|---|---|')
    held = [r for r in rows if r['held']]
    for low, high in zip(BINS[:-1], BINS[1:], strict=True):
        mine = [r['tilt_deg'] for r in held if low <= r['com_over_fingers_mm'] < high]
        if mine:
            lines.append(
                f'| {low:g} to {high:g} | {len(mine)} | {np.median(mine):.1f} | '
                f'{np.mean(np.array(mine) > 5):.2f} |'
            )
    return lines


def by_shift(rows, tolerance_mm):
    """Lines: the held trials by the grip view's word (the part moved in the fingers by more
    than ``tolerance_mm``, or not) against the truth (tilted more than 5 degrees or not)."""
    held = [r for r in rows if r['held'] and not math.isnan(r['grip_shift_mm'])]
    lines = [f'| grip view (tolerance {tolerance_mm:g} mm) | held trials | tilted > 5 deg |']
    lines.append('|---|---|---|')
    for name, moved in (('moved in the fingers', True), ('did not move', False)):
        mine = [r for r in held if (r['grip_shift_mm'] > tolerance_mm) == moved]
        tilted = sum(r['tilt_deg'] > 5 for r in mine)
        lines.append(f'| {name} | {len(mine)} | {tilted} |')
    return lines


def main():
    parser = argparse.ArgumentParser(prog='./cell experiment tilt_causes')
    parser.add_argument('--split', default='random_urdfs_train', choices=world_files.SPLIT_NAMES)
    parser.add_argument('--world', default=world_files.DEFAULT_DIR)
    parser.add_argument('--limit', type=int, default=40)
    parser.add_argument('--poses', type=int, default=2)
    parser.add_argument('--seed', type=int, default=5)
    parser.add_argument('--out', default='', help='also write the rows as CSV')
    args = parser.parse_args()
    if args.split.endswith('test'):
        print(
            'tilt_causes: note: a test split is for reporting, never for tuning', file=sys.stderr
        )
    if args.limit < 1 or args.poses < 1:
        parser.error('--limit and --poses must be at least 1')
    manifest = world_files.ensure_split(args.world, args.split)[: args.limit]
    directories = sorted({os.path.dirname(os.path.abspath(r['urdf'])) for r in manifest})
    rows = []
    print(' '.join(f'{c[:10]:>10s}' for c in COLUMNS), flush=True)
    with tempfile.TemporaryDirectory(prefix='tilt-causes-') as directory:
        cell = InProcessCell(
            os.path.join(directory, 'cell.db'), seed=args.seed, object_dirs=directories
        )
        cell.grade_trials = True  # the side camera's grade and the truth in trial_log
        try:
            for row in trials(cell, manifest, args.poses, np.random.default_rng(args.seed)):
                rows.append(row)
                print(' '.join(f'{str(row[c])[:10]:>10s}' for c in COLUMNS), flush=True)
        finally:
            cell.close()
    tolerance = 1000 * cell.algorithm.grip_shift_tolerance
    print('\n'.join(['', *summary(rows), '', *by_shift(rows, tolerance)]))
    if args.out:
        with open(args.out, 'w', newline='') as out:
            writer = csv.DictWriter(out, fieldnames=COLUMNS)
            writer.writeheader()
            writer.writerows(rows)
    return 0


if __name__ == '__main__':
    sys.exit(main())
