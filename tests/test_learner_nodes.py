"""The learner nodes through their services: learning steps are committed before the
answer, a SIGKILLed learner restarts where it was, bad requests are rejected."""

import math
import os
import signal
import threading

import numpy as np
import pytest

from grasp_bringup import cell_description, runner
from grasp_bringup.testing import (
    ORIENTATION_NODE,
    POSITION_NODE,
    call_service,
    leave_graph,
    spin_until,
    write_cell,
)
from grasp_common.store import Store
from grasp_msgs.srv import CreateLearner, LearnTransition, SelectAction

STATE = [0.022, 1.4, 1.5, 1.5, 1.3]


def start(tmp_path, store, node):
    cell = runner.Cell(
        cell_description.load(write_cell(tmp_path, [ORIENTATION_NODE, POSITION_NODE])),
        env=dict(os.environ, CELL_STORE=store),
    )
    outcome = {}
    thread = threading.Thread(target=lambda: outcome.update(result=cell.run()), daemon=True)
    thread.start()
    # endpoints of learners from an earlier cell linger in discovery until their lease
    # ends, and a request sent to them is lost: wait until these learners answer
    for service, learner_id, state in (
        ('orientation_learner/select_action', '', STATE),
        ('position_learner/select_action', 'probe', [0.0, 0.0]),
    ):
        probe = node.create_client(SelectAction, service)
        for _ in range(15):
            assert not outcome, f'the learners died: {outcome}'
            probe.wait_for_service(timeout_sec=2.0)
            future = probe.call_async(SelectAction.Request(learner_id=learner_id, state=state))
            if spin_until(node, future.done, 2.0):
                break
    return cell, thread, outcome


def teach(node, client, learner_id, state, count):
    select = node.create_client(SelectAction, client.replace('/learn', '/select_action'))
    learn = node.create_client(LearnTransition, client)
    for k in range(count):
        action = call_service(
            node, select, SelectAction.Request(learner_id=learner_id, state=state)
        ).action
        response = call_service(
            node,
            learn,
            LearnTransition.Request(
                learner_id=learner_id,
                state=state,
                action=list(action),
                reward=-0.1 * (k + 1),
                next_state=state,
                next_action=list(action),
                terminal=(k == count - 1),
            ),
        )
        assert response.success, response.message
    return response


def test_a_killed_learner_loses_no_committed_step(ros_node, tmp_path):
    store_path = str(tmp_path / 'cell.db')
    cell, thread, outcome = start(tmp_path, store_path, ros_node)
    response = teach(ros_node, 'orientation_learner/learn', '', STATE, 5)
    assert response.message == 'step 5 committed'
    created = call_service(
        ros_node,
        ros_node.create_client(CreateLearner, 'position_learner/create'),
        CreateLearner.Request(learner_id='ledge'),
    )
    assert created.success
    teach(ros_node, 'position_learner/learn', 'ledge', [0.01, 0.004], 3)
    weights = Store(store_path).load_learner('orientation')[2]
    orientation = [c for c in cell.children if c.name == 'orientation_learner'][0]
    os.kill(orientation.process.pid, signal.SIGKILL)
    thread.join(60.0)
    assert (
        outcome['result'][0] == 1
        and "'orientation_learner' exited with code -9" in outcome['result'][1]
    )
    saved = Store(store_path).load_learner('orientation')
    assert saved[4] == 5 and np.array_equal(saved[2], weights)
    cell, thread, outcome = start(tmp_path, store_path, ros_node)
    try:
        response = teach(ros_node, 'orientation_learner/learn', '', STATE, 1)
        assert response.message == 'step 6 committed'
        copy = call_service(
            ros_node,
            ros_node.create_client(CreateLearner, 'position_learner/create'),
            CreateLearner.Request(learner_id='ledge_b', copy_from='ledge'),
        )
        assert copy.success and 'copied' in copy.message
        assert np.array_equal(
            Store(store_path).load_learner('ledge_b')[2],
            Store(store_path).load_learner('ledge')[2],
        )
    finally:
        cell.request_stop('test over')
        thread.join(30.0)


@pytest.fixture(scope='module')
def learners(tmp_path_factory, ros_node):
    directory = tmp_path_factory.mktemp('learners')
    cell, thread, _ = start(directory, str(directory / 'cell.db'), ros_node)
    yield cell
    leave_graph(ros_node)  # the module's tests are over: the probe leaves first
    cell.request_stop('tests over')
    thread.join(30.0)


@pytest.mark.parametrize(
    'service, request_fields, message',
    [
        (
            'position_learner/select_action',
            dict(learner_id='nobody', state=[0.0, 0.0]),
            "no position learner 'nobody'",
        ),
        (
            'orientation_learner/select_action',
            dict(state=[0.0, 1.0]),
            'state must be 5 finite numbers',
        ),
        (
            'orientation_learner/select_action',
            dict(state=[math.nan] * 5),
            'state must be 5 finite numbers',
        ),
    ],
)
def test_bad_requests_are_rejected(ros_node, learners, service, request_fields, message):
    client = ros_node.create_client(SelectAction, service)
    response = call_service(ros_node, client, SelectAction.Request(**request_fields))
    assert not response.success and message in response.message
    learn = ros_node.create_client(LearnTransition, 'orientation_learner/learn')
    bad = call_service(
        ros_node,
        learn,
        LearnTransition.Request(state=STATE, action=[0.0], reward=math.inf, terminal=True),
    )
    assert not bad.success and 'reward must be finite' in bad.message
    assert all(code is None for code in learners.exit_codes().values())


def test_an_impossible_clock_is_rejected_and_the_learners_keep_answering(ros_node, learners):
    # issue 44: one /clock of sec = -1 killed a learner started alone on sim time (rclpy's
    # TimeSource raised in its callback); node_main gives every node a checked one
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rosgraph_msgs.msg import Clock

    qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)
    publisher = ros_node.create_publisher(Clock, '/clock', qos)
    # both learners run on sim time here (the cell's default): both take /clock
    assert spin_until(ros_node, lambda: publisher.get_subscription_count() >= 2, 30.0)
    bad, good = Clock(), Clock()
    bad.clock.sec, good.clock.sec = -1, 5
    for message in (bad, good, bad, bad):
        publisher.publish(message)
        spin_until(ros_node, lambda: False, 0.2)
    assert all(code is None for code in learners.exit_codes().values())
    orientation = ros_node.create_client(SelectAction, 'orientation_learner/select_action')
    assert call_service(ros_node, orientation, SelectAction.Request(state=STATE)).success
    position = ros_node.create_client(SelectAction, 'position_learner/select_action')
    answer = call_service(ros_node, position, SelectAction.Request(learner_id='nobody'))
    assert "no position learner 'nobody'" in answer.message  # it answers: it is alive
    ros_node.destroy_publisher(publisher)
