"""Fixtures shared by the cross-package tests."""

import faulthandler
import os
import sys

import pytest

from grasp_bringup.testing import leave_graph
from grasp_common import native_watchdog

CLEANUP = 60.0  # s of steady time the probe's clean-up may take


@pytest.fixture(scope='module')
def ros_node():
    """An rclpy node for talking to the graph under test."""
    yield from _probe()


@pytest.fixture
def probe():
    """A node of one test's own, for a test that stops its cell itself: it calls
    ``leave_graph(probe)`` before stopping the cell (see testing.leave_graph)."""
    yield from _probe()


def _probe():
    import rclpy

    rclpy.init()
    node = rclpy.create_node(f'test_probe_{os.getpid()}')
    yield node
    # the tests' action clients destroyed now, while no executor waits: left to the garbage
    # collector they were destroyed whenever it ran, and Fast DDS's reader destruction under
    # another module's spinning executor hung (CI, test_fuzz in hypothesis's gc.collect).
    # A module whose cell stopped first may have left the node's participant deadlocked
    # (testing.leave_graph): its clean-up would never return, holding the GIL, so after
    # CLEANUP s the stacks are printed and the session ends with exit code 1, not a hang.
    faulthandler.dump_traceback_later(CLEANUP, file=sys.stderr)
    backstop = native_watchdog.arm(CLEANUP + 1.0, 1)
    leave_graph(node)
    faulthandler.cancel_dump_traceback_later()
    if backstop is not None:
        backstop.cancel()
