"""A node spun by hand, one ``spin_once`` at a time, until something happens, and a service
call made that way: for the jobs and the tests that drive a cell from one thread. (A
client looping on ``rclpy.spin_until_future_complete`` slows with every call.)"""

import time


def spin_until(node, predicate, timeout):
    """Spin ``node`` until ``predicate()`` is true or ``timeout`` s of wall time passed;
    the predicate's last value."""
    import rclpy

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        rclpy.spin_once(node, timeout_sec=0.05)
    return predicate()


def call_service(node, client, request, timeout=30.0):
    """The response to ``request``; RuntimeError when the service does not show within
    ``timeout`` s or does not answer within as many more."""
    if not client.wait_for_service(timeout_sec=timeout):
        raise RuntimeError(f'{client.srv_name} not available')
    future = client.call_async(request)
    if not spin_until(node, future.done, timeout):
        raise RuntimeError(f'{client.srv_name} did not answer')
    return future.result()
