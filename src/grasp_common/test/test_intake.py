"""PollingIntake: every message published is taken once, in order, by the thread that
looks; run() beats at every look and ends when told."""

import threading
import time

import rclpy
from rosgraph_msgs.msg import Clock

from grasp_common.intake import PollingIntake


def stamped(k):
    msg = Clock()
    msg.clock.sec = k
    return msg


def test_every_message_is_taken_once_in_order_and_run_ends_when_told():
    rclpy.init()
    try:
        node = rclpy.create_node('intake_test')
        got = []
        sub = node.create_subscription(
            Clock, 'intake_test', lambda m: got.append(m.clock.sec), 100
        )
        pub = node.create_publisher(Clock, 'intake_test', 100)
        deadline = time.monotonic() + 30.0
        while pub.get_subscription_count() < 1 and time.monotonic() < deadline:
            time.sleep(0.01)
        intake = PollingIntake([sub])
        for k in range(50):
            pub.publish(stamped(k))
        while len(got) < 50 and time.monotonic() < deadline:
            intake.take_all()
            time.sleep(0.001)
        assert got == list(range(50))
        assert intake.take_all() == 0  # nothing is taken twice

        looks, stop = [], threading.Event()
        intake.on_look = lambda: looks.append(1)
        thread = threading.Thread(target=intake.run, args=(lambda: not stop.is_set(),))
        thread.start()
        pub.publish(stamped(50))
        while len(got) < 51 and time.monotonic() < deadline:
            time.sleep(0.001)
        stop.set()
        thread.join(10.0)
        assert not thread.is_alive() and got[-1] == 50 and looks
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
