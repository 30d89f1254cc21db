"""An rclpy ActionClient safe to use from one thread while a multi-threaded executor
spins it in others.

rclpy's ActionClient (Jazzy) sends a goal, cancel or result request first and registers
its sequence number afterwards, without a lock. When another executor thread takes the
response in between, it is dropped ("Ignoring unexpected goal response") and the future
never completes: seen here once in about fifty trials of a learning session, as a
move_hand_camera goal that "did not answer". This is ros2/rclpy#1123, fixed upstream by
ros2/rclpy#1308 (backported in #1519) but not in the pinned wheel. Sending and taking are
serialized here.

A goal sent just after discovery can still be lost on a loaded machine (in fleet tests a
first move_hand_camera goal, and later a first execute_grasp goal, never got their
acceptance within 120 s): ``call_idempotent`` sends a goal that may safely run twice again
when its acceptance (or its result) is late.
"""

import threading
import time

from rclpy.action import ActionClient


class SafeActionClient(ActionClient):
    def __init__(self, *args, **kwargs):
        self._request_lock = threading.RLock()
        super().__init__(*args, **kwargs)

    def send_goal_async(self, *args, **kwargs):
        with self._request_lock:
            return super().send_goal_async(*args, **kwargs)

    def _cancel_goal_async(self, *args, **kwargs):
        with self._request_lock:
            return super()._cancel_goal_async(*args, **kwargs)

    def _get_result_async(self, *args, **kwargs):
        with self._request_lock:
            return super()._get_result_async(*args, **kwargs)

    def call_idempotent(self, goal, timeout, resend_after=5.0, retry_rejected=False):
        """Send ``goal`` and wait (wall time) for its result: the GetResult response, or
        None when the goal was rejected. Only for goals that may run twice (a move to a
        pose, a grasp its server runs once per trial_id): a goal whose acceptance has not
        come within ``resend_after`` s is sent again, and so is a result request; a
        rejection while an earlier copy is unanswered (it may be the one running) is waited
        out, and with ``retry_rejected`` (a server that rejects only while busy) every
        rejection is. Copies accepted besides the one answered are cancelled. TimeoutError
        after ``timeout`` s."""
        deadline = time.monotonic() + timeout
        answered = threading.Event()
        sent = []
        while True:
            future = self.send_goal_async(goal)
            future.add_done_callback(lambda _f: answered.set())
            sent.append(future)
            while answered.wait(max(0.0, min(resend_after, deadline - time.monotonic()))):
                answered.clear()
                handles = [f.result() for f in sent if f.done()]
                accepted = [h for h in handles if h.accepted]
                if accepted:
                    cancel_other_copies(sent, accepted[0])
                    return first_answer(accepted[0].get_result_async, deadline, resend_after)
                if len(handles) == len(sent) and not retry_rejected:
                    return None
            if time.monotonic() >= deadline:
                rejected = sum(f.done() for f in sent)
                raise TimeoutError(f'no acceptance of {len(sent)} goals ({rejected} rejected)')

    async def execute(self, taken_data):
        with (
            self._request_lock
        ):  # a request being sent is registered before its response is handled
            pass
        return await super().execute(taken_data)


def cancel_other_copies(futures, chosen):
    """Cancel every goal that ``futures`` (send_goal_async futures) get accepted, now or
    later, except ``chosen``: a copy accepted late must not keep its server busy."""

    def cancel(future):
        handle = future.result() if future.exception() is None else None
        if handle is not None and handle is not chosen and handle.accepted:
            handle.cancel_goal_async()

    for future in futures:
        future.add_done_callback(cancel)


def first_answer(send, deadline, resend_after):
    """The first answer to any of the requests ``send()`` makes, one now and one more each
    ``resend_after`` s without an answer, until ``deadline`` (time.monotonic)."""
    answered = threading.Event()
    futures = []
    while True:
        future = send()
        future.add_done_callback(lambda _f: answered.set())
        futures.append(future)
        left = deadline - time.monotonic()
        if answered.wait(max(0.0, min(resend_after, left))):
            return next(f for f in futures if f.done()).result()
        if left <= resend_after:
            raise TimeoutError(f'no answer to {len(futures)} requests')
