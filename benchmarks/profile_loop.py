"""Where the learning loop's wall time goes, node by node and phase by phase.
Run: ./cell bench profile_loop [--objects NAME ...] [--steps N] [--window S] [--cell YAML]
                               [--out DIR]

Runs the learn job's cell (as ``learning_loop`` does) and, once the first trial is
committed, samples every node process with py-spy for ``--window`` seconds of wall
time: the supervisor with idle frames (its wall time: where a trial waits), every other
node where it holds the GIL (its Python CPU). Writes, per node, the collapsed stacks
(``NODE.txt``, flamegraph input) and prints

- per node: CPU seconds per committed trial (from /proc, over the window),
- the supervisor's wall time per trial by phase (look, execute_grasp, the valuation,
  the learners, ...), from its sampled stacks,
- per node, the functions that hold the most CPU samples.
"""

import argparse
import collections
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import threading
import time

from grasp_bringup import learn_job

TICKS = os.sysconf('SC_CLK_TCK')


# The supervisor's phases, by the functions on the goal thread's stack.
def phase_of(stack):
    names = [frame.split(' (')[0] for frame in stack.split(';')]
    after = lambda name: names[names.index(name) + 1 :]  # noqa: E731
    if 'look' in names:
        return (
            'look: move_hand_camera'
            if '_action' in after('look')
            else 'look: trigger + observation'
        )
    if 'run_trial' in names:
        return 'execute_grasp' if '_action' in after('run_trial') else 'side view + valuation wait'
    for phase, functions in (
        ('learners (select/learn/trail)', {'select', 'learn', 'learn_trail'}),
        ('similarity / create learner', {'choose_position_learner'}),
        ('grasp features', {'grasp_features', 'features'}),
        ('kamon', {'_kamon_grasp', '_kamon_learns'}),
    ):
        if functions & set(names):
            return phase
    return 'other (learn_grasp itself)'


def node_processes(root_pid):
    """{node name: pid} of the ROS nodes among ``root_pid``'s descendants."""
    children = collections.defaultdict(list)
    for entry in os.listdir('/proc'):
        if entry.isdigit():
            try:
                with open(f'/proc/{entry}/stat') as stat:
                    fields = stat.read().rsplit(')', 1)[1].split()
                children[int(fields[1])].append(int(entry))
            except OSError:
                pass
    found, todo = {}, [root_pid]
    while todo:
        pid = todo.pop()
        for child in children.get(pid, []):
            todo.append(child)
            try:
                with open(f'/proc/{child}/cmdline', 'rb') as cmd:
                    argv = cmd.read().split(b'\0')
            except OSError:
                continue
            for arg in argv:
                if arg.startswith(b'__node:='):
                    found[arg[len(b'__node:=') :].decode()] = child
    return found


