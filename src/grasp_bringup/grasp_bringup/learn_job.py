"""The cell's main job, behind ``./cell learn``: bring the cell up, present the training
objects one after the other at random poses, let the supervisor learn a grasp for each
(learn_grasp action), show progress, and report. With ``--cells N``, a fleet
(grasp_bringup.fleet): N cells around one knowledge, each presented its share of the
objects by a driver process of its own, all at once.

The report (a table per object on stdout, ``learn.csv`` and ``learning_curves.png`` in
the output directory) uses the simulator's ground truth for the centre of mass; the
learning loop never sees it.
"""

import argparse
import contextlib
import csv
import json
import math
import os
import queue
import signal
import sys
import threading
import time

import rclpy
from ament_index_python.packages import get_package_share_directory
from rclpy.qos import DurabilityPolicy, QoSProfile
from std_msgs.msg import String

from grasp_bringup import cell_description, fleet, headline, presentations, runner
from grasp_bringup.graph_calls import spin_until
from grasp_bringup.presentations import (  # noqa: F401 (learn_object: the job's API too)
    TRULY_OPTIMAL_MM,
    CellStopped,
    GoalAborted,
    learn_object,
    object_dirs_file,
    present,
    resolved,
)
from grasp_common import node_main
from grasp_common.store import POSTGRES_SCHEMES, sqlite_path
from grasp_msgs.msg import CellStatus

DEFAULT_OBJECTS = ['ledge_3', 'ledge_5', 'ledge_bolt', 'l_shape']


def wait_for_cell(node, timeout, namespace=''):
    latest = {}
    qos = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    topic = f'{namespace}/cell/status' if namespace else 'cell/status'
    node.create_subscription(CellStatus, topic, lambda m: latest.update(msg=m), qos)
    spin_until(
        node,
        lambda: (
            'msg' in latest
            and not latest['msg'].missing
            and (latest['msg'].clock_running or latest['msg'].sim_paused)
        ),
        timeout,
    )
    return latest.get('msg')


def wait_for_cells(node, timeout, cells):
    """Wait for a lone cell (``cells`` 1) or each cell of a fleet; the last status seen (its
    ``missing`` not empty, or None: a cell did not come up)."""
    namespaces = [fleet.cell_namespace(k) for k in range(cells)] if cells > 1 else ['']
    for namespace in namespaces:
        status = wait_for_cell(node, timeout, namespace)
        if status is None or status.missing:
            break
    return status


def wait_for_recorders(node, timeout, cells):
    """Wait until each cell's cell_recorder subscribes to its valuations (it subscribes
    once it sees a topic's publisher): a trial before that would be missing from the
    recording. The namespaces whose recorder did not."""
    namespaces = [fleet.cell_namespace(k) for k in range(cells)] if cells > 1 else ['']

    def recording(namespace):
        topic = f'{namespace}/self_valuation/valuation'
        return any(
            info.node_name == 'cell_recorder'
            for info in node.get_subscriptions_info_by_topic(topic)
        )

    spin_until(node, lambda: all(recording(ns) for ns in namespaces), timeout)
    return [ns or '/' for ns in namespaces if not recording(ns)]


def start(description, log_path):
    """Start a cell (or fleet) description's processes in a thread: ``(cell, outcome,
    thread)``, ``outcome`` holding 'result' once the cell stopped."""
    cell = runner.Cell(description, output=open(log_path, 'wb'))  # noqa: SIM115 (the cell's log, written for the cell's life)
    cell.commands()
    outcome = {}
    thread = threading.Thread(target=lambda: outcome.update(result=cell.run()), daemon=True)
    thread.start()
    return cell, outcome, thread


class _FleetStopped:
    """``outcome`` in a cell's driver process: holds a 'result' once the fleet stopped."""

    def __init__(self, event):
        self.event = event

    def __contains__(self, key):
        return key == 'result' and self.event.is_set()

    def __getitem__(self, key):
        return (1, 'the fleet stopped')


def _drive_cell(namespace, plan, args, store, stopped, results):
    """A cell's driver (its own process: rclpy's spinning helpers are one per process)."""
    rclpy.init()
    node = rclpy.create_node(f'learn_job_{namespace.strip("/")}')
    try:
        outcome = _FleetStopped(stopped)
        log = lambda line: print(line, flush=True)  # noqa: E731
        results.put((namespace, present(node, namespace, plan, args, store, outcome, log)))
    except (RuntimeError, CellStopped) as error:
        results.put((namespace, f'{type(error).__name__}: {error}'))
    finally:
        node_main.destroy_node(node)
        rclpy.try_shutdown()


