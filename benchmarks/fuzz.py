"""A fuzz campaign on the whole default cell: every topic, service and action it offers.
Run: ./cell bench fuzz [--examples 100] [--action-examples 12] [--seeds 0 1] [--out DIR]

Starts the default cell (src/grasp_bringup/config/cell.yaml) on a store of its own, once
per seed, and feeds every interface the graph shows `--examples` inputs built by
hypothesis from its type (grasp_bringup.fuzz_campaign; tests/test_fuzz.py runs the same,
shorter). Prints, and with --out writes to DIR/README-table.md, per interface: inputs
tried, answered, rejected with a reason, refused without one, crashes, hangs; then the
non-finite values found in the store and the wall time.
"""

import argparse
import os
import sys
import tempfile
import threading
import time

import rclpy

from grasp_bringup import cell_description, fuzz, fuzz_campaign, runner

ROOT = os.environ.get('CELL_ROOT', os.getcwd())
CELL = os.path.join(ROOT, 'src', 'grasp_bringup', 'config', 'cell.yaml')
EXPECTED = {'/sim/spawn_object', '/execute_grasp', '/learn_grasp', '/joint_states', '/clock'}


def one_seed(seed, args, tally, log):
    with tempfile.TemporaryDirectory() as tmp:
        store = os.path.join(tmp, 'cell.db')
        cell = runner.Cell(
            cell_description.load(CELL), env=dict(os.environ, CELL_STORE=store), output=log
        )
        outcome = {}
        thread = threading.Thread(target=lambda: outcome.update(result=cell.run()), daemon=True)
        thread.start()
        campaign = fuzz_campaign.Campaign(cell)
        campaign.tally = tally
        try:
            if not fuzz_campaign.prepare(campaign, EXPECTED):
                sys.exit('the cell did not come up')
            campaign.run(args.examples, action_examples=args.action_examples, seed=seed)
            dead = campaign.dead()
        finally:
            campaign.close()
            cell.request_stop('fuzz over')
            thread.join(60.0)
        return dead, campaign.findings, fuzz_campaign.check_store(store)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--examples', type=int, default=100)
    parser.add_argument('--action-examples', type=int, default=12)
    parser.add_argument('--seeds', type=int, nargs='+', default=[0, 1])
    parser.add_argument('--out', help='directory for README-table.md')
    args = parser.parse_args()
    tally = fuzz.Tally()
    start = time.monotonic()
    rclpy.init()
    lines = []
    if args.out:
        os.makedirs(args.out, exist_ok=True)
    log_path = os.path.join(tempfile.gettempdir(), 'fuzz_cell.log')  # ~0.4 MB of rejections
    with open(log_path, 'wb') as log:
        for seed in args.seeds:
            dead, findings, store_problems = one_seed(seed, args, tally, log)
            lines.append(
                f'seed {seed}: nodes dead {dead or "none"}, findings {len(findings)}, '
                f'non-finite values in the store {len(store_problems)}'
            )
            lines += [f'  {f}' for f in findings] + [f'  {p}' for p in store_problems]
    rclpy.try_shutdown()
    lines.append(f'wall time {time.monotonic() - start:.0f} s; cell log: {log_path}')
    text = tally.markdown() + '\n\n' + '\n'.join(lines) + '\n'
    print(text)
    if args.out:
        with open(os.path.join(args.out, 'README-table.md'), 'w') as out:
            out.write(text)
    return 0 if tally.total('crash') + tally.total('hang') == 0 else 1


if __name__ == '__main__':
    sys.exit(main())
