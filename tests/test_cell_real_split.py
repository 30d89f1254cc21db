"""cell_real.yaml against "drivers" it knows only by name: the simulator runs alone in the
namespace /robot, as a real arm's drivers would under names of their own, and the real
cell's nodes reach it through their remappings and nothing else. A learn_grasp goal runs
through it. The simulator's ground-truth services live under /robot/sim/...: nothing of the
real cell could use them without a remapping, and none has one.

What the test changes in the description, and why: the remappings point at /robot/...
instead of a Franka's names; the parameters name the simulated Panda instead of an FR3;
the nodes that read the clock take /clock (the simulator's time runs faster than the wall,
and a real arm's drivers stamp with the wall clock the real cell runs on). The simulator's
gripper speaks the example's meaning of a GripperCommand position (half the opening, as
franka_gripper's), so the executor's conversion is on the path."""

import os
import threading
from pathlib import Path

import pytest
import yaml
from action_msgs.msg import GoalStatus
from rclpy.action import ActionClient

from grasp_bringup import cell_description, runner
from grasp_bringup.testing import (
    ROOT,
    SIM_NODE,
    call_idempotent,
    leave_graph,
    spin_until,
    write_cell,
)
from grasp_common.store import Store
from grasp_msgs.action import ExecuteGrasp, LearnGrasp
from grasp_msgs.srv import SpawnObject

REAL = os.path.join(ROOT, 'src', 'grasp_bringup', 'config', 'cell_real.yaml')
CLOCK_READERS = {'grasp_executor'}  # as in the default cell (tests/test_cell_clock.py)
DRIVERS = '/robot'


def real_cell_on_the_simulator(tmp_path):
    cell = yaml.safe_load(Path(REAL).read_text())
    panda = {
        'cell_monitor': {'expected_nodes': [n['name'] for n in cell['nodes']]},
        'grasp_executor': {
            'robot_description_file': '',  # the simulator's Panda
            'base_link': 'panda_link0',
            'tip_link': 'panda_grasptarget',
            'finger_joints': ['panda_finger_joint1', 'panda_finger_joint2'],
            'hand_camera.xyz': [0.07, 0.0, -0.105],  # where the simulator mounts its camera
            'hand_camera.rpy': [0.0, 0.0, 0.0],
            # the drivers' actions by name (no remapping reaches an action)
            'gripper_action': f'{DRIVERS}/gripper_controller/gripper_cmd',
            'trajectory_action': f'{DRIVERS}/arm_controller/follow_joint_trajectory',
        },
        'grasp_supervisor': {'camera_trigger': False},
    }
    params = tmp_path / 'panda_params.yaml'
    params.write_text(yaml.safe_dump({n: {'ros__parameters': p} for n, p in panda.items()}))
    names = {  # the cell's names -> the "drivers'" names
        'joint_states': 'joint_states',
        'force_torque_sensor_broadcaster/wrench': 'force_torque_sensor_broadcaster/wrench',
        'arm_controller/joint_trajectory': 'arm_controller/joint_trajectory',
        'hand_camera/image_raw': 'hand_camera/image_raw',
        'hand_camera/depth/image_raw': 'hand_camera/depth/image_raw',
        'hand_camera/camera_info': 'hand_camera/camera_info',
    }
    base = os.path.dirname(REAL)
    for node in cell['nodes']:
        node['parameters'] = [
            p if p.startswith('package://') else os.path.join(base, p)
            for p in node.get('parameters', [])
        ]
        node['parameters'].append(str(params))
        node['use_sim_time'] = node['name'] in CLOCK_READERS
        uses = set(node.get('remappings', {})) | (
            {'joint_states', 'force_torque_sensor_broadcaster/wrench'}
            if node['name'] in ('grasp_executor', 'self_valuation')
            else set()
        )
        node['remappings'] = {name: f'{DRIVERS}/{names[name]}' for name in uses}
    path = tmp_path / 'real_on_sim.yaml'
    path.write_text(yaml.safe_dump(cell))
    return str(path)


