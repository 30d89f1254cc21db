"""SIGKILL each node of the cell at a random moment of a learning session; lose nothing.
Run: ./cell bench kill_campaign [--rounds 1] [--seed 0] [--nodes NAME ...] [--out DIR]
                                [--cells N] [--postgres]

One store for the whole campaign. For every node of the default cell (or --nodes), every
round: `./cell learn --keep-store` on two objects; once the session has committed its
first trial, wait a random 0-6 s (seeded), read the store (the trials and every learner's
steps and weights), SIGKILL the node, and when the job has ended read the store again:
every trial read before must still be there unchanged, no learner may have gone back
(fewer steps, or the same steps with other weights), and SQLite's integrity check must
pass. Then a short session on the same store must run to the end (exit 0), add trials,
and start every learner from where the killed session left it. Prints one line per kill
and the totals; with --out writes them to DIR/README-table.md.

``--cells N``: the sessions run in a fleet of N cells (``./cell learn --cells N``: the
objects learned at once in different cells, one set of knowledge nodes; a node of the
cells is killed in cell_0). ``--postgres``: the store is a PostgreSQL server the campaign
starts itself (grasp_common.postgres_server); it has no integrity check like SQLite's.
"""

import argparse
import contextlib
import os
import random
import signal
import sqlite3
import sys
import tempfile
import time

import numpy as np

from grasp_bringup import cell_description
from grasp_bringup.testing import ROOT, cell_learn, descendants
from grasp_common.postgres_server import TemporaryPostgres
from grasp_common.store import POSTGRES_SCHEMES

DESCRIPTION = os.path.join(ROOT, 'src', 'grasp_bringup', 'config', 'cell.yaml')


def learn(out, objects, presentations, steps, store, cells):
    return cell_learn(
        out,
        '--keep-store',
        '--objects',
        *objects,
        *('--presentations', str(presentations), '--steps', str(steps)),
        *('--store', store, '--cells', str(cells)),
    )


def _connect(location):
    """A read connection to the store and the errors that mean its schema is not there yet."""
    if location.startswith(POSTGRES_SCHEMES):
        import psycopg

        return psycopg.connect(location, autocommit=True), (psycopg.errors.UndefinedTable,)
    db = sqlite3.connect(f'file:{location}?mode=ro', uri=True, timeout=10.0)
    return db, (sqlite3.OperationalError,)


def snapshot(location):
    """(trials [(id, record)], {learner: (steps, weights bytes)}) of the store."""
    if not location.startswith(POSTGRES_SCHEMES) and not os.path.exists(location):
        return [], {}
    db, not_yet = _connect(location)
    try:
        trials = [
            tuple(row) for row in db.execute('SELECT id, trial_id, record FROM trials ORDER BY id')
        ]
        learners = {
            name: (steps, bytes(weights))
            for name, steps, weights in db.execute(
                'SELECT learner_id, steps, weights FROM learners'
            )
        }
    except not_yet:  # the schema is not written yet
        return [], {}
    finally:
        db.close()
    return trials, learners


def went_back(before, after):
    """Learners whose committed state was lost: fewer steps, or other weights at the same."""
    lost = []
    for name, (steps, weights) in before.items():
        if name not in after:
            lost.append(f'{name} missing')
            continue
        now_steps, now_weights = after[name]
        if now_steps < steps or (now_steps == steps and now_weights != weights):
            lost.append(f'{name} {steps} -> {now_steps} steps')
        if not np.all(np.isfinite(np.frombuffer(now_weights, '<f8'))):
            lost.append(f'{name} non-finite weights')
    return lost


def integrity(path):
    if path.startswith(POSTGRES_SCHEMES):
        return '-'
    db = sqlite3.connect(path, timeout=10.0)
    try:
        return db.execute('PRAGMA integrity_check').fetchone()[0]
    finally:
        db.close()


