"""node_main.destroy_node frees a node's action clients and servers with it, not later in
the garbage collector after rclpy's shutdown (where Fast DDS's clean-up hung ./cell learn)."""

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
