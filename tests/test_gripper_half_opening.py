"""A gripper whose GripperCommand position is half the finger opening (franka_gripper):
the simulator serves that meaning, the executor set to it still grasps with the openings
it plans, and the gripper's answers come back as openings."""

import os

import pytest
from rclpy.action import ActionClient
from sensor_msgs.msg import JointState

from grasp_bringup.testing import (
    EXECUTOR_NODE,
    PACED_SIM_NODE,
    ROOT,
    call_service,
    grasp_goal,
    running_cell,
    spin_until,
)
from grasp_msgs.action import ExecuteGrasp, GripperCommand
from grasp_msgs.msg import GraspPose2D, TrialPhase
from grasp_msgs.srv import GetObjectState, RemoveObject, SpawnObject

HALF = os.path.join(ROOT, 'tests', 'data', 'gripper_half_opening.yaml')


def with_half_opening(entry):
    return dict(entry, parameters=entry['parameters'] + [HALF])


@pytest.fixture(scope='module')
def cell(tmp_path_factory, ros_node):
    nodes = [with_half_opening(PACED_SIM_NODE), with_half_opening(EXECUTOR_NODE)]
    yield from running_cell(tmp_path_factory.mktemp('cell'), nodes, ros_node)


def result_of(node, client, goal, timeout=180.0):
    assert client.wait_for_server(timeout_sec=60.0)
    sent = client.send_goal_async(goal)
    assert spin_until(node, sent.done, 30.0)
    assert sent.result().accepted
    result = sent.result().get_result_async()
    assert spin_until(node, result.done, timeout)
    return result.result().result


def test_a_position_commands_twice_its_opening(cell, ros_node):
    gaps = []
    _sub = ros_node.create_subscription(
        JointState,
        'joint_states',
        lambda m: gaps.append(
            sum(p for n, p in zip(m.name, m.position, strict=True) if 'finger' in n)
        ),
        10,
    )
    client = ActionClient(ros_node, GripperCommand, 'gripper_controller/gripper_cmd')
    goal = GripperCommand.Goal()
    goal.command.position, goal.command.max_effort = 0.015, 10.0
    result = result_of(ros_node, client, goal)
    assert result.reached_goal and result.position == pytest.approx(0.015, abs=0.001)
    gaps.clear()
    assert spin_until(ros_node, lambda: len(gaps) > 2, 10.0)
    assert gaps[-1] == pytest.approx(0.03, abs=0.002)  # the fingers 30 mm apart


def test_the_executor_grasps_a_ledge_in_openings(cell, ros_node):
    spawn = ros_node.create_client(SpawnObject, 'sim/spawn_object')
    spawned = call_service(
        ros_node, spawn, SpawnObject.Request(name='ledge_3', pose=GraspPose2D(x=0.5))
    )
    assert spawned.success, spawned.message
    state = ros_node.create_client(GetObjectState, 'sim/get_object_state')
    assert state.wait_for_service(timeout_sec=30.0)
    held = {}

    def on_phase(msg):
        if msg.phase == TrialPhase.HOLD:
            future = state.call_async(GetObjectState.Request(object_id=spawned.object_id))
            future.add_done_callback(lambda f: held.update(state=f.result()))

    _sub = ros_node.create_subscription(TrialPhase, 'grasp_executor/phase', on_phase, 20)
    client = ActionClient(ros_node, ExecuteGrasp, 'execute_grasp')
    result = result_of(ros_node, client, grasp_goal(hold_time=0.3))
    assert result.result_code == ExecuteGrasp.Result.SUCCEEDED, result.message
    # the ledge's 20 mm between the fingers, as an opening (the driver said about 10 mm)
    assert result.stalled and 0.015 < result.closed_position < 0.03
    assert spin_until(ros_node, lambda: 'state' in held, 10.0)
    assert held['state'].pose.pose.position.z > 0.05 and not held['state'].touching_table
    remove = ros_node.create_client(RemoveObject, 'sim/remove_object')
    removed = call_service(ros_node, remove, RemoveObject.Request(object_id=spawned.object_id))
    assert removed.success
