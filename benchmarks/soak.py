"""A soak: the default cell learning for a wall-clock while, a low-rate fuzz stream beside it.
Run: ./cell bench soak [--minutes 30] [--fuzz-period 2.0] [--objects A B ..] [--steps 8]
                       [--out DIR]
     ./cell bench soak --report DIR      (an earlier soak's growth table and plot)

The default cell (grasp_bringup.runner, one store) is presented the objects again and
again in turn (grasp_bringup.presentations, one learn_grasp goal each) until the time is
up. Beside it, a fuzz campaign's client sends one hypothesis-built input every
``--fuzz-period`` s to a service that leaves the world alone (as tests/test_fuzz_busy.py
picks them). Every 30 s it samples each node process (and its children): RSS and open
file descriptors from /proc, and the store's size on disk. At the end it prints per node
the first and last RSS and descriptors, the store's growth, the trials the goals counted
against those committed to the store, the goals that did not end as they should, and the
fuzz tally, and each node's RSS growth per hour after a 5-minute warm-up (a least-squares
line, in % of its RSS then). DIR/soak.csv holds the samples, DIR/soak.png draws them
(default DIR: /tmp/soak).
"""

import argparse
import contextlib
import csv
import os
import sys
import threading
import time
import types

import rclpy

from grasp_bringup import cell_description, fuzz_campaign, presentations, runner
from grasp_bringup.testing import ROOT, descendants
from grasp_common import node_main
from grasp_common.store import Store

CELL = os.path.join(ROOT, 'src', 'grasp_bringup', 'config', 'cell.yaml')
WORLD = ('/sim/', '/execute_grasp', '/move_hand_camera', '_controller/', '/kamon_learner/')
SAMPLE_PERIOD = 30.0  # s of wall time


def process_figures(pid):
    """``(RSS in MB, open descriptors)`` of a process and its descendants (0s once gone)."""
    rss, fds = 0.0, 0
    for p in [pid] + [child for child, _ in descendants(pid)]:
        with contextlib.suppress(OSError):
            with open(f'/proc/{p}/status') as status:
                for line in status:
                    if line.startswith('VmRSS:'):
                        rss += int(line.split()[1]) / 1024.0
            fds += len(os.listdir(f'/proc/{p}/fd'))
    return rss, fds


def store_size(path):
    return sum(os.path.getsize(path + s) for s in ('', '-wal') if os.path.exists(path + s))


def sample(cell, store, started, rows, stop):
    while True:
        now = time.monotonic() - started
        for child in cell.children:
            rss, fds = process_figures(child.process.pid)
            rows.append(dict(t_s=round(now, 1), node=child.name, rss_mb=round(rss, 1), fds=fds))
        rows.append(dict(t_s=round(now, 1), node='store', rss_mb=store_size(store) / 1e6, fds=0))
        if stop.wait(SAMPLE_PERIOD):
            return


def fuzz_stream(campaign, period, stop, errors):
    services = [
        (kind, name, type_name)
        for kind, name, type_name, _ in campaign.interfaces()
        if kind == 'service' and not any(part in name for part in WORLD)
    ]
    k = 0
    while not stop.is_set() and services:
        kind, name, type_name = services[k % len(services)]
        try:
            campaign.fuzz_one(kind, name, type_name, 1, seed=k)
        except Exception as error:  # the soak goes on; the error is counted
            errors.append(f'{name}: {type(error).__name__}: {error}'[:200])
        k += 1
        stop.wait(period)


def growth(samples, warm_up=300.0):
    """Per node: ``(first RSS MB, last RSS MB, growth in % of the first per hour)``, the
    growth a least-squares line through the samples after ``warm_up`` s (imports, first
    goals and caches come first)."""
    import numpy as np

    out = {}
    for name in sorted({r['node'] for r in samples} - {'store'}):
        mine = [r for r in samples if r['node'] == name and float(r['t_s']) >= warm_up]
        if len(mine) < 3:
            continue
        t = np.array([float(r['t_s']) for r in mine]) / 3600.0
        rss = np.array([float(r['rss_mb']) for r in mine])
        slope = float(np.polyfit(t, rss, 1)[0])
        out[name] = (rss[0], rss[-1], 100.0 * slope / rss[0])
    return out


def report(directory):
    """Print the growth per node of a soak's DIR/soak.csv and draw DIR/soak.png."""
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    with open(os.path.join(directory, 'soak.csv'), newline='') as f:
        samples = list(csv.DictReader(f))
    print(f'  {"node":22s} {"RSS MB after 5 min":>18s} {"last":>8s} {"growth %/h":>10s}')
    for name, (first, last, rate) in growth(samples).items():
        print(f'  {name:22s} {first:18.1f} {last:8.1f} {rate:10.1f}')
    fig, ax = plt.subplots(figsize=(9, 5))
    for name in sorted({r['node'] for r in samples} - {'store'}):
        mine = [r for r in samples if r['node'] == name]
        ax.plot(
            [float(r['t_s']) / 60 for r in mine], [float(r['rss_mb']) for r in mine], label=name
        )
    ax.set(xlabel='wall time (min)', ylabel='RSS (MB, the node and its children)')
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(directory, 'soak.png'), dpi=100)
    print(f'wrote {os.path.join(directory, "soak.png")}')


