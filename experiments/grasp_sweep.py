"""A scripted grid of grasps on one object, each valued by the cell's own valuation: what
would the learners be told about every grasp near Algorithm 1's first one?

Per pose (seeded, as ``./cell eval`` draws them): the object is put back at the pose before
every trial; the grasp is the initial grasp (``supervisor_core.initial_grasp``) turned by
each ``--yaws`` offset and moved along the part by each ``--moves`` offset. The same
physics, images, vision and valuation as the node graph (``in_process_cell``); no learner
acts and nothing is learned.

Run: ./cell experiment grasp_sweep [--object ledge_bolt] [--poses 2] [--seed 3]
[--yaws -30 -15 0 15 30] [--moves -20 -10 0 10 20] [--out FILE.csv]
"""

import argparse
import csv
import dataclasses
import math
import os
import tempfile

import numpy as np

from grasp_evaluation.in_process_cell import InProcessCell

COLUMNS = (
    'pose',
    'yaw_offset_deg',
    'move_mm',
    'stable',
    'theta_diff_deg',
    'd_diff_mm',
    'orientation_penalty',
    'position_penalty',
    'torque_mNm',
)


def sweep(cell, rng, poses, yaws, moves):
    """Yield one row per trial (see COLUMNS)."""
    c = cell.sim.config
    for pose_index in range(poses):
        pose = (
            float(rng.uniform(*c.spawn_x)),
            float(rng.uniform(*c.spawn_y)),
            float(rng.uniform(-math.pi, math.pi)),
        )
        for yaw in yaws:
            for move in moves:
                cell.place_at(pose)
                obs = cell.first_look()
                start = cell.initial_grasp(obs)
                grasp = dataclasses.replace(
                    start.translated(move / 1000.0, 0.0, cell.algorithm.grasp_limit),
                    yaw=start.yaw + math.radians(yaw),
                )
                v, _, torque = cell.trial(grasp, obs, 'sweep', 0, 0)
                yield dict(
                    pose=pose_index,
                    yaw_offset_deg=yaw,
                    move_mm=move,
                    stable=bool(v.stable),
                    theta_diff_deg=round(math.degrees(v.theta_diff), 2),
                    d_diff_mm=round(1000.0 * v.d_diff, 2),
                    orientation_penalty=round(v.orientation_penalty, 3),
                    position_penalty=round(v.position_penalty, 3),
                    torque_mNm=round(1000.0 * torque, 2),
                )


def main():
    parser = argparse.ArgumentParser(prog='./cell experiment grasp_sweep')
    parser.add_argument('--object', default='ledge_bolt', help='a catalog object')
    parser.add_argument('--poses', type=int, default=2)
    parser.add_argument('--seed', type=int, default=3)
    parser.add_argument('--yaws', type=float, nargs='+', default=[-30, -15, 0, 15, 30])
    parser.add_argument('--moves', type=float, nargs='+', default=[-20, -10, 0, 10, 20])
    parser.add_argument('--out', default='', help='also write the table as CSV')
    args = parser.parse_args()
    if args.poses < 1:
        parser.error('--poses must be at least 1')
    rows = []
    print(' '.join(f'{c[:12]:>12s}' for c in COLUMNS), flush=True)
    with tempfile.TemporaryDirectory(prefix='grasp-sweep-') as directory:
        cell = InProcessCell(os.path.join(directory, 'cell.db'), seed=args.seed)
        try:
            cell.present(args.object)
            rng = np.random.default_rng(args.seed)
            for row in sweep(cell, rng, args.poses, args.yaws, args.moves):
                rows.append(row)
                print(' '.join(f'{str(row[c]):>12s}' for c in COLUMNS), flush=True)
        finally:
            cell.close()
    if args.out:
        with open(args.out, 'w', newline='') as out:
            writer = csv.DictWriter(out, fieldnames=COLUMNS)
            writer.writeheader()
            writer.writerows(rows)


if __name__ == '__main__':
    main()
