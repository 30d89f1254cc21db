"""Helpers of the cross-package tests and the benchmarks: spinning, service calls, cell
commands, cell files and node specs (an installed module, so that both import it)."""

import itertools
import math
import os
import subprocess

from grasp_bringup.graph_calls import call_service, spin_until

ROOT = os.environ.get('CELL_ROOT', os.getcwd())  # the repository: ./cell runs from there
CELL = os.path.join(ROOT, 'cell')


def action_type(name):
    """The class of the driver action ``name`` (GripperCommand, FollowJointTrajectory) that
    the cell's nodes speak by default (their *_action_type parameters, auto): control_msgs'
    where it is installed, grasp_msgs' mirror otherwise."""
    from grasp_common import interfaces

    return interfaces.action_type(name)[0]


def action_message(action, name):
    """The message ``name`` of the package that the action class ``action`` comes from (a
    FollowJointTrajectory goal's JointTolerance: control_msgs' or the mirror's)."""
    import importlib

    return getattr(importlib.import_module(action.__module__.split('.')[0] + '.msg'), name)


def spawn_object(node, name, x=0.5, y=0.0, yaw=0.0):
    """Spawn ``name`` at rest at (x, y, yaw) through ``sim/spawn_object``; its id."""
    from grasp_msgs.msg import GraspPose2D
    from grasp_msgs.srv import SpawnObject

    client = node.create_client(SpawnObject, 'sim/spawn_object')
    request = SpawnObject.Request(name=name, pose=GraspPose2D(x=x, y=y, yaw=yaw))
    response = call_service(node, client, request)
    assert response.success, response.message
    return response.object_id


def remove_object(node, object_id):
    from grasp_msgs.srv import RemoveObject

    client = node.create_client(RemoveObject, 'sim/remove_object')
    assert call_service(node, client, RemoveObject.Request(object_id=object_id)).success


def run_goal(node, client, goal, on_feedback=None, timeout=180.0):
    """Send an action goal, which must be accepted, and wait for its end: (the goal's
    handle, the GetResult response: ``.status``, ``.result``)."""
    assert client.wait_for_server(timeout_sec=60.0), f'no server for {client}'
    sent = client.send_goal_async(goal, feedback_callback=on_feedback)
    assert spin_until(node, sent.done, 30.0), 'the goal was not answered'
    handle = sent.result()
    assert handle.accepted, 'the goal was rejected'
    result = handle.get_result_async()
    assert spin_until(node, result.done, timeout), 'the goal did not end'
    return handle, result.result()


_TRIALS = itertools.count()


def grasp_goal(x=0.5, y=0.0, yaw=math.pi / 2, trial_id=None, **fields):
    """An ``execute_grasp`` goal across a flat part lying at ``(x, y)`` on the table: the
    heights and force of the cell's default trial; ``fields`` set other goal fields. Each
    goal has a trial_id of its own unless one is given (a goal equal to one run under its
    id gets that result again)."""
    from grasp_msgs.action import ExecuteGrasp

    goal = ExecuteGrasp.Goal(
        trial_id=f'test-{next(_TRIALS)}' if trial_id is None else trial_id,
        approach_height=0.10,
        grasp_height=0.012,
        gripper_force=20.0,
        lift_height=0.10,
        hold_time=1.0,
    )
    goal.grasp.header.frame_id, goal.grasp.x, goal.grasp.y, goal.grasp.yaw = 'table', x, y, yaw
    for key, value in fields.items():
        setattr(goal, key, value)
    return goal


def run_cell_command(*args, timeout=120):
    """Run ``./cell ARGS`` and return the CompletedProcess (text, both streams)."""
    return subprocess.run(
        [CELL, *args], capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL
    )


def write_cell(tmp_path, nodes, namespace=''):
    """Write a cell description whose parameter files are the installed defaults."""
    import yaml

    path = tmp_path / 'cell.yaml'
    path.write_text(yaml.safe_dump({'namespace': namespace, 'nodes': nodes}))
    return str(path)


SIM_NODE = {
    'name': 'sim',
    'package': 'grasp_sim',
    'executable': 'sim_node',
    'parameters': ['package://grasp_sim/config/sim.yaml'],
    'use_sim_time': False,
}
MONITOR_NODE = {
    'name': 'cell_monitor',
    'package': 'grasp_bringup',
    'executable': 'cell_monitor',
    'parameters': [os.path.join(ROOT, 'tests', 'data', 'cell_monitor_sim_only.yaml')],
}
PACED_SIM_NODE = dict(
    SIM_NODE,
    parameters=SIM_NODE['parameters'] + [os.path.join(ROOT, 'tests', 'data', 'sim_paced.yaml')],
)
EXECUTOR_NODE = {
    'name': 'grasp_executor',
    'package': 'grasp_executor',
    'executable': 'grasp_executor',
    'parameters': ['package://grasp_executor/config/grasp_executor.yaml'],
}


def with_parameters(nodes, *files):
    """The node specs ``nodes`` with the parameter ``files`` loaded after their own."""
    return [dict(node, parameters=[*node['parameters'], *files]) for node in nodes]


