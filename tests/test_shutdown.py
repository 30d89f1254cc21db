"""Ctrl-C under `ros2 launch`, or SIGTERM: every node of the cell ends cleanly, exit code 0.

ros2 launch is not on PyPI; this does what it does on Ctrl-C: the terminal's SIGINT to
the process group, then launch's own SIGINT to each node shortly after. Every node runs
grasp_common.node_main, which must survive the second signal in its clean-up."""

import os
import signal
import subprocess
import time

import pytest

from grasp_bringup import cell_description, runner
from grasp_bringup.testing import leave_graph, spin_until

CELL = os.path.join(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
    'src',
    'grasp_bringup',
    'config',
    'cell.yaml',
)


@pytest.mark.slow
@pytest.mark.parametrize(
    'first, second',
    [(signal.SIGINT, signal.SIGINT), (signal.SIGTERM, None)],
    ids=['launch-ctrl-c', 'sigterm'],
)
def test_every_node_ends_with_exit_code_0_on_a_stop_signal(tmp_path, probe, first, second):
    description = cell_description.load(CELL)
    names = {spec.name for spec in description.nodes}
    gone = spin_until(probe, lambda: not names & set(probe.get_node_names()), 30.0)
    assert gone, 'nodes of an earlier test are still in the graph'
    env = dict(os.environ, CELL_STORE=str(tmp_path / 'cell.db'))
    group = None
    processes = {}
    for spec in description.nodes:
        command = [runner.find_executable(spec.package, spec.executable)]
        command += spec.ros_arguments(description.namespace)
        processes[spec.name] = subprocess.Popen(
            command,
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
            process_group=group or 0,
        )
        group = group or processes[spec.name].pid
    try:
        expected = set(processes)
        up = spin_until(probe, lambda: expected <= set(probe.get_node_names()), 90.0)
        if not up:  # beside CPU burners the probe's graph twice missed a node that ran
            up = expected <= seen_afresh(expected, 30.0)
        assert up, f'not up: {not_up(processes, expected - set(probe.get_node_names()))}'
        exited = {n: p.poll() for n, p in processes.items() if p.poll() is not None}
        assert not exited, f'ended before the signal: {exited}'
        leave_graph(probe)  # before the cell's nodes leave (testing.leave_graph)
        os.killpg(group, first)
        time.sleep(0.2)
        for p in processes.values():
            if second is not None and p.poll() is None:
                p.send_signal(second)
        codes, errors = {}, {}
        for name, p in processes.items():
            try:
                _, stderr = p.communicate(timeout=30)
            except subprocess.TimeoutExpired:
                # a node that hangs in its clean-up: its threads' stacks (node_main
                # registers faulthandler on SIGUSR1) into the failure's message
                p.send_signal(signal.SIGUSR1)
                time.sleep(1.0)
                p.kill()
                _, stderr = p.communicate()
            codes[name] = p.returncode
            if p.returncode != 0 or 'Traceback' in stderr or 'Segmentation' in stderr:
                errors[name] = (p.returncode, stderr[-3000:])
        assert errors == {}, '\n'.join(f'{n} ({c}):\n{e}' for n, (c, e) in errors.items())
    finally:
        for p in processes.values():
            if p.poll() is None:
                p.kill()
                p.wait()


def seen_afresh(expected, timeout):
    """The node names that a participant of its own (a context of its own) sees once it
    has seen ``expected`` or ``timeout`` s of wall time passed. Twice beside CPU burners
    (CI) the probe's graph lacked object_similarity for 120 s while that node spun in
    its executor: a second look by a new participant tells a node that is not up from a
    graph that missed it."""
    import rclpy

    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = rclpy.create_node(f'test_second_look_{os.getpid()}', context=context)
        deadline = time.monotonic() + timeout
        while not expected <= set(node.get_node_names()) and time.monotonic() < deadline:
            time.sleep(0.1)
        seen = set(node.get_node_names())
        node.destroy_node()
        return seen
    finally:
        rclpy.try_shutdown(context=context)


def not_up(processes, missing):
    """Why each of ``missing`` did not show on the graph: its exit code, or its threads'
    stacks (node_main registers faulthandler on SIGUSR1), and the end of its stderr."""
    lines = []
    for name in sorted(missing):
        p = processes[name]
        alive = p.poll() is None
        if alive:
            p.send_signal(signal.SIGUSR1)
            time.sleep(1.0)
            p.kill()
        _, stderr = p.communicate()
        state = 'running (killed after its stacks)' if alive else f'exited {p.returncode}'
        lines.append(f'{name}: {state}\n{stderr[-3000:]}')
    return '\n'.join(lines)
