"""The default learning session's sequence in-process, over seeds: does the cell end with
an optimal grasp on every training object?

Per seed: a fresh store; ``--rounds`` rounds, each presenting every object of
``--objects`` once (in that order, as ``./cell learn`` does) at a random pose; one
Algorithm 1 goal of at most ``--steps`` trials per presentation, the similarity library
choosing the position learner (A/B/C). The same physics, images, vision, valuation and
learners as the node graph (``in_process_cell.InProcessCell``), without DDS, so a seed's run is
reproducible. Learner settings can be overridden to compare representations
(``--orientation-phi`` and ``--position-x``: intervals,order of the action dimension;
``--orientation-theta``: of the four contour angles;
``--orientation-actions``: how many rotations; ``--orientation-tolerance``: the local
criterion's bound; ``--orientation-ties``, ``--position-ties``: the greedy choice among
equal values; ``--set NAME=VALUE ..``: Algorithm 1's parameters, as ``./cell eval``'s).
``--trace OBJECT ..`` prints every trial of those objects: the cell's own valuation beside
the simulator's truth (how far each grip turned and moved the part).

Run: ./cell experiment learn_sequence [--seeds 1 2 3 4] [--jobs 2]
``--global-only``: Algorithm 1's final test is the global criterion alone (``optimal_needs_both:
false``; by default it needs both, as the cell's supervisor does).

Writes OUT/learn_sequence.csv (one row per presentation; default OUT: /tmp/learn_sequence).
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

from grasp_evaluation.evaluation import add_algorithm_argument, algorithm_settings
from grasp_evaluation.in_process_cell import InProcessCell, grasp_error
from grasp_learner.learner_core import DEFAULTS, ORIENTATION, POSITION, SARSA
from grasp_learner.supervisor_core import AlgorithmParameters

OBJECTS = ['ledge_3', 'ledge_5', 'ledge_bolt', 'l_shape']


def learner_configs(args):
    configs = {}
    for kind, option, dimension in (
        (ORIENTATION, args.orientation_phi, 5),
        (POSITION, args.position_x, 2),
    ):
        if option:
            intervals, order = (int(v) for v in option.split(','))
            dimensions = [list(d) for d in DEFAULTS[kind]['dimensions']]
            dimensions[dimension][2:4] = [intervals, order]
            configs[kind] = {'dimensions': dimensions}
    if args.orientation_theta:
        intervals, order = (int(v) for v in args.orientation_theta.split(','))
        dimensions = configs.get(ORIENTATION, {}).get('dimensions') or [
            list(d) for d in DEFAULTS[ORIENTATION]['dimensions']
        ]
        for theta in range(1, 5):
            dimensions[theta][2:4] = [intervals, order]
        configs.setdefault(ORIENTATION, {})['dimensions'] = dimensions
    if args.orientation_actions:
        rotations = np.linspace(-math.pi / 2, math.pi / 2, args.orientation_actions)
        configs.setdefault(ORIENTATION, {})['actions'] = [[float(a)] for a in rotations]
    for kind, ties in ((ORIENTATION, args.orientation_ties), (POSITION, args.position_ties)):
        if ties:
            configs.setdefault(kind, {})['sarsa'] = dict(SARSA, ties=ties)
    for kind, value in (
        (ORIENTATION, args.orientation_initial_q),
        (POSITION, args.position_initial_q),
    ):
        if value is not None:
            configs.setdefault(kind, {})['initial_q'] = value
    return configs


def algorithm_overrides(args):
    """Algorithm 1's settings given on the command line (the rest: its defaults)."""
    overrides = dict(args.algorithm)
    if args.global_only:
        overrides['optimal_needs_both'] = False
    if args.orientation_tolerance is not None:
        overrides['orientation_tolerance'] = args.orientation_tolerance
    return overrides


