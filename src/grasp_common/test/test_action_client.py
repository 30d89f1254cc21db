"""SafeActionClient.call_idempotent: a lost goal is sent again, a rejection is final
(or waited out, for a server that rejects only while busy), copies accepted late are
cancelled, and a server that never answers ends in TimeoutError."""

import threading

import pytest
import rclpy
from rclpy.action import ActionServer, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.task import Future

from grasp_common import node_main
from grasp_common.action_client import SafeActionClient, cancel_other_copies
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
    busy = threading.Event()

    def execute(goal_handle):
        executed.append(goal_handle.request.command.position)
        goal_handle.succeed()
        return GripperCommand.Result(position=goal_handle.request.command.position)

    def accept(goal):
        ok = goal.command.position >= 0.0 and not busy.is_set()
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
    client_node.busy = busy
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


def test_with_retry_rejected_a_busy_server_is_waited_for(graph):
    node, executed = graph
    client = SafeActionClient(node, GripperCommand, 'idempotent')
    assert client.wait_for_server(timeout_sec=30)
    node.busy.set()
    answers = []
    caller = threading.Thread(
        target=lambda: answers.append(
            client.call_idempotent(goal(0.02), timeout=60, resend_after=0.1, retry_rejected=True)
        )
    )
    caller.start()
    caller.join(timeout=1.0)
    assert caller.is_alive() and executed == []  # rejected, sent again, still waiting
    node.busy.clear()
    caller.join(timeout=60)
    assert answers and answers[0].result.position == pytest.approx(0.02)
    assert executed == [pytest.approx(0.02)]


def test_a_busy_server_ends_in_a_timeout_that_counts_the_rejections(graph):
    node, executed = graph
    client = SafeActionClient(node, GripperCommand, 'idempotent')
    assert client.wait_for_server(timeout_sec=30)
    node.busy.set()
    with pytest.raises(TimeoutError, match=r'no acceptance of (\d+) goals \(\1 rejected\)'):
        client.call_idempotent(goal(0.02), timeout=0.6, resend_after=0.1, retry_rejected=True)
    assert executed == []


class Handle:
    def __init__(self, accepted):
        self.accepted, self.cancelled = accepted, 0

    def cancel_goal_async(self):
        self.cancelled += 1


def test_copies_accepted_besides_the_chosen_one_are_cancelled_also_when_late():
    chosen, other, rejected, late = Handle(True), Handle(True), Handle(False), Handle(True)
    futures = [Future() for _ in range(4)]
    for future, handle in zip(futures[:3], (chosen, other, rejected), strict=True):
        future.set_result(handle)
    cancel_other_copies(futures, chosen)
    assert (chosen.cancelled, other.cancelled, rejected.cancelled, late.cancelled) == (0, 1, 0, 0)
    futures[3].set_result(late)  # its acceptance came after the answer
    assert late.cancelled == 1 and chosen.cancelled == 0