def drivers(tmp_path):
    """The simulator as the drivers: a streaming camera, and a gripper whose GripperCommand
    position means what the real cell's executor is told it means (franka_gripper's half
    opening in the example)."""
    real = yaml.safe_load(
        Path(os.path.join(os.path.dirname(REAL), 'cell_real_params.yaml')).read_text()
    )
    meaning = real['grasp_executor']['ros__parameters'].get('gripper.command_position', 'opening')
    streaming = tmp_path / 'sim_streaming.yaml'
    streaming.write_text(
        yaml.safe_dump(
            {
                '/**': {
                    'ros__parameters': {
                        'hand_camera.rate': 5.0,
                        'gripper.command_position': meaning,
                    }
                }
            }
        )
    )
    sim = dict(SIM_NODE, parameters=SIM_NODE['parameters'] + [str(streaming)])
    directory = tmp_path / 'drivers'
    directory.mkdir()
    return write_cell(directory, [sim], namespace=DRIVERS)


@pytest.mark.slow
def test_the_real_cell_learns_through_its_remappings_alone(tmp_path, probe):
    node = probe
    cells, threads = [], []
    try:
        store = str(tmp_path / 'cell.db')
        for path in (drivers(tmp_path), real_cell_on_the_simulator(tmp_path)):
            cell = runner.Cell(cell_description.load(path), env=dict(os.environ, CELL_STORE=store))
            cells.append(cell)
            threads.append(threading.Thread(target=cell.run, daemon=True))
            threads[-1].start()
        spawn = node.create_client(SpawnObject, f'{DRIVERS}/sim/spawn_object')
        spawned = call_idempotent(
            node, spawn, SpawnObject.Request(name='ledge_3', random_pose=True)
        )
        assert spawned.success, spawned.message
        client = ActionClient(node, LearnGrasp, 'learn_grasp')
        assert client.wait_for_server(timeout_sec=60.0)
        goal = LearnGrasp.Goal(object_name='ledge_3', strategy='zhang', steps_max=2)
        sent = client.send_goal_async(goal)
        assert spin_until(node, sent.done, 30.0) and sent.result().accepted
        result = sent.result().get_result_async()
        assert spin_until(node, result.done, 240.0), 'the goal did not end'
        answer = result.result().result
        assert answer.trials >= 1 and answer.best_trial >= 1, answer.message
        # the trials ran through the drivers: a motion the arm or gripper never got aborts
        # (GRIPPER_TIMEOUT, TRAJECTORY_TIMEOUT) and is still a trial
        ran = [t['executor_result'] for t in Store(store).trials('ledge_3')]
        assert ExecuteGrasp.Result.SUCCEEDED in ran, ran
        # a goal cancelled while it learns ends CANCELED with its trials committed and
        # counted in the result (issue 44: it ended SUCCEEDED)
        sent = client.send_goal_async(
            LearnGrasp.Goal(object_name='ledge_3', strategy='zhang', steps_max=30)
        )
        assert spin_until(node, sent.done, 30.0) and sent.result().accepted
        spin_until(node, lambda: False, 0.3)
        # one goal at a time: a second one sent while the first runs is rejected at once
        second = client.send_goal_async(LearnGrasp.Goal(object_name='ledge_3', steps_max=1))
        assert spin_until(node, second.done, 30.0) and not second.result().accepted
        cancel = sent.result().cancel_goal_async()
        assert spin_until(node, cancel.done, 30.0) and cancel.result().goals_canceling
        result = sent.result().get_result_async()
        assert spin_until(node, result.done, 240.0), 'the cancelled goal did not end'
        assert result.result().status == GoalStatus.STATUS_CANCELED
        answer = result.result().result
        assert answer.trials < 30 and answer.message.startswith('canceled after')
        assert len(Store(store).trials('ledge_3')) == len(ran) + answer.trials
        assert all(c.process.poll() is None for cell in cells for c in cell.children)
    finally:
        leave_graph(node)  # before the cells' nodes leave (testing.leave_graph)
        for cell in cells:
            cell.request_stop('test over')
        for thread in threads:
            thread.join(30.0)