def main():
    parser = argparse.ArgumentParser(prog='./cell bench soak')
    parser.add_argument('--report', metavar='DIR', help="an earlier soak's figures; run nothing")
    parser.add_argument('--minutes', type=float, default=30.0)
    parser.add_argument('--fuzz-period', type=float, default=2.0)
    parser.add_argument('--objects', nargs='+', default=['ledge_3', 'ledge_5', 'l_shape'])
    parser.add_argument('--steps', type=int, default=8)
    parser.add_argument('--out', default='/tmp/soak')
    args = parser.parse_args()
    if args.report:
        report(args.report)
        return 0
    os.makedirs(args.out, exist_ok=True)
    store = os.path.join(args.out, 'cell.db')
    for suffix in ('', '-wal', '-shm'):
        with contextlib.suppress(FileNotFoundError):
            os.remove(store + suffix)
    rclpy.init()
    cell = runner.Cell(
        cell_description.load(CELL),
        env=dict(os.environ, CELL_STORE=store),
        output=open(os.path.join(args.out, 'cell.log'), 'wb'),  # noqa: SIM115 (the cell's life)
    )
    outcome = {}
    thread = threading.Thread(target=lambda: outcome.update(result=cell.run()), daemon=True)
    thread.start()
    campaign = fuzz_campaign.Campaign(cell)
    node = rclpy.create_node('soak')
    stop, samples, errors, goals = threading.Event(), [], [], []
    threads, died, elapsed = [], None, 0.0
    try:
        if not fuzz_campaign.prepare(campaign, {'/learn_grasp', '/orientation_learner/learn'}):
            print('soak: the cell did not come up', file=sys.stderr)
            return 1
        started = time.monotonic()
        threads = [
            threading.Thread(target=sample, args=(cell, store, started, samples, stop)),
            threading.Thread(target=fuzz_stream, args=(campaign, args.fuzz_period, stop, errors)),
        ]
        for t in threads:
            t.start()
        job = types.SimpleNamespace(
            steps=args.steps, strategy='', use_learned=False, timeout=120.0, final=False
        )

        def plan():  # one present() for the whole soak: its clients are made once
            k = 0
            while time.monotonic() - started < args.minutes * 60 and 'result' not in outcome:
                k += 1
                yield k, args.objects[(k - 1) % len(args.objects)]

        def log(line):
            print(f'  {time.monotonic() - started:7.0f} s: {line}', flush=True)

        try:
            for row in presentations.present(node, '', plan(), job, store, outcome, log):
                goals.append((row['object'], row['trials'], 'ok'))
        except (RuntimeError, presentations.CellStopped) as error:
            goals.append(('', 0, f'{type(error).__name__}: {error}'[:160]))
        elapsed = time.monotonic() - started
        died = outcome.get('result')  # before the stop below ends the cell
    finally:
        stop.set()
        for t in threads:
            t.join(60.0)
        node_main.destroy_node(node)
        campaign.close()
        cell.request_stop('soak over')
        thread.join(60.0)
        rclpy.try_shutdown()
    with open(os.path.join(args.out, 'soak.csv'), 'w', newline='') as out:
        writer = csv.DictWriter(out, fieldnames=['t_s', 'node', 'rss_mb', 'fds'])
        writer.writeheader()
        writer.writerows(samples)
    counted = sum(g[1] for g in goals)
    committed = len(Store(store).trials())
    print(f'\nsoak: {elapsed / 60:.1f} min, {len(goals)} goals, {counted} trials counted by them')
    print(f'  trials committed to the store: {committed}')
    bad = [g for g in goals if g[2] != 'ok']
    print(f'  goals that did not end with a result: {len(bad)} {bad[:3]}')
    tally = campaign.tally
    print(
        f'  fuzz inputs: {tally.total()} over {len(tally.rows)} services: rejected with a '
        f'reason {tally.total("rejected")}, without one {tally.total("unexplained")}, hangs '
        f'{tally.total("hang")}, crashes {tally.total("crash")}'
    )
    print(
        f'  fuzz findings: {len(campaign.findings)} {campaign.findings[:3]}; errors {errors[:3]}'
    )
    print(f'  a node died: {died}' if died else '  no node died')
    print(f'  {"node":22s} {"RSS MB first":>12s} {"last":>8s} {"fds first":>9s} {"last":>5s}')
    for name in sorted({r['node'] for r in samples}):
        mine = [r for r in samples if r['node'] == name]
        print(
            f'  {name:22s} {mine[0]["rss_mb"]:12.1f} {mine[-1]["rss_mb"]:8.1f} '
            f'{mine[0]["fds"]:9d} {mine[-1]["fds"]:5d}'
        )
    report(args.out)
    return 0 if committed == counted and not bad and not died else 1


if __name__ == '__main__':
    sys.exit(main())
