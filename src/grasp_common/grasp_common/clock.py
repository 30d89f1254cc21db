"""A /clock time source that ignores impossible clock messages instead of raising.

rclpy's TimeSource raises in its /clock callback on a negative time (Time.from_msg), which
ends the executor thread that spins it and with it the node; one bad message on /clock
stopped every node with use_sim_time. This one logs the message (throttled) and keeps
the clock where it was, holds back a stray jump backwards (:class:`BackwardJumps`), and
keeps what a stalled clock's report needs: how many messages came and when (steady time)
the last one did. :func:`guard` puts one in place of the
time source a node was made with (``node_main.run`` does it for every node it runs).
"""

import time

from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.time_source import CLOCK_TOPIC, TimeSource
from rosgraph_msgs.msg import Clock


class BackwardJumps:
    """Holds back a clock that jumps backwards by more than ``threshold`` (s): a stray
    message from an old timeline (a recording played beside the cell, a second simulator)
    would send every sim-time wait and stamp back. A new timeline is taken once ``confirm``
    messages in a row lie behind and run forwards among themselves (the simulator was
    restarted): a clock is never frozen for good. No rclpy."""

    def __init__(self, threshold=1.0, confirm=3):
        self.threshold, self.confirm = float(threshold), int(confirm)
        self.last = None  # ns of the last accepted time
        self._behind = []  # ns of the held-back messages in a row

    def accept(self, ns):
        """True when the time ``ns`` may set the clock."""
        if self.last is None or ns >= self.last - self.threshold * 1e9:
            self.last, self._behind = ns, []
            return True
        if self._behind and ns < self._behind[-1]:
            self._behind = []
        self._behind.append(ns)
        if len(self._behind) >= self.confirm:
            self.last, self._behind = ns, []
            return True
        return False


class CheckedTimeSource(TimeSource):
    """``topic``: the clock's topic as the owning node resolves it (a node made without the
    process's remappings, as the executor's intake is, would otherwise take /clock itself,
    not a fleet cell's /cell_K/clock). A jump backwards of more than ``jump_threshold`` s
    is held back (:class:`BackwardJumps`)."""

    def __init__(self, *, node=None, topic=CLOCK_TOPIC, jump_threshold=1.0):
        self._topic = topic
        super().__init__(node=node)
        self._logger = node.get_logger() if node is not None else None
        self._jumps = BackwardJumps(jump_threshold)
        self.rejected = 0
        self.received = 0  # /clock messages taken
        self.last_received = None  # time.monotonic() of the last one

    def stall_report(self):
        """Where the clock stands, for a wait that ran out of wall time: the number of
        /clock messages taken and how long ago (wall s) the last one came."""
        if self.last_received is None:
            return f'no /clock message on {self._topic} yet'
        return (
            f'{self.received} /clock messages on {self._topic}, the last '
            f'{time.monotonic() - self.last_received:.1f} s ago'
        )

    def ticking(self, within):
        """True when a /clock message came in the last ``within`` s of wall time."""
        return self.last_received is not None and time.monotonic() - self.last_received < within

    def _subscribe_to_clock_topic(self):
        # rclpy's, on ``topic`` instead of its fixed /clock, with the same QoS
        if self._clock_sub is None:
            node = self._get_node()
            if node is not None:
                self._clock_sub = node.create_subscription(
                    Clock,
                    self._topic,
                    self.clock_callback,
                    QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT),
                )

    def clock_callback(self, msg):
        self.received += 1
        self.last_received = time.monotonic()
        stamp = msg.clock
        if stamp.sec < 0 or not 0 <= stamp.nanosec < 1_000_000_000:
            self.rejected += 1
            if self._logger is not None:
                self._logger.warning(
                    f'/clock message rejected: {stamp.sec} s {stamp.nanosec} ns',
                    throttle_duration_sec=5.0,
                )
            return
        ns = stamp.sec * 1_000_000_000 + stamp.nanosec
        if not self._jumps.accept(ns):
            self.rejected += 1
            if self._logger is not None:
                self._logger.warning(
                    f'/clock message held back: {ns / 1e9:.3f} s, more than '
                    f'{self._jumps.threshold:g} s behind the clock '
                    f'({self._jumps.last / 1e9:.3f} s); taken as a new timeline after '
                    f'{self._jumps.confirm} such messages in a row',
                    throttle_duration_sec=5.0,
                )
            return
        super().clock_callback(msg)


def guard(node):
    """Give a node on sim time a :class:`CheckedTimeSource` in place of rclpy's own, on the
    node's clock; returns the node's time source. A node whose time source is not active
    takes no /clock and is left as it is: on wall time, or driven by another source (the
    executor's clock runs on its intake's, and attaching a source would switch it off).
    rclpy keeps a node's time source in the private ``Node._time_source`` and offers no
    other way to it: ``test_clock.py`` pins that path."""
    old = node._time_source
    if isinstance(old, CheckedTimeSource) or not old.ros_time_is_active:
        return old
    old.detach_node()
    source = CheckedTimeSource(node=node)
    source.attach_clock(node.get_clock())
    node._time_source = source
    return source
