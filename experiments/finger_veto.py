"""Does the hand camera's finger check (``fingers_clear``) tell which grasps come down on
the part? The learning sequence in-process with the veto off, so that every grasp the
learners choose is executed; before each trial the check is made on the observation
the trial starts from, and after it the trial is judged by what happened: stopped on the
descent (a finger on the part), held well (side-camera grade >= 80 and truly held:
ground truth, read here only), or held poorly.

Per seed: a fresh store; ``--rounds`` rounds over ``--objects`` at random poses (the
learn sequence's, ``experiments/learn_sequence.py``), at most ``--steps`` trials each.

Run: ./cell experiment finger_veto [--seeds 1 2 3 4] [--objects ...] [--jobs 2]

Writes OUT/finger_veto.csv (one row per trial; default OUT: /tmp/finger_veto) and prints,
per object, how many trials of each outcome the check called blocked.
"""

import argparse
import collections
import csv
import multiprocessing
import os
import tempfile

from learn_sequence import add_sequence_arguments, presented

from grasp_evaluation.in_process_cell import InProcessCell
from grasp_learner.supervisor_core import AlgorithmParameters

GOOD_GRADE = 80.0


def outcome(entry):
    if entry['aborted']:
        return 'stopped'
    return 'held well' if entry['grade'] >= GOOD_GRADE and entry['held_truth'] else 'held poorly'


def run(job):
    seed, args = job
    rows = []
    with tempfile.TemporaryDirectory(prefix='finger-veto-') as directory:
        cell = InProcessCell(
            os.path.join(directory, 'cell.db'),
            seed=seed,
            algorithm=AlgorithmParameters(veto_landing=False),
        )
        cell.grade_trials = True
        checks = []
        trial = cell.trial

        def checked_trial(grasp, obs, *rest):
            checks.append(cell.features(grasp, obs).fingers_clear)
            return trial(grasp, obs, *rest)

        cell.trial = checked_trial
        try:
            for presentation, name in presented(cell, seed, args):
                cell.trial_log.clear()
                checks.clear()
                try:
                    cell.learn_grasp(name, steps_max=args.steps, similarity=True)
                except RuntimeError as error:  # vision or a camera move failed
                    print(f'  seed {seed} {name} #{presentation}: {error}', flush=True)
                for entry, clear in zip(cell.trial_log, checks, strict=False):
                    rows.append(
                        dict(
                            seed=seed,
                            presentation=presentation,
                            object=name,
                            kind=entry['kind'],
                            fingers_clear=clear,
                            outcome=outcome(entry),
                            grade=entry['grade'],
                            aborted=entry['aborted'],
                        )
                    )
                print(
                    f'  seed {seed} {name:11s} #{presentation}: {len(cell.trial_log)} trials',
                    flush=True,
                )
        finally:
            cell.close()
    return rows


def main():
    parser = argparse.ArgumentParser(prog='./cell experiment finger_veto')
    add_sequence_arguments(parser)
    parser.add_argument('--jobs', type=int, default=2)
    parser.add_argument('--out', default='/tmp/finger_veto')
    args = parser.parse_args()
    with multiprocessing.get_context('spawn').Pool(args.jobs) as pool:
        results = pool.map(run, [(seed, args) for seed in args.seeds], chunksize=1)
    rows = [row for seed_rows in results for row in seed_rows]
    if not rows:
        print('no trials')
        return 1
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, 'finger_veto.csv'), 'w', newline='') as out:
        writer = csv.DictWriter(out, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    outcomes = ('stopped', 'held poorly', 'held well')
    print('\nper object: trials of each outcome, and how many of them the check called blocked')
    print(f'{"object":12s}' + ''.join(f'{o:>22s}' for o in outcomes))
    for name in [*args.objects, 'all']:
        counts = collections.Counter(
            (r['outcome'], not r['fingers_clear'])
            for r in rows
            if name == 'all' or r['object'] == name
        )
        print(
            f'{name:12s}'
            + ''.join(
                f'{counts[(o, True)]:>10d} blocked of {counts[(o, True)] + counts[(o, False)]:3d}'
                for o in outcomes
            )
        )
    print(f'wrote {args.out}/finger_veto.csv')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
