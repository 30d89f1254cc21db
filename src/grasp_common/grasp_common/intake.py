"""High-rate subscriptions taken without an rclpy executor.

rclpy's executors rebuild their wait set in Python and run every message through tasks
and callback-group checks, which for a 100 Hz stream costs more CPU than the message
(``./cell bench executor_intake``; figures in docs/results/profile/). A ``PollingIntake``
takes the messages of its subscriptions itself (``Subscription.handle.take_message``,
what the executors call), all that has come at each look, and sleeps between looks that
found nothing: ``period`` after a look that found some, twice as long after each empty
one up to ``idle_period`` (an idle stream costs little, a running one waits at most
``period``). Callbacks take the message only (no MessageInfo).
"""

import time


class PollingIntake:
    """Takes the messages of ``subscriptions`` (rclpy Subscriptions, each with its callback)
    in the thread that calls ``run``; no executor may spin their node."""

    def __init__(self, subscriptions, period=0.001, idle_period=0.016, on_look=None):
        self.subscriptions = list(subscriptions)
        self.period, self.idle_period = period, idle_period
        self.on_look = on_look  # called at every look (a heartbeat)

    def take_all(self):
        """Run the callback of every message that has come; the number taken."""
        taken = 0
        for sub in self.subscriptions:
            while True:
                with sub.handle:
                    info = sub.handle.take_message(sub.msg_type, sub.raw)
                if info is None:
                    break
                sub.callback(info[0])
                taken += 1
        return taken

    def run(self, ok):
        """Look until ``ok()`` is false."""
        wait = self.period
        while ok():
            if self.on_look is not None:
                self.on_look()
            if self.take_all():
                wait = self.period
            else:
                time.sleep(wait)
                wait = min(2 * wait, self.idle_period)
