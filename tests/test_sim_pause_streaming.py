"""A simulator that pauses soon after a motion (pause_when_idle 0.1 s, motion_watch) still
streams a frame of the world at rest from a streaming camera before its clock stops: a
streaming camera's client (the supervisor with camera_trigger false) waits in sim time
for an image taken once the arm came to rest, and a paused simulator would never make it."""

import os

import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile
from sensor_msgs.msg import Image, JointState
from std_msgs.msg import Bool
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from grasp_bringup import testing
from grasp_bringup.testing import spin_until

# CI runs this module again beside CPU burners: the frame before the pause is timed in sim time.
pytestmark = pytest.mark.load

STREAMING = os.path.join(testing.ROOT, 'tests', 'data', 'sim_pausing_streaming.yaml')
LATCHED = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
ARM = [f'panda_joint{k}' for k in range(1, 8)]
MOTION = 0.4  # s


@pytest.fixture(scope='module')
def cell(tmp_path_factory, ros_node):
    nodes = testing.with_parameters([testing.SIM_NODE], STREAMING)
    yield from testing.running_cell(tmp_path_factory.mktemp('cell'), nodes, ros_node)


def seconds(stamp):
    return stamp.sec + stamp.nanosec * 1e-9


def stopped_at(node):
    """The instant a paused simulator stands at, from a joint_states subscriber made now."""
    late = {}
    node.create_subscription(JointState, 'joint_states', lambda m: late.update(m=m), 10)
    assert spin_until(node, lambda: 'm' in late, 30.0)
    return late['m']


def test_a_streaming_camera_sends_a_frame_of_the_world_at_rest_before_the_pause(cell, ros_node):
    said, images = [], []
    ros_node.create_subscription(Bool, 'sim/paused', lambda m: said.append(m.data), LATCHED)
    ros_node.create_subscription(
        Image, 'hand_camera/image_raw', lambda m: images.append(seconds(m.header.stamp)), 10
    )
    assert spin_until(ros_node, lambda: said and said[-1] is True, 60.0)  # idle from the start
    joints = stopped_at(ros_node)
    start = seconds(joints.header.stamp)
    named = dict(zip(joints.name, joints.position, strict=True))
    goal = [named[n] for n in ARM]
    goal[0] += 0.05
    point = JointTrajectoryPoint(positions=goal)
    point.time_from_start.nanosec = int(MOTION * 1e9)
    publisher = ros_node.create_publisher(JointTrajectory, 'arm_controller/joint_trajectory', 10)
    before = len(said)
    publisher.publish(JointTrajectory(joint_names=ARM, points=[point]))
    assert spin_until(ros_node, lambda: said[before:] == [False, True], 60.0), said
    stopped = seconds(stopped_at(ros_node).header.stamp)
    assert stopped > start + MOTION
    # a frame taken after the motion's end and at rest came before the clock stopped
    spin_until(ros_node, lambda: any(start + MOTION <= t for t in images), 5.0)
    at_rest = [t for t in images if start + MOTION <= t <= stopped + 1e-9]
    assert at_rest, (images, start, stopped)
    # and it paused within a frame period (1 s) and the rest of the watch of that
    assert stopped <= start + MOTION + 0.4 + 0.1 + 1.0 + 0.05
