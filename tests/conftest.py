"""Fixtures shared by the cross-package tests."""

import os

import pytest


@pytest.fixture(scope='module')
def ros_node():
    """An rclpy node for talking to the graph under test."""
    import rclpy

    from grasp_common import node_main

    rclpy.init()
    node = rclpy.create_node(f'test_probe_{os.getpid()}')
    yield node
    # the tests' action clients destroyed now, while no executor waits: left to the garbage
    # collector they were destroyed whenever it ran, and Fast DDS's reader destruction under
    # another module's spinning executor hung (CI, test_fuzz in hypothesis's gc.collect)
    node_main.destroy_node(node)
    rclpy.try_shutdown()
