"""N cells on one machine, side by side: total committed trials per second.
Run: ./cell bench side_by_side [--cells 1 2] [--objects NAME ...] [--steps N]

Each cell is the learn job's whole cell (``learning_loop``) on a ROS domain of its own
(leased, as the tests do), all in this private network namespace; for each N they start
together. Prints, per N, every cell's rate between committed trials (median gap, from its
store) and the total: all cells' committed trials over the span from the first to the last
committed trial of the run, and its ratio to N = 1.
"""

import argparse
import contextlib
import os
import re
import subprocess
import sys

from grasp_bringup import isolation

HERE = os.path.dirname(os.path.abspath(__file__))
SPAN = re.compile(r'committed trials: (\d+) from ([\d.]+) to ([\d.]+)')


def run(cells, args):
    with contextlib.ExitStack() as stack:
        leases = [stack.enter_context(isolation.DomainLease()) for _ in range(cells)]
        children = []
        for lease in leases:
            env = dict(os.environ, ROS_DOMAIN_ID=str(lease.domain_id))
            argv = [
                sys.executable,
                os.path.join(HERE, 'learning_loop.py'),
                '--objects',
                *args.objects,
                '--steps',
                str(args.steps),
                '--print-span',
            ]
            children.append(
                subprocess.Popen(
                    argv, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True
                )
            )
        spans = []
        for child in children:
            out, _ = child.communicate()
            found = SPAN.search(out)
            if child.returncode != 0 or not found:
                print(f'side_by_side: a cell failed ({child.returncode})', file=sys.stderr)
                return None
            spans.append((int(found.group(1)), float(found.group(2)), float(found.group(3))))
    trials = sum(s[0] for s in spans)
    span = max(s[2] for s in spans) - min(s[1] for s in spans)
    return trials, span, spans


def main():
    parser = argparse.ArgumentParser(prog='./cell bench side_by_side')
    parser.add_argument('--cells', type=int, nargs='+', default=[1, 2])
    parser.add_argument('--objects', nargs='+', default=['ledge_5', 'l_shape'])
    parser.add_argument('--steps', type=int, default=8)
    args = parser.parse_args()
    base = None
    print(
        f'cells side by side on {os.cpu_count()} cores, each the learn job on '
        f'{", ".join(args.objects)}:'
    )
    for cells in args.cells:
        result = run(cells, args)
        if result is None:
            return 1
        trials, span, spans = result
        rate = trials / span
        if cells == 1:
            base = rate
        each = ', '.join(f'{n / (t1 - t0):.3f}' for n, t0, t1 in spans)
        ratio = f', {rate / base:.2f} x one cell' if base else ''
        print(
            f'  N = {cells}: {trials} trials in {span:.0f} s: {rate:.3f} trials/s in all{ratio} '
            f'(each cell: {each} trials/s)'
        )
    return 0


if __name__ == '__main__':
    sys.exit(main())
