"""Trials per second of the whole learning loop: ./cell learn's cell (ten nodes), the
supervisor running Algorithm 1, every trial viewed, valued, learned and committed.
Run: ./cell bench learning_loop [--objects NAME ...] [--steps N]

Prints the job's own figure (trials over the wall time of the learn_grasp goals) and the
spread of the time between consecutive committed trials, read from the store.
"""

import argparse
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
            created = np.array(
                [r[0] for r in db.execute('SELECT created FROM trials ORDER BY id')]
            )
    gaps = np.diff(created)
    print(f'\nwhole learning loop: {len(created)} trials on {", ".join(args.objects)}')
    print(
        f'  between committed trials: median {np.median(gaps):.2f} s, p90 '
        f'{np.percentile(gaps, 90):.2f} s '
        f'({1 / np.median(gaps):.3f} trials/s)'
    )
    print(
        f'  including bring-up and shut-down of the cell: {total:.0f} s, '
        f'{len(created) / total:.3f} trials/s'
    )
    if args.print_span:
        print(f'  committed trials: {len(created)} from {created[0]:.3f} to {created[-1]:.3f}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