def cpu_seconds(pid):
    try:
        with open(f'/proc/{pid}/stat') as stat:
            fields = stat.read().rsplit(')', 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / TICKS
    except OSError:
        return float('nan')


def committed(store):
    try:
        with sqlite3.connect(f'file:{store}?mode=ro', uri=True, timeout=5) as db:
            return db.execute('SELECT COUNT(*) FROM trials').fetchone()[0]
    except sqlite3.Error:
        return 0


def read_stacks(path):
    stacks = collections.Counter()
    if os.path.exists(path):
        with open(path) as lines:
            for line in lines:
                stack, _, count = line.rstrip('\n').rpartition(' ')
                if count.isdigit():
                    stacks[stack] += int(count)
    return stacks


def top_functions(stacks, count=6):
    """The innermost frames holding the most samples."""
    own = collections.Counter()
    for stack, n in stacks.items():
        own[stack.split(';')[-1]] += n
    total = sum(own.values()) or 1
    return [(frame, n / total) for frame, n in own.most_common(count)]


def profile(args, out, store, started_event, results):
    """Wait for the first committed trial, then sample every node for the window."""
    while not started_event.is_set():
        if committed(store) > 0:
            break
        time.sleep(0.5)
    pids = node_processes(os.getpid())
    spy = shutil.which('py-spy') or os.path.join(os.path.dirname(sys.executable), 'py-spy')
    before = {name: cpu_seconds(pid) for name, pid in pids.items()}
    trials_before, wall_before = committed(store), time.monotonic()
    recorders = []
    for name, pid in pids.items():
        argv = [
            spy,
            'record',
            '--pid',
            str(pid),
            '--duration',
            str(int(args.window)),
            '--rate',
            '50',
            '--format',
            'raw',
            '--output',
            os.path.join(out, f'{name}.txt'),
            '--nonblocking',
            '--threads',
        ]
        # the supervisor's wall time (idle frames too); elsewhere the samples of threads that
        # hold the GIL: Python's CPU (py-spy cannot tell idle threads here)
        argv.append('--idle' if name == 'grasp_supervisor' else '--gil')
        recorders.append(
            subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        )
    # until the window ends or the job does: the last readings while every node still ran
    cpu, trials, wall = dict(before), trials_before, wall_before
    while any(recorder.poll() is None for recorder in recorders):
        now = {name: cpu_seconds(pid) for name, pid in pids.items()}
        if all(v == v for v in now.values()):  # no NaN: every node alive
            cpu, trials, wall = now, committed(store), time.monotonic()
        time.sleep(0.5)
    results.update(
        pids=pids,
        trials=trials - trials_before,
        wall=wall - wall_before,
        cpu={name: cpu[name] - before[name] for name in pids},
    )


def main():
    parser = argparse.ArgumentParser(prog='./cell bench profile_loop')
    parser.add_argument(
        '--objects', nargs='+', default=['ledge_5', 'l_shape', 'ledge_3', 't_shape']
    )
    parser.add_argument('--steps', type=int, default=8)
    parser.add_argument('--window', type=float, default=30.0, help='s of wall time sampled')
    parser.add_argument('--cell', default='', help="cell description (default: the learn job's)")
    parser.add_argument(
        '--out', default='', help='directory for the collapsed stacks (default: a temporary one)'
    )
    args = parser.parse_args()
    out = args.out or tempfile.mkdtemp(prefix='profile-loop-')
    os.makedirs(out, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix='profile-loop-run-') as run:
        store = os.path.join(run, 'cell.db')
        done, results = threading.Event(), {}
        sampler = threading.Thread(
            target=profile, args=(args, out, store, done, results), daemon=True
        )
        sampler.start()
        cell = ['--cell', args.cell] if args.cell else []
        code = learn_job.main(
            ['--objects', *args.objects, '--steps', str(args.steps), '--out', run, *cell]
        )
        done.set()
        sampler.join(args.window + 30)
    if code != 0 or not results:
        print(
            f'profile_loop: the learn job failed ({code}) or ended before the window',
            file=sys.stderr,
        )
        return code or 1
    trials = max(results['trials'], 1)
    print(
        f'\nprofile of the learning loop: {results["trials"]} trials committed in '
        f'{results["wall"]:.1f} s '
        f'of wall time ({results["trials"] / results["wall"]:.3f} trials/s); stacks in {out}'
    )
    print('\nCPU per committed trial, by node (s):')
    for name, seconds in sorted(results['cpu'].items(), key=lambda kv: -kv[1]):
        print(
            f'  {name:22s} {seconds / trials:6.2f}   ({seconds / results["wall"] * 100:4.0f} % '
            'of a core)'
        )
    print(f'  {"all nodes":22s} {sum(results["cpu"].values()) / trials:6.2f}')
    stacks = read_stacks(os.path.join(out, 'grasp_supervisor.txt'))
    goal_thread = collections.Counter()
    for stack, n in stacks.items():
        if 'learn_grasp' in stack:
            goal_thread[phase_of(stack)] += n
    total = sum(goal_thread.values()) or 1
    wall_per_trial = results['wall'] / trials
    print(
        f"\nthe supervisor's goal thread, wall time per trial ({wall_per_trial:.2f} s) by phase:"
    )
    for phase, n in goal_thread.most_common():
        print(f'  {phase:32s} {n / total * wall_per_trial:6.2f} s  ({n / total * 100:4.1f} %)')
    for name in sorted(results['pids']):
        if name == 'grasp_supervisor':
            continue
        top = top_functions(read_stacks(os.path.join(out, f'{name}.txt')))
        if top:
            print(f'\n{name}: most CPU samples in')
            for frame, share in top:
                print(f'  {share * 100:5.1f} %  {frame}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
