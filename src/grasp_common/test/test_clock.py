"""CheckedTimeSource: a negative /clock is ignored, a good one sets the clock; it counts
what came and when, for a stalled clock's report."""

import contextlib

import rclpy
from rclpy.clock import ClockType
from rosgraph_msgs.msg import Clock

from grasp_common.clock import BackwardJumps, CheckedTimeSource


@contextlib.contextmanager
def checked_source(name):
    """A node's CheckedTimeSource, active, attached to a ROS-time clock: (source, clock)."""
    rclpy.init()
    try:
        node = rclpy.create_node(name)
        source = CheckedTimeSource(node=node)
        source.ros_time_is_active = True
        clock = rclpy.clock.Clock(clock_type=ClockType.ROS_TIME)
        source.attach_clock(clock)
        yield source, clock
        node.destroy_node()
    finally:
        rclpy.try_shutdown()


def test_impossible_clock_messages_are_ignored_and_good_ones_set_the_clock():
    with checked_source('clock_test') as (source, clock):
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


def test_guard_puts_a_checked_time_source_in_place_of_rclpys_on_sim_time_only():
    from rclpy.parameter import Parameter
    from rclpy.time_source import TimeSource

    from grasp_common.clock import guard

    rclpy.init()
    try:
        on = rclpy.create_node(
            'clock_guard_on', parameter_overrides=[Parameter('use_sim_time', value=True)]
        )
        off = rclpy.create_node('clock_guard_off')
        # the private path guard() relies on: rclpy keeps the node's time source here
        assert isinstance(on._time_source, TimeSource)
        source = guard(on)
        assert on._time_source is source and isinstance(source, CheckedTimeSource)
        assert source.ros_time_is_active and guard(on) is source  # a second call: the same
        # a node off sim time (or whose clock another source drives) is left as it is
        own = off._time_source
        assert guard(off) is own and not isinstance(own, CheckedTimeSource)
        # only the checked source takes /clock: a negative time is ignored on the node
        topics = {n: [s.topic_name for s in n.subscriptions] for n in (on, off)}
        assert topics[on].count('/clock') == 1 and '/clock' not in topics[off]
        good, bad = Clock(), Clock()
        good.clock.sec, bad.clock.sec = 7, -1
        on._time_source.clock_callback(good)
        on._time_source.clock_callback(bad)
        assert on.get_clock().now().nanoseconds == 7_000_000_000
        assert on._time_source.rejected == 1
        for node in (on, off):
            node.destroy_node()
    finally:
        rclpy.try_shutdown()


def test_a_stray_jump_backwards_is_held_back_and_a_restarted_clock_is_taken():
    jumps = BackwardJumps(threshold=1.0, confirm=3)
    s = 1_000_000_000
    assert jumps.accept(100 * s) and jumps.accept(int(100.5 * s))
    assert jumps.accept(int(99.8 * s))  # a small step back (within the threshold) passes
    assert not jumps.accept(5 * s)  # one stray message from an old timeline
    assert jumps.accept(101 * s) and jumps.last == 101 * s  # the clock went on
    # a restarted simulator: three messages in a row behind, running forwards
    assert not jumps.accept(0) and not jumps.accept(s // 100)
    assert jumps.accept(s // 50) and jumps.last == s // 50
    assert jumps.accept(s // 25)
    # behind but not running forwards among themselves: never taken
    assert jumps.accept(200 * s)
    assert not any(jumps.accept(t * s) for t in (9, 8, 7, 6, 5))
    assert jumps.last == 200 * s


def test_the_time_source_keeps_its_clock_on_a_jump_backwards():
    with checked_source('clock_jump_test') as (source, clock):
        for sec in (50, 2, 51):
            msg = Clock()
            msg.clock.sec = sec
            source.clock_callback(msg)
            if sec == 2:
                assert clock.now().nanoseconds == 50_000_000_000 and source.rejected == 1
        assert clock.now().nanoseconds == 51_000_000_000
