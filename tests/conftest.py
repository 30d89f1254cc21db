"""Fixtures shared by the cross-package tests."""

import os

import pytest


@pytest.fixture(scope='module')
def ros_node():
    """An rclpy node for talking to the graph under test."""
    import rclpy

    rclpy.init()
    node = rclpy.create_node(f'test_probe_{os.getpid()}')
    yield node
    node.destroy_node()
    rclpy.try_shutdown()