def add_sequence_arguments(parser):
    """The sequence's options: ``--seeds``, ``--objects``, ``--rounds``, ``--steps``."""
    parser.add_argument('--seeds', type=int, nargs='+', default=[1, 2, 3, 4])
    parser.add_argument('--objects', nargs='+', default=OBJECTS)
    parser.add_argument('--rounds', type=int, default=3, help='presentations of each object')
    parser.add_argument(
        '--steps', type=int, default=20, help="steps_max per presentation (./cell learn's)"
    )


def presented(cell, seed, args):
    """The sequence of ``seed``: ``args.rounds`` rounds over ``args.objects``, each object
    put on the table at a random pose drawn from the seed; yields ``(presentation, name)``
    once the object lies there."""
    rng = np.random.default_rng(seed)
    c = cell.sim.config
    for presentation in range(1, args.rounds + 1):
        for name in args.objects:
            pose = (
                float(rng.uniform(*c.spawn_x)),
                float(rng.uniform(*c.spawn_y)),
                float(rng.uniform(-math.pi, math.pi)),
            )
            cell.present(name, pose)
            yield presentation, name


def run(job):
    seed, args = job
    rows = []
    with tempfile.TemporaryDirectory(prefix='learn-sequence-') as directory:
        cell = InProcessCell(
            os.path.join(directory, 'cell.db'),
            seed=seed,
            learner_configs=learner_configs(args),
            algorithm=AlgorithmParameters(**algorithm_overrides(args)),
        )
        cell.grade_trials = bool(args.trace)  # the cell logs every trial with the truth
        try:
            for presentation, name in presented(cell, seed, args):
                before, started = cell.trials, time.monotonic()
                logged = len(cell.trial_log)
                row = dict(
                    seed=seed,
                    presentation=presentation,
                    object=name,
                    trials=0,
                    optimal=False,
                    both_criteria=False,
                    hold_torque_mNm=float('nan'),
                    grasp_to_centre_of_mass_mm=float('nan'),
                    case='',
                    vetoes=0,
                    message='',
                )
                try:
                    out = cell.learn_grasp(name, steps_max=args.steps, similarity=True)
                    to_area, to_mass = grasp_error(cell, out)
                    row.update(
                        optimal=out.success,
                        both_criteria=out.optimal,
                        vetoes=out.vetoes,
                        hold_torque_mNm=1000 * out.hold_torque,
                        grasp_to_centre_of_mass_mm=1000 * to_mass,
                        case='ABC'[out.match.decision] if out.match and out.match.found else 'C',
                    )
                except RuntimeError as error:  # vision or a camera move failed
                    row['message'] = str(error)
                row['trials'] = cell.trials - before
                rows.append(row)
                moved = '' if row['both_criteria'] or not row['optimal'] else '(the object moved) '
                print(
                    f'  seed {seed} {name:11s} #{presentation}: '
                    f'{"optimal" if row["optimal"] else "missed ":7s} '
                    f'{moved}in {row["trials"]:2d} trials '
                    f'({time.monotonic() - started:.0f} s) '
                    f'{row["message"]}',
                    flush=True,
                )
                if name in args.trace:
                    print(trace(seed, name, presentation, cell.trial_log[logged:]), flush=True)
        finally:
            cell.close()
    return rows


def trace(seed, name, presentation, trials):
    """One line per trial of a presentation: what the cell's own valuation said (stable,
    locally optimal, the signed hold torque in the position learner's frame, the hang) and
    what the simulator knows (held, how far the grip turned and moved the part)."""
    lines = [f'  trace seed {seed} {name} #{presentation}:']
    for t in trials:
        lines.append(
            f'    {t["kind"]:11s} stable {int(t["stable"])} local {int(t["local"])} '
            f'T {1000 * t["torque"]:7.2f} mN m  hang {1000 * t["hang"]:5.1f} mm | truth: '
            f'held {int(t["held_truth"])} turned {t["turned_truth_deg"]:5.1f} deg '
            f'moved {t["moved_truth_mm"]:5.1f} mm'
        )
    return '\n'.join(lines)