def running_cell(directory, nodes, node=None):
    """Generator for module fixtures: a cell of ``nodes`` run by the runner, stopped after.

    With a ``node``, first waits until no simulator is on the domain, then until this
    cell's is: a simulator of an earlier test's cell still shutting down (or its endpoints,
    until their lease ends) would otherwise answer services and mix its wrench stream in."""
    import threading

    from grasp_bringup import cell_description, runner

    if node is not None:
        assert spin_until(node, lambda: node.count_publishers('/clock') == 0, 30.0), (
            'a simulator of an earlier test is still on this ROS domain'
        )
    cell = runner.Cell(cell_description.load(write_cell(directory, nodes)))
    thread = threading.Thread(target=cell.run, daemon=True)
    thread.start()
    if node is not None:
        spin_until(node, lambda: node.count_publishers('/clock') >= 1, 30.0)
        _wait_until_the_simulator_serves(node)
    yield cell
    if node is not None:  # the module's tests are over: the probe leaves first
        leave_graph(node)
    cell.request_stop('tests over')
    thread.join(30.0)


def leave_graph(node):
    """Destroy ``node`` (its action clients and servers too) and shut its context down,
    once; call it before stopping the cells it talked to. Fast DDS 2.14 can deadlock a
    participant's receive and event threads while it handles remote endpoints leaving
    (eProsima/Fast-DDS#6502: PDP::check_remote_participant_liveliness against
    ResourceEvent::unregister_timer), and every clean-up of that participant then waits
    forever holding the GIL: CI had a test process hang in its probe's destroy after a
    fleet had stopped. A probe gone before the cell stops sees none of its endpoints leave."""
    import rclpy
    from rclpy.utilities import get_default_context

    from grasp_common import node_main

    if getattr(node, '_left_graph', False):
        return
    node._left_graph = True
    context = node.context
    node_main.destroy_node(node)
    if context is get_default_context():
        rclpy.try_shutdown()  # a new default context for the next rclpy.init()
    else:
        rclpy.try_shutdown(context=context)


def _wait_until_the_simulator_serves(node, attempts=6):
    """Until sim/list_objects answers (see call_idempotent)."""
    from grasp_msgs.srv import ListObjects

    # the client is kept, not destroyed: destroying entities on a test's long-lived node
    # and creating new ones once deadlocked rclpy's create_client (test_grasp_executor)
    client = node.create_client(ListObjects, 'sim/list_objects')
    call_idempotent(node, client, ListObjects.Request(), attempts, must=False)


def call_idempotent(node, client, request, attempts=6, must=True):
    """Call a service whose request is harmless to repeat, until it answers: a node's
    services show on the graph before their responses reach a new client, so on a loaded
    machine the first request to a node just started can go unanswered. Returns the
    response (None, or an AssertionError with must, after `attempts` tries of 5 s)."""
    for _ in range(attempts):
        if not client.wait_for_service(timeout_sec=5.0):
            continue
        future = client.call_async(request)
        if spin_until(node, future.done, 5.0):
            return future.result()
        client.remove_pending_request(future)
    assert not must, f'{client.srv_name} did not answer {attempts} requests'
    return None


def cell_learn(out, *extra):
    """``./cell learn --out OUT EXTRA...`` started in a session of its own (a test can
    signal the whole cell), stdout and stderr merged as text, no stdin."""
    return subprocess.Popen(
        [CELL, 'learn', '--out', str(out), *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        stdin=subprocess.DEVNULL,
        text=True,
        start_new_session=True,
    )


def descendants(pid):
    """PIDs of every descendant of ``pid`` (from /proc), with their command lines."""
    children = {}
    for entry in os.listdir('/proc'):
        if not entry.isdigit():
            continue
        try:
            with open(f'/proc/{entry}/stat') as stat:
                ppid = int(stat.read().rsplit(')', 1)[1].split()[1])
            with open(f'/proc/{entry}/cmdline', 'rb') as cmdline:
                command = cmdline.read().replace(b'\0', b' ').decode(errors='replace')
        except OSError:
            continue
        children.setdefault(ppid, []).append((int(entry), command))
    result, todo = [], [pid]
    while todo:
        for child, command in children.get(todo.pop(), []):
            result.append((child, command))
            todo.append(child)
    return result


def node_entry(name, package, config):
    """A cell description's entry for node ``name`` (its executable of the same name) with
    its package's ``config`` YAML file."""
    return {
        'name': name,
        'package': package,
        'executable': name,
        'parameters': [f'package://{package}/config/{config}'],
    }


VISION_NODE = node_entry('hand_camera_vision', 'grasp_vision', 'hand_camera_vision.yaml')
ORIENTATION_NODE = node_entry('orientation_learner', 'grasp_learner', 'learners.yaml')
POSITION_NODE = node_entry('position_learner', 'grasp_learner', 'learners.yaml')
SIDE_VISION_NODE = node_entry('side_camera_vision', 'grasp_vision', 'side_camera_vision.yaml')


def fuzzed_cell(store):
    """Generator for fixtures: the default cell on ``store`` with a fuzz campaign
    (grasp_bringup.fuzz_campaign) beside it; yields ``(cell, campaign, outcome)``,
    ``outcome`` holding 'result' once the cell stopped. rclpy is initialized for it."""
    import threading

    import rclpy

    from grasp_bringup import cell_description, fuzz_campaign, runner

    description = os.path.join(ROOT, 'src', 'grasp_bringup', 'config', 'cell.yaml')
    rclpy.init()
    cell = runner.Cell(cell_description.load(description), env=dict(os.environ, CELL_STORE=store))
    outcome = {}
    thread = threading.Thread(target=lambda: outcome.update(result=cell.run()), daemon=True)
    thread.start()
    campaign = fuzz_campaign.Campaign(cell)
    try:
        yield cell, campaign, outcome
    finally:
        campaign.close()
        cell.request_stop('fuzz over')
        thread.join(60.0)
        rclpy.try_shutdown()
