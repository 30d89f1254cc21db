"""Transfer across the cells of a fleet: does an object learned in cell 0 take cell 1 fewer
trials to the optimal grasp than it takes a fresh cell (issue 18)?

Per object and seed: a fleet of two cells around one set of knowledge nodes (the node
graph, as ``./cell learn --cells 2`` runs it) on a fresh store. cell_0 is a fresh cell: it
learns the object from nothing (one Algorithm 1 goal of at most ``--steps`` trials). Then
cell_1 is given the same object at another pose and learns it with what cell_0 left in the
shared knowledge (its learned grasp, its position learner through the similarity library,
the orientation learner). The two poses are drawn from the seed in the simulator's spawn
box; the learners' exploration is seeded by the seed too. A presentation that ends
without the optimal grasp counts its trials (at most ``--steps``) and is marked.

Run: ./cell experiment fleet_transfer [--objects ledge_5 l_shape] [--seeds 1 2 3 4 5]
Writes OUT/fleet_transfer.csv (one row per presentation; default OUT: /tmp/fleet_transfer).
"""

import argparse
import csv
import dataclasses
import math
import os
import sys

import numpy as np
import rclpy
import yaml
from ament_index_python.packages import get_package_share_directory

from grasp_bringup import cell_description, fleet, learn_job
from grasp_common import node_main
from grasp_sim.cell_sim import SimConfig

SEEDED = ('orientation_learner', 'position_learner')


def poses(seed, count=2):
    """``count`` poses ``(x, y, yaw)`` in the simulator's spawn box, from ``seed``."""
    rng = np.random.default_rng(seed)
    box = SimConfig()
    return [
        (rng.uniform(*box.spawn_x), rng.uniform(*box.spawn_y), rng.uniform(-math.pi, math.pi))
        for _ in range(count)
    ]


def fleet_description(seed, out):
    """The default cell as a 2-cell fleet, its learners' exploration seeded by ``seed``."""
    seeds = os.path.join(out, f'seed_{seed}.yaml')
    with open(seeds, 'w') as stream:
        yaml.safe_dump({'/**': {'ros__parameters': {'seed': int(seed)}}}, stream)
    share = get_package_share_directory('grasp_bringup')
    cell = cell_description.load(os.path.join(share, 'config', 'cell.yaml'))
    description = fleet.expand(cell, 2)
    description.nodes = [
        dataclasses.replace(n, parameters=[*n.parameters, seeds]) if n.name in SEEDED else n
        for n in description.nodes
    ]
    return description


def run(name, seed, args):
    """One fleet session: cell_0 learns ``name`` fresh, then cell_1 with cell_0's knowledge."""
    out = os.path.join(args.out, f'{name}_seed{seed}')
    os.makedirs(out, exist_ok=True)
    store = os.path.join(out, 'cell.db')
    for suffix in ('', '-wal', '-shm'):
        if os.path.exists(store + suffix):
            os.remove(store + suffix)
    os.environ['CELL_STORE'] = store
    cell, outcome, thread = learn_job.start(
        fleet_description(seed, out), os.path.join(out, 'cell.log')
    )
    rclpy.init()
    node = rclpy.create_node('fleet_transfer')
    job = argparse.Namespace(
        steps=args.steps, strategy='', use_learned=False, timeout=args.timeout
    )
    rows = []
    try:
        status = learn_job.wait_for_cells(node, args.timeout, 2)
        if status is None or status.missing:
            raise RuntimeError(f'the fleet did not come up (logs: {out}/cell.log)')
        first, second = poses(seed)
        for namespace, pose, condition in (
            ('/cell_0', first, 'fresh'),
            ('/cell_1', second, 'after cell_0'),
        ):
            (row,) = learn_job.present(
                node, namespace, [(1, name, pose)], job, store, outcome, log=lambda _: None
            )
            row.update(seed=seed, condition=condition, pose=' '.join(f'{v:.3f}' for v in pose))
            rows.append(row)
            print(
                f'{name} seed {seed} {namespace} ({condition}): {row["trials"]} trials, '
                f'{"optimal" if row["success"] else "not optimal"}, {row["similarity"]}',
                flush=True,
            )
    finally:
        node_main.destroy_node(node)
        rclpy.try_shutdown()
        cell.request_stop('fleet_transfer finished')
        thread.join()
    return rows


def main(argv):
    parser = argparse.ArgumentParser(prog='./cell experiment fleet_transfer')
    parser.add_argument('--objects', nargs='+', default=['ledge_5', 'l_shape'])
    parser.add_argument('--seeds', nargs='+', type=int, default=[1, 2, 3, 4, 5])
    parser.add_argument(
        '--steps', type=int, default=20, help="steps_max per presentation (./cell learn's)"
    )
    parser.add_argument(
        '--timeout',
        type=float,
        default=120.0,
        help="s (wall) to wait for the fleet (./cell learn's)",
    )
    parser.add_argument('--out', default='/tmp/fleet_transfer')
    args = parser.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    rows = [row for name in args.objects for seed in args.seeds for row in run(name, seed, args)]
    fields = [
        'object',
        'seed',
        'condition',
        'cell',
        'pose',
        'trials',
        'best_trial',
        'success',
        'known',
        'similarity',
        'position_learner',
        'hold_torque_mNm',
        'grasp_to_centre_of_mass_mm',
        'wall_s',
    ]
    with open(os.path.join(args.out, 'fleet_transfer.csv'), 'w', newline='') as stream:
        writer = csv.DictWriter(stream, fieldnames=fields, extrasaction='ignore')
        writer.writeheader()
        writer.writerows(rows)
    print(f'\n{"object":10s} {"condition":13s} {"trials mean":>11s} {"optimal":>8s}  per seed')
    for name in args.objects:
        for condition in ('fresh', 'after cell_0'):
            mine = [r for r in rows if r['object'] == name and r['condition'] == condition]
            trials = [r['trials'] for r in mine]
            optimal = sum(bool(r['success']) for r in mine)
            marks = ' '.join(f'{r["trials"]}{"" if r["success"] else "*"}' for r in mine)
            print(
                f'{name:10s} {condition:13s} {np.mean(trials):11.1f} '
                f'{optimal:4d}/{len(mine):<3d}  {marks}'
            )
    print('(* : no optimal grasp within --steps trials)')
    print(f'wrote {args.out}/fleet_transfer.csv')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
