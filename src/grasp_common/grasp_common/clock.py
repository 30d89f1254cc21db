"""A /clock time source that ignores impossible clock messages instead of raising.

rclpy's TimeSource raises in its /clock callback on a negative time (Time.from_msg), which
ends the executor thread that spins it and with it the node; one bad message on /clock
stopped every node with use_sim_time. This one logs the message (throttled) and keeps
the clock where it was.
"""

from rclpy.time_source import TimeSource


class CheckedTimeSource(TimeSource):
    def __init__(self, *, node=None):
        super().__init__(node=node)
        self._logger = node.get_logger() if node is not None else None
        self.rejected = 0

    def clock_callback(self, msg):
        stamp = msg.clock
        if stamp.sec < 0 or not 0 <= stamp.nanosec < 1_000_000_000:
            self.rejected += 1
            if self._logger is not None:
                self._logger.warning(
                    f'/clock message rejected: {stamp.sec} s {stamp.nanosec} ns',
                    throttle_duration_sec=5.0,
                )
            return
        super().clock_callback(msg)
