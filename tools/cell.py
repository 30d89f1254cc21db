"""The Python half of ./cell: learn, test, up and run, inside the built environment.

./cell (bash) makes sure the venv and ros_ws are set up and sourced, then runs this.
"""

import argparse
import functools
import os
import signal
import subprocess
import sys

from grasp_bringup import cell_description, isolation, runner

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_CELL = 'package://grasp_bringup/config/cell.yaml'


def fail(message, code=2):
    print(f'cell: {message}', file=sys.stderr)
    sys.exit(code)


def resolve_cell_file(path):
    if path.startswith('package://'):
        from ament_index_python.packages import get_package_share_directory

        package, _, relative = path[len('package://') :].partition('/')
        return os.path.join(get_package_share_directory(package), relative)
    return path


def run_cell(path, record='', fleet_path='', cells=None, part=''):
    """Bring a cell (or a fleet of cells, or one ``part`` of a fleet) up until
    Ctrl-C/SIGTERM or until one of its nodes dies; with `record`, a cell_recorder writes
    the session's topics to that MCAP file."""
    try:
        if part and not fleet_path:
            fail('--part is a part of a fleet: add --fleet FLEET.yaml')
        if fleet_path:
            from grasp_bringup import fleet

            description = fleet.load(resolve_cell_file(fleet_path), cells)
            if part:
                description = fleet.part(description, part)
            if record:  # one recording per cell: RECORD_cell_K.mcap
                description = fleet.with_recorders(description, record)
        else:
            description = cell_description.load(resolve_cell_file(path))
            if record:
                description.nodes.append(cell_description.recorder_node(record))
        cell = runner.Cell(description)
        cell.commands()
    except (cell_description.CellDescriptionError, runner.RunnerError) as error:
        fail(str(error))
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda s, _f: cell.request_stop(f'stopped by {signal.Signals(s).name}'))
    names = ', '.join(n.label for n in description.nodes)
    print(f'cell: starting {len(description.nodes)} nodes: {names}', file=sys.stderr)
    code, message = cell.run()
    print(f'cell: {message}', file=sys.stderr)
    return code


def cmd_up(args):
    if args.isolated:
        isolation.isolate_or_continue([sys.executable, *sys.orig_argv[1:]])
    return run_cell(args.cell, args.record, args.fleet, args.cells, args.part)


def cmd_run(args):
    if args.isolated:
        isolation.isolate_or_continue([sys.executable, *sys.orig_argv[1:]])
    try:
        exe = runner.find_executable(args.package, args.executable)
    except runner.RunnerError as error:
        fail(str(error))
    os.execv(exe, [exe, *args.args])


def test_workers(pytest_args):
    """pytest-xdist's options: one worker a core (at most 4), each test file whole on one
    worker, so that a module's cell comes up once (conftest.py gives each worker a ROS
    domain of its own). ``-n N`` among the arguments is the user's choice; ``-n 0`` runs
    the tests in this process, as ``--pdb`` needs."""
    if any(a.startswith(('-n', '--numprocesses')) for a in pytest_args):
        return []
    workers = min(4, os.cpu_count() or 1)
    return ['-n', str(workers), '--dist', 'loadfile'] if workers > 1 else []


def cmd_test(args):
    isolation.isolate_or_continue([sys.executable, *sys.orig_argv[1:]])
    with isolation.DomainLease() as lease:
        env = dict(os.environ, CELL_ROOT=ROOT)
        if 'ROS_DOMAIN_ID' not in os.environ:
            env['ROS_DOMAIN_ID'] = str(lease.domain_id)
        print(
            f'cell: testing on ROS_DOMAIN_ID={env["ROS_DOMAIN_ID"]}, interfaces '
            f'{isolation.interfaces()}',
            file=sys.stderr,
        )
        chosen = [
            a for a in args.pytest_args if os.path.exists(os.path.join(ROOT, a.split('::')[0]))
        ]
        paths = (
            []
            if chosen
            else sorted(
                os.path.join('src', p, 'test')
                for p in os.listdir(os.path.join(ROOT, 'src'))
                if os.path.isdir(os.path.join(ROOT, 'src', p, 'test'))
            )
            + ['tests']
        )
        command = [
            sys.executable,
            '-m',
            'pytest',
            '-p',
            'no:cacheprovider',
            '--import-mode=importlib',
            *test_workers(args.pytest_args),
            *paths,
            *args.pytest_args,
        ]
        return subprocess.run(command, cwd=ROOT, env=env).returncode


