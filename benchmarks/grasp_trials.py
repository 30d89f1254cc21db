"""Trials per second: full grasp trials through the ROS graph vs the same motions in one
plain pybullet process.  Run: ./cell bench grasp_trials [--trials N]

A trial: view the object from the hand camera (one image), grasp, lift, hold, put it
down, view it again (one image) -- what a learner's trial needs.
"""

import argparse
import math
import os
import threading
import time

import rclpy
from ament_index_python.packages import get_package_share_directory
from rclpy.action import ActionClient
from sensor_msgs.msg import Image
from std_srvs.srv import Trigger

from grasp_bringup import cell_description, runner
from grasp_bringup.testing import EXECUTOR_NODE, SIM_NODE, call_service, grasp_goal, spin_until
from grasp_executor.arm_kinematics import ArmKinematics
from grasp_executor.grasp_plan import CameraMount
from grasp_msgs.action import ExecuteGrasp, MoveHandCamera
from grasp_msgs.msg import GraspPose2D
from grasp_msgs.srv import ResetObject, SpawnObject
from grasp_sim.cell_sim import PANDA_URDF, CellSim, SimConfig
from grasp_sim.in_process_trial import InProcessTrial

CATALOG = os.path.join(get_package_share_directory('grasp_sim'), 'objects', 'catalog.yaml')
POSE = (0.5, 0.0, 0.0)


def action(node, client, goal):
    sent = client.send_goal_async(goal)
    spin_until(node, sent.done, 60.0)
    result = sent.result().get_result_async()
    spin_until(node, result.done, 300.0)
    return result.result().result


def with_parameters(tmp, node, values):
    """``node`` with a parameter file of ``values`` appended."""
    import yaml

    override = os.path.join(tmp, f'{node["name"]}_override.yaml')
    with open(override, 'w') as out:
        yaml.safe_dump({'/**': {'ros__parameters': values}}, out)
    return dict(node, parameters=node['parameters'] + [override])


def ros_trials(count, real_time_factor=None, arm_command='topic'):
    import tempfile

    import yaml

    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, 'cell.yaml')
        sim = dict(SIM_NODE)
        if real_time_factor is not None:
            sim = with_parameters(tmp, sim, {'real_time_factor': real_time_factor})
        executor = with_parameters(tmp, EXECUTOR_NODE, {'arm_command': arm_command})
        with open(path, 'w') as out:
            yaml.safe_dump({'nodes': [sim, executor]}, out)
        cell = runner.Cell(cell_description.load(path), output=open(os.devnull, 'wb'))  # noqa: SIM115 (the cell writes its output there for its life)
        thread = threading.Thread(target=cell.run, daemon=True)
        thread.start()
        rclpy.init()
        node = rclpy.create_node('bench_grasp_trials')
        images = []
        node.create_subscription(
            Image, 'hand_camera/image_raw', lambda m: images.append(m.header.stamp), 5
        )
        spawn = node.create_client(SpawnObject, 'sim/spawn_object')
        reset = node.create_client(ResetObject, 'sim/reset_object')
        object_id = call_service(
            node,
            spawn,
            SpawnObject.Request(
                name='ledge_3', pose=GraspPose2D(x=POSE[0], y=POSE[1], yaw=POSE[2])
            ),
        ).object_id
        trigger = node.create_client(Trigger, 'hand_camera/trigger')
        camera = ActionClient(node, MoveHandCamera, 'move_hand_camera')
        grasp = ActionClient(node, ExecuteGrasp, 'execute_grasp')
        camera.wait_for_server(timeout_sec=60)
        grasp.wait_for_server(timeout_sec=60)
        view = MoveHandCamera.Goal(height=0.40)
        view.view.x, view.view.y = POSE[0], POSE[1]
        action(node, camera, view)  # warm-up: first motion from home
        start, outcomes, stamps = time.monotonic(), [], []
        for k in range(count):
            # a trial_id of its own: the executor answers a goal equal to one it ran under
            # the same id from its record, without moving
            goal = grasp_goal(POSE[0], POSE[1], math.pi / 2, trial_id=f'bench-{k}')
            call_service(
                node,
                reset,
                ResetObject.Request(
                    object_id=object_id, pose=GraspPose2D(x=POSE[0], y=POSE[1], yaw=POSE[2])
                ),
            )
            for step in (view, goal, view):
                result = action(node, camera if step is view else grasp, step)
                if step is goal:
                    outcomes.append((result.result_code, result.stalled))
                if step is view:
                    seen = len(images)
                    call_service(node, trigger, Trigger.Request())
                    spin_until(node, lambda seen=seen: len(images) > seen, 10.0)
                    stamps.append(images[-1].sec + 1e-9 * images[-1].nanosec)
        elapsed = time.monotonic() - start
        node.destroy_node()
        rclpy.try_shutdown()
        cell.request_stop()
        thread.join(30)
        # sim time per trial: from one trial's first view to the next trial's (one reset
        # between them); with one trial, its two views
        first = stamps[::2]
        per_trial = (first[-1] - first[0]) / (count - 1) if count > 1 else stamps[-1] - stamps[0]
        return count / elapsed, per_trial, outcomes


def in_process_trials(count):
    sim = CellSim(SimConfig(catalog_file=CATALOG))
    kinematics = ArmKinematics(PANDA_URDF, 'panda_link0', 'panda_grasptarget')
    object_id = sim.spawn('ledge_3', POSE)
    driver = InProcessTrial(sim, kinematics, object_id)
    mount = CameraMount(sim.config.hand_camera_xyz, sim.config.hand_camera_rpy)
    view = kinematics.inverse(
        *mount.tool_pose_for_view(POSE[0], POSE[1], 0.40, 0.0), sim.arm_positions()
    )
    driver.move(view)
    start = time.monotonic()
    for _ in range(count):
        sim.place(object_id, POSE)
        driver.move(view)
        sim.render_hand_camera()
        driver.run(POSE[0], POSE[1], math.pi / 2)
        driver.move(view)
        sim.render_hand_camera()
    elapsed = time.monotonic() - start
    sim_seconds = sim.time
    sim.close()
    return count / elapsed, sim_seconds


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('--trials', type=int, default=5)
    parser.add_argument(
        '--real-time-factor',
        type=float,
        default=None,
        help="the simulator's pacing (sim s per wall s; 0: as fast as it can); default: "
        "sim.yaml's",
    )
    parser.add_argument(
        '--arm-command',
        choices=('topic', 'action'),
        default='topic',
        help="the executor's arm_command: joint_trajectory_controller's topic or its "
        'FollowJointTrajectory action',
    )
    args = parser.parse_args()
    plain, sim_seconds = in_process_trials(args.trials)
    graph, graph_sim_seconds, outcomes = ros_trials(
        args.trials, args.real_time_factor, args.arm_command
    )
    print(
        f'grasp trials (view, grasp, view) on ledge_3, {args.trials} each '
        f'(arm_command {args.arm_command}):'
    )
    print(f'  plain pybullet process : {plain:6.3f} trials/s')
    print(f'  through the ROS graph  : {graph:6.3f} trials/s')
    print(f'  ratio graph / plain    : {graph / plain:6.3f}')
    print(f'  sim time per plain trial: {sim_seconds / args.trials:.1f} s')
    print(f'  sim time per graph trial: {graph_sim_seconds:.1f} s')
    print(f'  graph grasps (result code, stalled): {outcomes}')


if __name__ == '__main__':
    main()
