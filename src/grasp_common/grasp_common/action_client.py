"""An rclpy ActionClient safe to use from one thread while a multi-threaded executor
spins it in others.

rclpy's ActionClient (Jazzy) sends a goal, cancel or result request first and registers
its sequence number afterwards, without a lock. When another executor thread takes the
response in between, it is dropped ("Ignoring unexpected goal response") and the future
never completes: seen here once in about fifty trials of a learning session, as a
move_hand_camera goal that "did not answer". This is ros2/rclpy#1123, fixed upstream by
ros2/rclpy#1308 (backported in #1519) but not in the pinned wheel. Sending and taking are
serialized here.
"""

import threading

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

    async def execute(self, taken_data):
        with (
            self._request_lock
        ):  # a request being sent is registered before its response is handled
            pass
        return await super().execute(taken_data)
