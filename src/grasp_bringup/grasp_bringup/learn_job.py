"""The cell's main job, behind ``./cell learn``.

For now it brings the default cell up, waits until the cell monitor sees every expected
node with sim time running, prints what exists, and stops the cell.
"""

import argparse
import os
import sys
import threading
import time

import rclpy
from ament_index_python.packages import get_package_share_directory
from rclpy.qos import DurabilityPolicy, QoSProfile

from grasp_bringup import cell_description, runner
from grasp_msgs.msg import CellStatus


def wait_for_cell(node, timeout):
    """Spin until a CellStatus with nothing missing and the clock running arrives."""
    latest = {}
    qos = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    node.create_subscription(CellStatus, 'cell/status', lambda m: latest.update(msg=m), qos)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.1)
        msg = latest.get('msg')
        if msg is not None and not msg.missing and msg.clock_running and msg.catalog:
            return msg
    return latest.get('msg')


def main(argv):
    parser = argparse.ArgumentParser(prog='./cell learn')
    parser.add_argument('--cell', default=os.path.join(
        get_package_share_directory('grasp_bringup'), 'config', 'cell.yaml'))
    parser.add_argument('--timeout', type=float, default=60.0, help='s (wall) to wait for the cell')
    args = parser.parse_args(argv)
    try:
        description = cell_description.load(args.cell)
        cell = runner.Cell(description)
        cell.commands()
    except (cell_description.CellDescriptionError, runner.RunnerError) as error:
        print(f'cell: {error}', file=sys.stderr)
        return 2
    outcome = {}
    thread = threading.Thread(target=lambda: outcome.update(result=cell.run()), daemon=True)
    thread.start()
    rclpy.init()
    node = rclpy.create_node('learn_job')
    try:
        status = wait_for_cell(node, args.timeout)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        cell.request_stop('learn job finished')
        thread.join()
    code, message = outcome.get('result', (1, 'the cell did not run'))
    if status is None or status.missing or not status.clock_running:
        missing = ', '.join(status.missing) if status else 'no status from cell_monitor'
        print(f'cell: the cell did not come up: {missing}; {message}', file=sys.stderr)
        return 1
    print('cell: the cell is up with nodes:')
    for name in status.nodes:
        print(f'  {name}')
    print(f"cell: catalog: {', '.join(status.catalog)}")
    print('cell: learning is not implemented yet (issue 5); stopped the cell')
    return 0