def present_in_cells(plans, args, store, outcome):
    """Each cell's plan by its own driver process, all at once; the rows of every cell."""
    import multiprocessing

    context = multiprocessing.get_context('spawn')
    stopped, results = context.Event(), context.Queue()
    drivers = [
        context.Process(
            target=_drive_cell,
            args=(fleet.cell_namespace(k), plan, args, store, stopped, results),
        )
        for k, plan in enumerate(plans)
    ]
    for driver in drivers:
        driver.start()
    answers = {}
    try:
        while len(answers) < len(drivers):
            if 'result' in outcome:
                stopped.set()
            try:
                namespace, rows = results.get(timeout=0.5)
            except queue.Empty:
                if not any(d.is_alive() for d in drivers) and results.empty():
                    raise RuntimeError('a cell driver ended without an answer') from None
                continue
            answers[namespace] = rows
    finally:
        stopped.set()
        for driver in drivers:
            driver.join(30.0)
    if 'result' in outcome:
        raise CellStopped(outcome['result'][1])
    failed = [f'{ns}: {rows}' for ns, rows in answers.items() if isinstance(rows, str)]
    if failed:
        raise RuntimeError('; '.join(failed))
    return [row for ns in sorted(answers) for row in answers[ns]]


def wait_for_recordings(node, timeout, expected):
    """Wait until each cell's cell_recorder has written a valuation of every trial of the
    session (``expected``: namespace -> trials, from its ``~/counts``): the last ones may
    still be on their way to a busy recorder when the goals end, and stopping the cell then
    would lose them. The namespaces whose recorder had not caught up."""
    counts = {}

    def on_counts(namespace, msg):
        with contextlib.suppress(ValueError):  # not a recorder's counts: wait for the next
            counts[namespace] = json.loads(msg.data)

    qos = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    for namespace in expected:
        topic = f'{namespace}/cell_recorder/counts'
        node.create_subscription(String, topic, lambda m, ns=namespace: on_counts(ns, m), qos)

    def caught_up(namespace):
        written = counts.get(namespace, {}).get(f'{namespace}/self_valuation/valuation', 0)
        return written >= expected[namespace]

    spin_until(node, lambda: all(caught_up(ns) for ns in expected), timeout)
    return [ns or '/' for ns in expected if not caught_up(ns)]


def trials_per_cell(rows, plan):
    """namespace -> trials of the rows, each object's in the cell its ``plan`` gave it to
    (``fleet_plans``; one plan: the cell without a namespace)."""
    if len(plan) == 1:
        return {'': sum(r['trials'] for r in rows)}
    cell_of = {name: fleet.cell_namespace(k) for k, steps in enumerate(plan) for _, name in steps}
    expected = dict.fromkeys(map(fleet.cell_namespace, range(len(plan))), 0)
    for r in rows:
        expected[cell_of[r['object']]] += r['trials']
    return expected


def fleet_plans(objects, presentations, cells):
    """``[(presentation, object)]`` per cell: object i stays with cell i mod N, so that its
    presentations come in order; each cell's in presentation-major order."""
    return [
        [
            (p, name)
            for p in range(1, presentations + 1)
            for i, name in enumerate(objects)
            if i % cells == k
        ]
        for k in range(cells)
    ]


def plot_curves(rows, path):
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for row in rows:
        label = f'{row["object"]} #{row["presentation"]}'
        for axis, penalties in zip(
            axes, (row['orientation_penalties'], row['position_penalties']), strict=True
        ):
            if penalties:
                axis.plot(range(1, len(penalties) + 1), penalties, marker='o', label=label)
    axes[0].set(
        title='orientation learner', xlabel='orientation step', ylabel='penalty -(Θdiff + Ddiff)'
    )
    axes[1].set(title='position learner', xlabel='position step', ylabel='penalty -|T| / 0.01 N m')
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def read_plan(path):
    """``[(presentation, object, (x, y, yaw))]`` from a plan CSV (``--plan``), URDF paths
    made absolute; a ValueError names the first bad row."""
    plan = []
    with open(path, newline='') as rows:
        for n, row in enumerate(csv.DictReader(rows), start=2):
            try:
                pose = tuple(float(row[k]) for k in ('x', 'y', 'yaw'))
                entry = (int(row['presentation']), resolved([row['object']])[0], pose)
            except (KeyError, TypeError, ValueError) as error:
                raise ValueError(
                    f'line {n}: needs presentation, object, x, y, yaw ({error})'
                ) from None
            if not all(map(math.isfinite, pose)) or not entry[1]:
                raise ValueError(f'line {n}: a pose must be finite and an object named')
            plan.append(entry)
    if not plan:
        raise ValueError('no presentations')
    return plan


