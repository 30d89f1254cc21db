"""The trials of a learning session, one row each, from its store: what each grip did by
the cell's own valuation (stable, Theta_diff, D_diff, hold torque, both penalties) and
where it was made in the object's frame (the grasp yaw to the least-inertia axis, u, v).

Run: ./cell experiment trial_table --store var/learn/cell.db [--objects ledge_bolt ..]
[--out FILE.csv]. Prints a table; with --out also writes it as CSV.
"""

import argparse
import csv
import math
import sys

from grasp_common.store import Store

COLUMNS = (
    'object',
    'trial',
    'stable',
    'theta_diff_deg',
    'd_diff_mm',
    'hold_torque_mNm',
    'orientation_penalty',
    'position_penalty',
    'grasp_yaw_deg',
    'u_mm',
    'v_mm',
)


def rows(store, objects=None):
    """One dict per trial of ``objects`` (all when None), in the order they were made."""
    out = []
    for trial in store.trials():
        if objects and trial['object_name'] not in objects:
            continue
        grasp = trial.get('object_grasp') or {}
        out.append(
            dict(
                object=trial['object_name'],
                trial=trial['trial_id'].rsplit('-', 1)[-1],
                stable=bool(trial.get('stable')),
                theta_diff_deg=math.degrees(trial.get('theta_diff', 0.0)),
                d_diff_mm=1000 * trial.get('d_diff', 0.0),
                hold_torque_mNm=1000 * trial.get('hold_torque', 0.0),
                orientation_penalty=trial.get('orientation_penalty', 0.0),
                position_penalty=trial.get('position_penalty', 0.0),
                grasp_yaw_deg=math.degrees(grasp.get('yaw', math.nan)),
                u_mm=1000 * grasp.get('u', math.nan),
                v_mm=1000 * grasp.get('v', math.nan),
            )
        )
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--store', required=True, help='a store URL or SQLite file')
    parser.add_argument('--objects', nargs='+', help='only these objects')
    parser.add_argument('--out', help='also write the table to this CSV file')
    args = parser.parse_args(argv)
    table = rows(Store(args.store), args.objects)
    if not table:
        print(f'no trials in {args.store}' + (f' of {args.objects}' if args.objects else ''))
        return 1
    print(' '.join(f'{c:>10.10}' for c in COLUMNS))
    for row in table:
        print(
            ' '.join(
                f'{row[c]:>10.2f}' if isinstance(row[c], float) else f'{row[c]!s:>10.10}'
                for c in COLUMNS
            )
        )
    if args.out:
        with open(args.out, 'w', newline='') as f:
            writer = csv.DictWriter(f, COLUMNS)
            writer.writeheader()
            writer.writerows(table)
    return 0


if __name__ == '__main__':
    sys.exit(main())
