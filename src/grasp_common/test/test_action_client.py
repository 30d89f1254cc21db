"""SafeActionClient.call_idempotent: a lost goal is sent again, a rejection is final, and
a server that never answers ends in TimeoutError."""

import threading

import pytest
import rclpy
from rclpy.action import ActionServer, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.task import Future

from grasp_common import node_main
from grasp_common.action_client import SafeActionClient
from grasp_msgs.action import GripperCommand


class LosingClient(SafeActionClient):
    """Drops its first ``lose`` goals on the floor, as DDS did once after discovery."""

    def __init__(self, *args, lose=1, **kwargs):
        self.lose = lose
        super().__init__(*args, **kwargs)

    def send_goal_async(self, *args, **kwargs):
        if self.lose > 0:
            self.lose -= 1
            return Future()  # never answered
        return super().send_goal_async(*args, **kwargs)


@pytest.fixture
def graph():
    rclpy.init()
    server_node = rclpy.create_node('idempotent_server')
    client_node = rclpy.create_node('idempotent_client')
    executed = []

    def execute(goal_handle):
        executed.append(goal_handle.request.command.position)
        goal_handle.succeed()
        return GripperCommand.Result(position=goal_handle.request.command.position)

    def accept(goal):
        ok = goal.command.position >= 0.0
        return GoalResponse.ACCEPT if ok else GoalResponse.REJECT

    server = ActionServer(
        server_node,
        GripperCommand,
        'idempotent',
        execute,
        goal_callback=accept,
        callback_group=ReentrantCallbackGroup(),
    )
    executor = MultiThreadedExecutor(num_threads=2)
    executor.add_node(server_node)
    executor.add_node(client_node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    yield client_node, executed
    executor.shutdown()
    spinner.join(timeout=10)
    server.destroy()
    node_main.destroy_node(client_node)
    node_main.destroy_node(server_node)
    rclpy.try_shutdown()


def goal(position):
    request = GripperCommand.Goal()
    request.command.position = position
    return request


def test_a_lost_goal_is_sent_again_and_answered(graph):
    node, executed = graph
    client = LosingClient(node, GripperCommand, 'idempotent', lose=2)
    assert client.wait_for_server(timeout_sec=30)
    response = client.call_idempotent(goal(0.04), timeout=60, resend_after=0.2)
    assert response is not None and response.result.position == pytest.approx(0.04)
    assert client.lose == 0 and executed == [pytest.approx(0.04)]


def test_a_rejected_goal_is_not_sent_again(graph):
    node, executed = graph
    client = SafeActionClient(node, GripperCommand, 'idempotent')
    assert client.wait_for_server(timeout_sec=30)
    assert client.call_idempotent(goal(-1.0), timeout=60, resend_after=30.0) is None
    assert executed == []


def test_goals_that_are_all_lost_end_in_a_timeout(graph):
    node, executed = graph
    client = LosingClient(node, GripperCommand, 'idempotent', lose=100)
    with pytest.raises(TimeoutError, match='no acceptance of'):
        client.call_idempotent(goal(0.04), timeout=0.6, resend_after=0.2)
    assert executed == [] and client.lose < 100 - 1  # sent more than once