def final_summary(rows):
    """The final trials' success (graded 80 or more), in all and by presentation number."""
    by = {}
    for r in rows:
        by.setdefault(r['presentation'], []).append(bool(r['final_success']))
    each = ', '.join(f'#{p} {sum(v)}/{len(v)}' for p, v in sorted(by.items()))
    done = sum(bool(r['final_success']) for r in rows)
    return (
        f'final success (the learned grasp once more, graded 80 or more): {done}/{len(rows)} '
        f'({each})'
    )


def with_object_dirs(description, objects, out):
    """Let every simulator of ``description`` load the URDF files among ``objects``: a
    parameter file in ``out`` gives their directories as its ``extra_object_dirs``."""
    path = object_dirs_file(objects, os.path.join(out, 'object_dirs.yaml'))
    if path is not None:
        for spec in description.nodes:
            if (spec.package, spec.executable) == ('grasp_sim', 'sim_node'):
                spec.parameters.append(path)


def main(argv):
    parser = argparse.ArgumentParser(prog='./cell learn')
    share = get_package_share_directory('grasp_bringup')
    parser.add_argument('--cell', default=os.path.join(share, 'config', 'cell.yaml'))
    parser.add_argument(
        '--objects',
        nargs='+',
        default=DEFAULT_OBJECTS,
        help='catalog names or URDF files to train on (a file is learned under its name '
        'without .urdf)',
    )
    parser.add_argument(
        '--presentations', type=int, default=2, help='times each object is presented'
    )
    # 20, not 12: a fresh cell's first part with its centre of mass off the centre of area
    # can take more than 12 trials while its position learner finds out which way the hold
    # torque points (docs/results/learn_budget)
    parser.add_argument('--steps', type=int, default=20, help='steps_max per presentation')
    parser.add_argument(
        '--strategy',
        default='',
        choices=['', 'zhang', 'hybrid', 'kamon', 'heuristic', 'centroid'],
        help="the supervisor's strategy for these goals (default: its parameter, zhang)",
    )
    parser.add_argument(
        '--plan',
        metavar='CSV',
        help='present in this order at these poses, in place of --objects and '
        '--presentations: a CSV with columns presentation, object, x, y, yaw (m, m, rad in '
        'the table frame)',
    )
    parser.add_argument(
        '--final',
        action='store_true',
        help='zhang, hybrid: end each presentation as ./cell eval does: the object back at '
        "the presentation's pose and the learned grasp once more, graded (final_grade, "
        'final_success in learn.csv)',
    )
    parser.add_argument(
        '--use-learned',
        action='store_true',
        help='grasp each object once with what was learned (its learned grasp), without exploring',
    )
    parser.add_argument(
        '--out', default=os.path.join(os.environ.get('CELL_ROOT', '.'), 'var', 'learn')
    )
    parser.add_argument(
        '--store',
        default='',
        help='the store: a SQLite path or URL (default: OUT/cell.db, made fresh) or '
        'postgresql://... (with --keep-store)',
    )
    parser.add_argument(
        '--keep-store', action='store_true', help='continue learning in an existing store'
    )
    parser.add_argument(
        '--timeout', type=float, default=120.0, help='s (wall) to wait for the cell'
    )
    parser.add_argument(
        '--record',
        action='store_true',
        help="record the session's sensor and trial topics to OUT/session.mcap (cell_recorder; "
        'a fleet: OUT/session_cell_K.mcap per cell)',
    )
    parser.add_argument(
        '--cells',
        type=int,
        default=1,
        help='learn in a fleet of N cells around one knowledge (grasp_bringup.fleet): object '
        'i in cell i mod N, all cells at once',
    )
    args = parser.parse_args(argv)
    if args.cells < 1:
        parser.error('--cells must be at least 1')
    plan = None
    if args.plan:
        if args.cells > 1:
            parser.error('--plan presents to one cell: leave out --cells')
        try:
            plan = read_plan(args.plan)
        except (OSError, ValueError) as error:
            parser.error(f'--plan {args.plan}: {error}')
        args.objects = list(dict.fromkeys(name for _, name, _ in plan))
    os.makedirs(args.out, exist_ok=True)
    store = args.store or os.path.join(args.out, 'cell.db')
    if store.startswith(POSTGRES_SCHEMES):
        if not args.keep_store:
            parser.error('a PostgreSQL store is never emptied: add --keep-store')
    else:
        store = os.path.abspath(sqlite_path(store))
        if not args.keep_store:
            for suffix in ('', '-wal', '-shm'):
                if os.path.exists(store + suffix):
                    os.remove(store + suffix)
    os.environ['CELL_STORE'] = store
    args.objects = resolved(args.objects)
    try:
        description = cell_description.load(args.cell)
        with_object_dirs(description, args.objects, args.out)
        if args.cells > 1:
            description = fleet.expand(description, args.cells)
        recording = os.path.join(args.out, 'session.mcap')
        if args.record and args.cells > 1:
            description = fleet.with_recorders(description, recording)
        elif args.record:
            description.nodes.append(cell_description.recorder_node(recording))
        cell, outcome, thread = start(description, os.path.join(args.out, 'cell.log'))
    except (cell_description.CellDescriptionError, runner.RunnerError, ValueError) as error:
        print(f'cell: {error}', file=sys.stderr)
        return 2

    def stop(sig, _frame):
        cell.request_stop(f'stopped by {signal.Signals(sig).name}')
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, stop)
    rclpy.init()
    node = rclpy.create_node('learn_job')
    rows = []
    try:
        status = wait_for_cells(node, args.timeout, args.cells)
        if status is None or status.missing:
            print(
                f'cell: the cell did not come up: '
                f'{", ".join(status.missing) if status else "no status"}'
                f' (logs: {args.out}/cell.log)',
                file=sys.stderr,
            )
            return 1
        silent = wait_for_recorders(node, args.timeout, args.cells) if args.record else []
        if silent:
            print(f'cell: the recorder of {", ".join(silent)} did not start', file=sys.stderr)
            return 1
        times = f'{len(plan)} presentations' if plan else f'{args.presentations} presentation(s)'
        print(
            f'cell: up with {len(status.nodes)} nodes; learning on {", ".join(args.objects)} '
            f'({times}, at most {args.steps} steps each); logs in {args.out}'
        )
        plan = [plan] if plan else fleet_plans(args.objects, args.presentations, args.cells)
        started = time.monotonic()
        if args.cells == 1:
            rows = present(node, '', plan[0], args, store, outcome)
        else:
            rows = present_in_cells(plan, args, store, outcome)
        elapsed = time.monotonic() - started
        if args.record:
            behind = wait_for_recordings(  # a trial without a valuation: 30 s at most
                node, min(args.timeout, 30.0), trials_per_cell(rows, plan)
            )
            if behind:
                print(
                    f'cell: the recording of {", ".join(behind)} lacks trials of the session',
                    file=sys.stderr,
                )
    except KeyboardInterrupt:
        print('\ncell: learning interrupted; stopping the cell', file=sys.stderr)
        return 130
    except CellStopped as stopped:
        print(
            f'\ncell: the cell stopped: {stopped}; every committed trial and weight is in '
            f'{store}, '
            'continue with --keep-store',
            file=sys.stderr,
        )
        return 1
    except GoalAborted as error:
        print(
            f'\ncell: {error}; every committed trial and weight is in {store}, continue with '
            '--keep-store',
            file=sys.stderr,
        )
        return 1
    except RuntimeError as error:
        print(f'\ncell: {error}', file=sys.stderr)
        return 1
    finally:
        node_main.destroy_node(node)
        rclpy.try_shutdown()
        cell.request_stop('learn job finished')
        thread.join()
    print(presentations.report(rows))
    if args.final and rows:
        print(final_summary(rows))
    total = sum(r['trials'] for r in rows)
    print(f'{total} trials in {elapsed:.0f} s ({total / elapsed:.3f} trials/s of the whole loop)')
    with open(os.path.join(args.out, 'learn.csv'), 'w', newline='') as out:
        fields = [k for k in rows[0] if not k.endswith('penalties')] if rows else []
        writer = csv.DictWriter(out, fieldnames=fields, extrasaction='ignore')
        writer.writeheader()
        writer.writerows(rows)
    if rows:
        plot_curves(rows, os.path.join(args.out, 'learning_curves.png'))
    print(f'cell: wrote {args.out}/learn.csv and learning_curves.png')
    if args.record and total:
        names = (
            ['session.mcap']
            if args.cells == 1
            else [f'session_cell_{k}.mcap' for k in range(args.cells)]
        )
        recorded = [os.path.join(args.out, n) for n in names]
        size = sum(os.path.getsize(r) for r in recorded if os.path.exists(r))
        print(
            f'cell: recorded {", ".join(recorded)}: {size / 1e6:.1f} MB, '
            f'{size / total / 1e3:.0f} kB a trial'
        )
    if os.environ.get('CELL_ROOT') and headline.refresh(os.environ['CELL_ROOT']):
        print('cell: README.md headline results updated from it')
    return 0
