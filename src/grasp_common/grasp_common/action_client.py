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
        sent = []

        def send():
            sent.append(self.send_goal_async(goal))
            return sent[-1]

        def decide(handles, unanswered):
            accepted = [h for h in handles if h.accepted]
            if accepted:
                return True, accepted[0]
            return unanswered == 0 and not retry_rejected, None  # every copy rejected

        try:
            handle = first_answer(send, deadline, resend_after, decide)
        except TimeoutError:
            rejected = sum(f.done() for f in sent)
            raise TimeoutError(
                f'no acceptance of {len(sent)} goals ({rejected} rejected)'
            ) from None
        if handle is None:
            return None
        cancel_other_copies(sent, handle)
        return first_answer(handle.get_result_async, deadline, resend_after)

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


def first_answer(send, deadline, resend_after, decide=None):
    """The first answer to any of the requests ``send()`` makes, one now and one more each
    ``resend_after`` s without an answer, until ``deadline`` (time.monotonic); TimeoutError
    after it. ``decide(answers, unanswered)``, given the answers so far and the number of
    requests still unanswered, returns ``(True, value)`` to end with ``value`` or
    ``(False, None)`` to wait on; without it, the first answer ends."""
    answered = threading.Event()
    futures = []
    while True:
        future = send()
        future.add_done_callback(lambda _f: answered.set())
        futures.append(future)
        while answered.wait(max(0.0, min(resend_after, deadline - time.monotonic()))):
            answered.clear()
            answers = [f.result() for f in futures if f.done()]
            if decide is None:
                return answers[0]
            done, value = decide(answers, len(futures) - len(answers))
            if done:
                return value
        if time.monotonic() >= deadline:
            raise TimeoutError(f'no answer to {len(futures)} requests')
