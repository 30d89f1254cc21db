"""CheckedTimeSource: a negative /clock is ignored, a good one sets the clock; it counts
what came and when, for a stalled clock's report."""

import rclpy
from rclpy.clock import ClockType
from rosgraph_msgs.msg import Clock

from grasp_common.clock import CheckedTimeSource


def test_impossible_clock_messages_are_ignored_and_good_ones_set_the_clock():
    rclpy.init()
    try:
        node = rclpy.create_node('clock_test')
        source = CheckedTimeSource(node=node)
        source.ros_time_is_active = True
        clock = rclpy.clock.Clock(clock_type=ClockType.ROS_TIME)
        source.attach_clock(clock)
        assert 'no /clock message' in source.stall_report() and not source.ticking(within=10.0)
        good = Clock()
        good.clock.sec, good.clock.nanosec = 12, 500
        source.clock_callback(good)
        assert clock.now().nanoseconds == 12_000_000_500
        assert source.received == 1 and source.ticking(within=10.0)
        assert source.stall_report().startswith('1 /clock messages on /clock, the last ')
        for sec, nanosec in ((-5, 0), (3, 2_000_000_000)):
            bad = Clock()
            bad.clock.sec = sec
            try:
                bad.clock.nanosec = nanosec
            except AssertionError:  # the message type refuses it already
                continue
            source.clock_callback(bad)  # rclpy's TimeSource raised ValueError here
        assert clock.now().nanoseconds == 12_000_000_500 and source.rejected >= 1
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
