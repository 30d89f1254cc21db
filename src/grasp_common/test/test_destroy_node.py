"""node_main.destroy_node frees a node's action clients and servers with it, not later in
the garbage collector after rclpy's shutdown (where Fast DDS's clean-up hung ./cell learn)."""

import subprocess
import sys

import rclpy
from rclpy.action import ActionClient, ActionServer

from grasp_common import node_main
from grasp_msgs.action import GripperCommand


def make(name):
    node = rclpy.create_node(name)
    client = ActionClient(node, GripperCommand, f'{name}/gripper')
    server = ActionServer(node, GripperCommand, f'{name}/gripper', lambda goal: None)
    return node, client, server


def test_action_clients_and_servers_go_with_their_node():
    rclpy.init()
    try:
        node, client, server = make('plain_destroy')
        node.destroy_node()  # rclpy's own: the actions stay for the garbage collector
        assert client in node.waitables and server in node.waitables
        node, client, server = make('main_destroy')
        node_main.destroy_node(node)
        # each one's destroy() ran: it removes itself from its node
        assert client not in node.waitables and server not in node.waitables
    finally:
        rclpy.try_shutdown()


def python(*lines):
    """Run lines of Python in a process of their own; returns the CompletedProcess."""
    return subprocess.run(
        [sys.executable, '-c', '\n'.join(lines)], capture_output=True, text=True, timeout=60
    )


def test_a_clean_up_that_does_not_end_exits_with_the_nodes_code():
    # node_main's watchdog calls this when the DDS clean-up outlives CLEANUP_TIMEOUT
    ended = python(
        'from grasp_common import node_main',
        'node_main._exit_without_cleanup(lambda: 3)',
        'print("not reached")',
    )
    assert ended.returncode == 3 and 'not reached' not in ended.stdout
    assert 'the DDS clean-up did not end within 10 s; exiting without it' in ended.stderr


def test_the_native_watchdog_ends_a_process_whose_main_thread_holds_the_gil():
    # a C call that keeps the GIL (as rclpy's destroy_node in a hung Fast DDS clean-up):
    # no Python thread runs any more, the C library's timer thread still does
    ended = python(
        'import ctypes',
        'from grasp_common import native_watchdog',
        'assert native_watchdog.arm(0.5, 3) is not None',
        'native_watchdog.arm(0.2, 4).cancel()',
        'ctypes.PyDLL(None).sleep(60)',
        'print("not reached")',
    )
    assert ended.returncode == 3 and 'not reached' not in ended.stdout
