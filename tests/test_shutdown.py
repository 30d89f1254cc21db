"""Ctrl-C under `ros2 launch`: every node of the cell ends cleanly, exit code 0.

ros2 launch is not on PyPI; this does what it does on Ctrl-C: the terminal's SIGINT to
the process group, then launch's own SIGINT to each node shortly after. Every node runs
grasp_common.node_main, which must survive the second signal in its clean-up."""

import os
import signal
import subprocess
import time

import pytest
import rclpy
from cell_testing import spin_until

from grasp_bringup import cell_description, runner

CELL = os.path.join(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
    'src',
    'grasp_bringup',
    'config',
    'cell.yaml',
)


@pytest.fixture
def ros_node():
    rclpy.init()
    node = rclpy.create_node('shutdown_watcher')
    yield node
    node.destroy_node()
    rclpy.try_shutdown()


def test_every_node_ends_with_exit_code_0_on_launch_style_sigint(tmp_path, ros_node):
    description = cell_description.load(CELL)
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
        up = spin_until(ros_node, lambda: expected <= set(ros_node.get_node_names()), 120.0)
        assert up, f'not up: {expected - set(ros_node.get_node_names())}'
        exited = {n: p.poll() for n, p in processes.items() if p.poll() is not None}
        assert not exited, f'ended before the signal: {exited}'
        os.killpg(group, signal.SIGINT)
        time.sleep(0.2)
        for p in processes.values():
            if p.poll() is None:
                p.send_signal(signal.SIGINT)
        codes, errors = {}, {}
        for name, p in processes.items():
            try:
                _, stderr = p.communicate(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                _, stderr = p.communicate()
            codes[name] = p.returncode
            if 'Traceback' in stderr or 'Segmentation' in stderr:
                errors[name] = stderr[-2000:]
        assert codes == {name: 0 for name in processes}, codes
        assert errors == {}
    finally:
        for p in processes.values():
            if p.poll() is None:
                p.kill()
                p.wait()