def wait_for_trials(path, count, job, timeout=240.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and job.poll() is None:
        if len(snapshot(path)[0]) >= count:
            return True
        time.sleep(0.2)
    return False


def kill_one(node, executable, out, store, rng, args):
    """One kill; returns a dict of what was measured."""
    row = {'node': node, 'killed': False, 'lost_trials': 0, 'went_back': [], 'resumed': False}
    start = len(snapshot(store)[0])
    job = learn(out, args.objects, 3, args.steps, store, args.cells)
    try:
        if not wait_for_trials(store, start + 1, job):
            row['error'] = 'no trial committed: ' + job.communicate(timeout=60)[0][-400:]
            return row
        time.sleep(rng.uniform(0.0, 6.0))
        pids = [
            pid
            for pid, command in descendants(job.pid)
            if executable in command
            and ('__ns:=/cell_' not in command or '__ns:=/cell_0' in command)
        ]
        before = snapshot(store)
        if not pids:
            row['error'] = 'the session ended before the kill'
            return row
        os.kill(pids[0], signal.SIGKILL)
        row['killed'], row['at_trial'] = True, len(before[0]) - start
        output, _ = job.communicate(timeout=120)
        row['exit'] = job.returncode
    finally:
        if job.poll() is None:
            os.killpg(job.pid, signal.SIGKILL)
            job.wait()
    after = snapshot(store)
    kept = {t[0]: t for t in after[0]}
    row['lost_trials'] = sum(kept.get(t[0]) != t for t in before[0])
    row['went_back'] = went_back(before[1], after[1])
    row['integrity'] = integrity(store)
    # the session goes on: a short one on the same store ends normally and adds trials
    again = learn(out, args.objects[:1], 1, 2, store, args.cells)
    output, _ = again.communicate(timeout=600)
    resumed = snapshot(store)
    row['resumed'] = again.returncode == 0 and len(resumed[0]) > len(after[0])
    row['went_back'] += went_back(after[1], resumed[1])
    row['lost_trials'] += sum({t[0]: t for t in resumed[0]}.get(t[0]) != t for t in after[0])
    if not row['resumed']:
        row['error'] = f'the session after the kill ended {again.returncode}: {output[-400:]}'
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--rounds', type=int, default=1)
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--nodes', nargs='+', help='node names (default: every node)')
    parser.add_argument('--objects', nargs='+', default=['ledge_3', 'l_shape'])
    parser.add_argument('--steps', type=int, default=6, help='steps_max per presentation')
    parser.add_argument('--out', help='directory for README-table.md')
    parser.add_argument('--cells', type=int, default=1, help='learn in a fleet of N cells')
    parser.add_argument('--postgres', action='store_true', help='the store on PostgreSQL')
    args = parser.parse_args()
    rng = random.Random(args.seed)
    specs = cell_description.load(DESCRIPTION).nodes
    nodes = [(s.name, f'lib/{s.package}/{s.executable}') for s in specs]
    if args.nodes:
        unknown = set(args.nodes) - {n for n, _ in nodes}
        if unknown:
            sys.exit(f'unknown nodes: {", ".join(sorted(unknown))}')
        nodes = [(n, e) for n, e in nodes if n in args.nodes]
    rows, started = [], time.monotonic()
    with tempfile.TemporaryDirectory() as out, contextlib.ExitStack() as stack:
        store = os.path.join(out, 'cell.db')
        if args.postgres:
            server = TemporaryPostgres().start()
            stack.callback(server.stop)
            store = server.create_database('kill_campaign')
        for round_ in range(args.rounds):
            for node, executable in nodes:
                row = kill_one(node, executable, out, store, rng, args)
                row['round'] = round_
                rows.append(row)
                print(
                    f'{node:20s} killed {row["killed"]} after {row.get("at_trial", "-")} trials'
                    f' of the session, exit {row.get("exit", "-")}, trials lost '
                    f'{row["lost_trials"]}, learners gone back {len(row["went_back"])}, '
                    f'integrity {row.get("integrity", "-")}, resumed {row["resumed"]}'
                    + (f' ({row["error"]})' if row.get('error') else ''),
                    flush=True,
                )
        trials = len(snapshot(store)[0])
    kills = sum(r['killed'] for r in rows)
    lost = sum(r['lost_trials'] for r in rows)
    back = sum(len(r['went_back']) for r in rows)
    resumed = sum(r['resumed'] for r in rows)
    summary = (
        f'kills {kills} of {len(rows)} attempts, trials lost {lost}, learners gone back {back}, '
        f'sessions resumed {resumed} of {len(rows)}; {trials} trials in the store at the end; '
        f'wall time {time.monotonic() - started:.0f} s'
    )
    print(summary)
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        with open(os.path.join(args.out, 'README-table.md'), 'w') as handle:
            handle.write('| node | round | killed after trials | exit | trials lost |')
            handle.write(
                ' learners gone back | integrity | resumed |\n|---|---|---|---|---|---|---|---|\n'
            )
            for r in rows:
                handle.write(
                    f'| {r["node"]} | {r["round"]} | {r.get("at_trial", "-")} | '
                    f'{r.get("exit", "-")} | {r["lost_trials"]} | {len(r["went_back"])} | '
                    f'{r.get("integrity", "-")} | {r["resumed"]} |\n'
                )
            handle.write(f'\n{summary}\n')
    return 0 if kills == len(rows) and lost == back == 0 and resumed == len(rows) else 1


if __name__ == '__main__':
    sys.exit(main())