def main():
    parser = argparse.ArgumentParser(prog='./cell experiment learn_sequence')
    add_sequence_arguments(parser)
    parser.add_argument(
        '--orientation-phi', default='', help="intervals,order of phi (default: the learner's)"
    )
    parser.add_argument(
        '--orientation-theta',
        default='',
        help="intervals,order of Theta1..4 (default: the learner's)",
    )
    parser.add_argument(
        '--position-x', default='', help="intervals,order of x (default: the learner's)"
    )
    parser.add_argument(
        '--orientation-actions',
        type=int,
        default=0,
        help="the orientation learner's rotations: this many, evenly over +-90 deg "
        "(default: the learner's 7)",
    )
    parser.add_argument(
        '--orientation-initial-q', type=float, default=None, help="a new orientation learner's Q"
    )
    parser.add_argument(
        '--position-initial-q', type=float, default=None, help="a new position learner's Q"
    )
    parser.add_argument(
        '--orientation-ties',
        choices=('random', 'least'),
        default=None,
        help="the orientation learner's greedy choice among equally valued rotations "
        "(default: the learner's, random)",
    )
    parser.add_argument(
        '--position-ties',
        choices=('random', 'least'),
        default=None,
        help="the position learner's greedy choice among equally valued moves "
        "(default: the learner's, random)",
    )
    add_algorithm_argument(parser)
    parser.add_argument(
        '--orientation-tolerance',
        type=float,
        default=None,
        help='locally optimal: an orientation penalty above minus this (default: 0.3)',
    )
    parser.add_argument(
        '--global-only',
        action='store_true',
        help='the final test is the global criterion alone (optimal_needs_both: false)',
    )
    parser.add_argument(
        '--trace',
        nargs='+',
        default=[],
        metavar='OBJECT',
        help="print every trial of these objects' presentations: the cell's own valuation "
        "beside the simulator's truth",
    )
    parser.add_argument('--jobs', type=int, default=2)
    parser.add_argument('--out', default='/tmp/learn_sequence')
    args = parser.parse_args()
    try:
        args.algorithm = algorithm_settings(args.algorithm)
    except ValueError as error:
        parser.error(str(error))
    print(
        f'learn sequence {args.objects} x {args.rounds}, at most {args.steps} steps, seeds '
        f'{args.seeds}, '
        f'learner overrides {learner_configs(args) or "none"}, algorithm overrides '
        f'{algorithm_overrides(args) or "none"}',
        flush=True,
    )
    with multiprocessing.get_context('spawn').Pool(args.jobs) as pool:
        results = pool.map(run, [(seed, args) for seed in args.seeds], chunksize=1)
    rows = [row for seed_rows in results for row in seed_rows]
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, 'learn_sequence.csv'), 'w', newline='') as out:
        writer = csv.DictWriter(out, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print(f'\n{"seed":>4s} {"trials":>6s} {"missed":>6s}  last round all optimal')
    for seed_rows in results:
        last = [r for r in seed_rows if r['presentation'] == args.rounds]
        print(
            f'{seed_rows[0]["seed"]:4d} {sum(r["trials"] for r in seed_rows):6d} '
            f'{sum(not r["optimal"] for r in seed_rows):6d}  {all(r["optimal"] for r in last)}'
            + ''.join(
                f'  ({r["object"]} #{r["presentation"]} missed)'
                for r in seed_rows
                if not r['optimal']
            )
        )
    missed = sum(not r['optimal'] for r in rows)
    moved = sum(r['optimal'] and not r['both_criteria'] for r in rows)
    print(
        f'all: {sum(r["trials"] for r in rows)} trials, {missed} of {len(rows)} presentations '
        'missed '
        f'({moved} more ended on a grip that moved the object), '
        f'last round all optimal in '
        f'{sum(all(r["optimal"] for r in s if r["presentation"] == args.rounds) for s in results)}'
        f' of {len(results)} seeds'
    )
    print(f'wrote {args.out}/learn_sequence.csv')
    return 0


if __name__ == '__main__':
    sys.exit(main())