def cmd_bench(args, directory='benchmarks', what='bench'):
    """Run benchmarks/NAME.py (or experiments/NAME.py) in the private network namespace,
    on a domain of its own."""
    isolation.isolate_or_continue([sys.executable, *sys.orig_argv[1:]])
    if not args.args:
        names = sorted(
            f[:-3] for f in os.listdir(os.path.join(ROOT, directory)) if f.endswith('.py')
        )
        fail(f'usage: ./cell {what} NAME [ARGS]; NAME is one of {", ".join(names)}')
    script = os.path.join(ROOT, directory, args.args[0] + '.py')
    if not os.path.isfile(script):
        fail(f"no script '{args.args[0]}' in {directory}/")
    with isolation.DomainLease() as lease:
        env = dict(os.environ, CELL_ROOT=ROOT)
        env.setdefault('ROS_DOMAIN_ID', str(lease.domain_id))
        return subprocess.run(
            [sys.executable, script, *args.args[1:]], cwd=ROOT, env=env
        ).returncode


def cmd_learn(args):
    isolation.isolate_or_continue([sys.executable, *sys.orig_argv[1:]])
    os.environ.setdefault('CELL_ROOT', ROOT)
    from grasp_bringup import learn_job

    return learn_job.main(args.args)


def cmd_eval(args):
    isolation.isolate_or_continue([sys.executable, *sys.orig_argv[1:]])
    os.environ.setdefault('CELL_ROOT', ROOT)
    from grasp_evaluation import evaluation

    return evaluation.main(args.args)


def cmd_params(args):
    from grasp_bringup import parameter_docs

    os.environ.setdefault('CELL_ROOT', ROOT)
    return parameter_docs.main(args.args)


def cmd_policy(args):
    from grasp_bringup import graph_policy

    os.environ.setdefault('CELL_ROOT', ROOT)
    return graph_policy.main(args.args)


def cmd_results(args):
    from grasp_bringup import headline

    os.environ.setdefault('CELL_ROOT', ROOT)
    return headline.main(args.args)


def cmd_objects(args):
    from grasp_sim import world_files

    return world_files.main(args.args)


def main(argv):
    command, rest = (argv[0], argv[1:]) if argv else ('help', [])
    if command == 'test':
        return cmd_test(argparse.Namespace(pytest_args=rest))
    passing_on = {  # the subcommands that take their arguments as they come
        'learn': cmd_learn,
        'bench': cmd_bench,
        'eval': cmd_eval,
        'objects': cmd_objects,
        'params': cmd_params,
        'results': cmd_results,
        'policy': cmd_policy,
        'experiment': functools.partial(cmd_bench, directory='experiments', what='experiment'),
    }
    if command in passing_on:
        return passing_on[command](argparse.Namespace(args=rest))
    if command == 'up':
        parser = argparse.ArgumentParser(prog='./cell up')
        parser.add_argument('cell', nargs='?', default=DEFAULT_CELL)
        parser.add_argument(
            '--isolated',
            action='store_true',
            help='run in a private network namespace (unreachable by other nodes)',
        )
        parser.add_argument(
            '--record',
            metavar='FILE.mcap',
            default='',
            help="record the cell's sensor and trial topics to this MCAP file (cell_recorder; "
            'a fleet: FILE_cell_K.mcap per cell)',
        )
        parser.add_argument(
            '--fleet',
            metavar='FLEET.yaml',
            default='',
            help='bring up a fleet: cells in namespaces /cell_K around one set of knowledge '
            'nodes (e.g. package://grasp_bringup/config/fleet.yaml)',
        )
        parser.add_argument('--cells', type=int, default=None, help="the fleet's number of cells")
        parser.add_argument(
            '--part',
            default='',
            help="only this part of the fleet: 'knowledge' or 'cell_K' (one machine of a "
            'fleet across machines; docs/fleet.md)',
        )
        return cmd_up(parser.parse_args(rest))
    if command == 'run':
        isolated = bool(rest) and rest[0] == '--isolated'
        rest = rest[1:] if isolated else rest
        if len(rest) < 2:
            fail('usage: ./cell run [--isolated] PKG EXE [ARGS...]')
        return cmd_run(
            argparse.Namespace(
                isolated=isolated, package=rest[0], executable=rest[1], args=rest[2:]
            )
        )
    fail(f"unknown command '{command}'")


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
