"""Trials per second of the whole learning loop: ./cell learn's cell (ten nodes), the
supervisor running Algorithm 1, every trial viewed, valued, learned and committed.
Run: ./cell bench learning_loop [--objects NAME ...] [--steps N]

Prints the job's own figure (trials over the wall time of the learn_grasp goals) and the
spread of the time between consecutive committed trials, read from the store, and the
sim time between their starts (what the simulator had to step through for each).
"""

import argparse
import json
import sqlite3
import sys
import tempfile
import time

import numpy as np

from grasp_bringup import learn_job


def main():
    parser = argparse.ArgumentParser(prog='./cell bench learning_loop')
    parser.add_argument('--objects', nargs='+', default=['ledge_5', 'l_shape'])
    parser.add_argument('--steps', type=int, default=8)
    parser.add_argument('--cell', default='', help="cell description (default: the learn job's)")
    parser.add_argument(
        '--print-span', action='store_true', help='also print the first and last commit times'
    )
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix='learning-loop-') as out:
        started = time.monotonic()
        cell = ['--cell', args.cell] if args.cell else []
        code = learn_job.main(
            ['--objects', *args.objects, '--steps', str(args.steps), '--out', out, *cell]
        )
        total = time.monotonic() - started
        if code != 0:
            print(f'learning_loop: the learn job failed with {code}', file=sys.stderr)
            return code
        with sqlite3.connect(f'{out}/cell.db') as db:
            rows = db.execute('SELECT created, record FROM trials ORDER BY id').fetchall()
    created = np.array([r[0] for r in rows])
    # sim time: each trial's stamps (its first phase, its valuation), from the record
    stamps = [json.loads(r[1]).get('stamps') or {} for r in rows]
    starts = np.array([s.get('start') or np.nan for s in stamps], float)
    spans = np.array([(s.get('end') or np.nan) - (s.get('start') or np.nan) for s in stamps])
    gaps = np.diff(created)
    print(f'\nwhole learning loop: {len(created)} trials on {", ".join(args.objects)}')
    print(
        f'  between committed trials: median {np.median(gaps):.2f} s, p90 '
        f'{np.percentile(gaps, 90):.2f} s '
        f'({1 / np.median(gaps):.3f} trials/s)'
    )
    print(
        f'  sim time between the starts of consecutive trials: median '
        f"{np.nanmedian(np.diff(starts)):.1f} s; from a grasp's start to its valuation: "
        f'median {np.nanmedian(spans):.1f} s'
    )
    print(
        f'  including bring-up and shut-down of the cell: {total:.0f} s, '
        f'{len(created) / total:.3f} trials/s'
    )
    # where a trial's sim time goes: each phase to the next, the last to the next trial
    durations = {}
    for k, s in enumerate(stamps):
        phases = sorted((s.get('phases') or {}).items(), key=lambda item: item[1])
        if k + 1 < len(stamps) and phases and not np.isnan(starts[k + 1]):
            phases.append(('next trial', starts[k + 1]))
        for (name, t), (_, following) in zip(phases, phases[1:], strict=False):
            durations.setdefault(name, []).append(following - t)
    if durations:
        print('  sim time of each phase to the next (medians, s; done: to the next trial):')
        print(
            '    '
            + ', '.join(
                f'{name} {np.median(d):.2f}' for name, d in durations.items() if name != 'idle'
            )
        )
    if args.print_span:
        print(f'  committed trials: {len(created)} from {created[0]:.3f} to {created[-1]:.3f}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
