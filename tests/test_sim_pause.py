"""The simulator with pause_when_idle: a world at rest with nothing commanded stops the
clock and the sensor streams (repeating its last instant for a late subscriber), says so
on sim/paused and in the monitor's cell/status, still renders a triggered image (stamped
at the stopped time), and steps on at the next command."""

import os

import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image, JointState
from std_msgs.msg import Bool
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from grasp_bringup import testing
from grasp_bringup.testing import spin_until
from grasp_msgs.msg import CellStatus

# CI runs this module again beside CPU burners: the pause follows the world at rest in sim time.
pytestmark = pytest.mark.load

PAUSING = os.path.join(testing.ROOT, 'tests', 'data', 'sim_pausing.yaml')
LATCHED = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
ARM = [f'panda_joint{k}' for k in range(1, 8)]


@pytest.fixture(scope='module')
def cell(tmp_path_factory, ros_node):
    nodes = [*testing.with_parameters([testing.SIM_NODE], PAUSING), testing.MONITOR_NODE]
    yield from testing.running_cell(tmp_path_factory.mktemp('cell'), nodes, ros_node)


def seconds(stamp):
    return stamp.sec + stamp.nanosec * 1e-9


def test_an_idle_simulator_pauses_renders_and_steps_on_at_a_command(cell, ros_node):
    seen = {'clock': None, 'paused': None, 'image': None, 'joints': None, 'status': None}
    said = []  # sim/paused as it came

    def on_paused(msg):
        seen['paused'] = msg.data
        said.append(msg.data)

    subscriptions = [
        (Clock, '/clock', lambda m: seen.update(clock=seconds(m.clock)), 10),
        (Bool, 'sim/paused', on_paused, LATCHED),
        (Image, 'hand_camera/image_raw', lambda m: seen.update(image=seconds(m.header.stamp)), 5),
        (JointState, 'joint_states', lambda m: seen.update(joints=m), 10),
        (CellStatus, 'cell/status', lambda m: seen.update(status=m), LATCHED),
    ]
    for kind, topic, callback, qos in subscriptions:
        ros_node.create_subscription(kind, topic, callback, qos)
    assert spin_until(ros_node, lambda: seen['paused'] is True, 60.0)  # idle from the start
    assert spin_until(ros_node, lambda: seen['status'] and seen['status'].sim_paused, 30.0)
    # a spawn steps it on: the part falls onto the table, comes to rest, and it pauses again
    before = len(said)
    object_id = testing.spawn_object(ros_node, 'ledge_3')
    assert spin_until(ros_node, lambda: said[before:] == [False, True], 60.0), said
    assert seen['joints'] is not None
    # a subscriber that comes now gets the instant the clock stopped at (repeated in wall
    # time; what was published as it paused may come after sim/paused: no order across topics)
    late = {}
    ros_node.create_subscription(
        JointState, 'joint_states', lambda m: late.update(stamp=seconds(m.header.stamp)), 10
    )
    assert spin_until(ros_node, lambda: 'stamp' in late, 30.0)
    stopped = late['stamp']
    assert spin_until(ros_node, lambda: seen['clock'] == stopped, 30.0), (seen['clock'], stopped)
    spin_until(ros_node, lambda: False, 0.5)  # half a second of wall time: the clock stands
    assert seen['clock'] == stopped and seen['paused'] is True and late['stamp'] == stopped
    assert seconds(seen['joints'].header.stamp) == pytest.approx(stopped, abs=1e-9)

    trigger = ros_node.create_client(Trigger, 'hand_camera/trigger')
    assert trigger.wait_for_service(timeout_sec=30.0)
    response = testing.call_service(ros_node, trigger, Trigger.Request())
    assert response.success, response.message
    assert spin_until(ros_node, lambda: seen['image'] is not None, 30.0)
    assert seen['image'] == pytest.approx(stopped, abs=1e-9) and seen['clock'] == stopped

    # a trajectory on the controller's topic steps it on, through the motion, and once
    # the arm is at rest again it pauses again
    named = dict(zip(seen['joints'].name, seen['joints'].position, strict=True))
    goal = [named[n] for n in ARM]
    goal[0] += 0.05
    publisher = ros_node.create_publisher(JointTrajectory, 'arm_controller/joint_trajectory', 10)
    point = JointTrajectoryPoint(positions=goal)
    point.time_from_start.nanosec = 400_000_000
    before = len(said)
    publisher.publish(JointTrajectory(joint_names=ARM, points=[point]))
    assert spin_until(ros_node, lambda: seen['clock'] > stopped + 0.4, 60.0), seen['clock']
    assert spin_until(ros_node, lambda: said[before:] == [False, True], 60.0), said
    # where it paused: the repeated instant, from a subscriber made now (no order across topics)
    again = {}
    ros_node.create_subscription(JointState, 'joint_states', lambda m: again.update(m=m), 10)
    assert spin_until(ros_node, lambda: 'm' in again, 30.0)
    moved = dict(zip(again['m'].name, again['m'].position, strict=True))
    assert moved['panda_joint1'] == pytest.approx(goal[0], abs=0.01)
    # paused no sooner than 0.3 s of sim time after the motion's end
    assert seconds(again['m'].header.stamp) >= stopped + 0.4 + 0.3 - 0.05
    testing.remove_object(ros_node, object_id)
