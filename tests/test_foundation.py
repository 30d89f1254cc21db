"""The foundation: nodes started by the runner talk to each other; the runner stops a
cell whose node dies; bad input gets a one-line error; tests run isolated."""

import os
import signal
import subprocess
import sys
import threading
import time

import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile

from grasp_bringup import cell_description, isolation, runner
from grasp_bringup.testing import (
    CELL,
    MONITOR_NODE,
    SIM_NODE,
    call_service,
    descendants,
    leave_graph,
    run_cell_command,
    spin_until,
    write_cell,
)
from grasp_msgs.msg import CellStatus
from grasp_msgs.srv import ListObjects, SpawnObject

LATCHED = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)


def status_listener(node):
    latest = {}
    node.create_subscription(CellStatus, 'cell/status', lambda m: latest.update(msg=m), LATCHED)
    return latest


def cell_ready(latest):
    msg = latest.get('msg')
    return (
        msg is not None
        and (msg.clock_running or msg.sim_paused)
        and bool(msg.catalog)
        and not msg.missing
    )


def test_tests_run_isolated():
    assert os.environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE') == 'LOCALHOST'
    assert os.environ.get('ROS_DOMAIN_ID', '').isdigit()
    if isolation.unshare_allowed() or os.environ.get(isolation.ISOLATED_ENV) == '1':
        assert isolation.interfaces() == ['lo']


def test_topic_and_service_cross_between_two_runner_processes(probe, tmp_path):
    description = cell_description.load(write_cell(tmp_path, [SIM_NODE, MONITOR_NODE]))
    cell = runner.Cell(description)
    outcome = {}
    thread = threading.Thread(target=lambda: outcome.update(result=cell.run()), daemon=True)
    thread.start()
    try:
        latest = status_listener(probe)
        # /clock (topic) goes sim -> cell_monitor, sim/list_objects (grasp_msgs service)
        # cell_monitor -> sim; the monitor's status shows both arrived.
        assert spin_until(probe, lambda: cell_ready(latest), 60.0), latest.get('msg')
        status = latest['msg']
        assert 'ledge_3' in status.catalog and 'ledge_bolt' in status.catalog
        assert {'/sim', '/cell_monitor'} <= set(status.nodes)
        spawn = probe.create_client(SpawnObject, 'sim/spawn_object')
        request = SpawnObject.Request(name='ledge_3', random_pose=True)
        response = call_service(probe, spawn, request)
        assert response.success, response.message
        listing = call_service(
            probe,
            probe.create_client(ListObjects, 'sim/list_objects'),
            ListObjects.Request(),
        )
        assert response.object_id in listing.object_ids
    finally:
        leave_graph(probe)  # before the cell's nodes leave
        cell.request_stop('test over')
        thread.join(30.0)
    assert outcome['result'] == (0, 'test over')
    assert all(code is not None for code in cell.exit_codes().values())


def until(predicate, timeout):
    """Poll ``predicate`` until it holds or ``timeout`` s of wall time passed."""
    deadline = time.monotonic() + timeout
    while not predicate() and time.monotonic() < deadline:
        time.sleep(0.1)
    return predicate()


def up_until_ready(ros_node, path, *extra):
    """``./cell up PATH [EXTRA]`` once its monitor reports it ready: (process, latest status,
    the simulator's pid)."""
    up = subprocess.Popen(
        [CELL, 'up', path, *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        stdin=subprocess.DEVNULL,
    )
    latest = status_listener(ros_node)
    ready = spin_until(ros_node, lambda: cell_ready(latest), 60.0)
    sims = [pid for pid, command in descendants(up.pid) if 'sim_node' in command]
    if not (ready and sims):
        up.kill()
        raise AssertionError(f'the cell did not come up: {latest.get("msg")}')
    return up, latest, sims[0]


def test_up_stops_the_cell_and_names_the_node_that_died(probe, tmp_path):
    up, _, sim = up_until_ready(probe, write_cell(tmp_path, [SIM_NODE, MONITOR_NODE]))
    leave_graph(probe)  # before the cell's nodes leave
    try:
        os.kill(sim, signal.SIGKILL)
        out, err = up.communicate(timeout=60)
    finally:
        if up.poll() is None:
            up.kill()
    assert up.returncode == 1
    assert "node 'sim' exited with code -9; stopped the others" in err
    assert '[cell_monitor]' in out  # logs are prefixed with the node name
    assert not [pid for pid, command in descendants(up.pid)]


@pytest.mark.slow
def test_up_records_the_cell_to_mcap_when_asked(probe, tmp_path):
    from mcap.reader import make_reader

    path = tmp_path / 'up.mcap'
    up, _, _ = up_until_ready(
        probe, write_cell(tmp_path, [SIM_NODE, MONITOR_NODE]), '--record', str(path)
    )
    leave_graph(probe)  # before the cell's nodes leave
    try:
        assert until(lambda: path.exists() and path.stat().st_size > 20000, 60.0)
        up.send_signal(signal.SIGINT)
        up.communicate(timeout=60)
    finally:
        if up.poll() is None:
            up.kill()
    assert up.returncode == 0
    with open(path, 'rb') as f:
        summary = make_reader(f).get_summary()  # the index: written on the stop
    counts = summary.statistics.channel_message_counts
    topics = {summary.channels[c].topic: n for c, n in counts.items()}
    assert topics.get('/joint_states', 0) > 10 and '/cell/status' in topics


@pytest.mark.slow
def test_up_stops_a_cell_whose_node_hangs_and_names_it(ros_node, tmp_path):
    """A stopped process stays in the process table and on the graph: only its silence
    tells. cell_monitor names it from its heartbeats and ends the cell."""
    quick = tmp_path / 'monitor_quick.yaml'
    quick.write_text('/**:\n  ros__parameters:\n    heartbeat_timeout: 3.0\n')
    monitor = dict(MONITOR_NODE, parameters=MONITOR_NODE['parameters'] + [str(quick)])
    up, latest, sim = up_until_ready(ros_node, write_cell(tmp_path, [SIM_NODE, monitor]))
    try:
        assert not latest['msg'].unresponsive
        os.kill(sim, signal.SIGSTOP)

        def reported():
            return any('/sim: no heartbeat' in line for line in latest['msg'].unresponsive)

        # the monitor publishes the status one period before it ends the cell
        assert spin_until(ros_node, lambda: reported() or up.poll() is not None, 90.0)
        assert reported(), latest['msg']
        out, err = up.communicate(timeout=60)
    finally:
        if up.poll() is None:
            up.kill()
        # a stopped process ignores its parent's death: never leave it behind
        if any(pid == sim and 'sim_node' in command for pid, command in descendants(1)):
            os.kill(sim, signal.SIGKILL)
    assert up.returncode == 1
    assert "node 'cell_monitor' exited with code 3" in err, err
    assert 'unresponsive: /sim: no heartbeat for' in err, err
    assert not [pid for pid, command in descendants(up.pid)]


@pytest.mark.parametrize(
    'args, message',
    [
        (['run', 'no_such_package', 'x'], "cell: package 'no_such_package' not found"),
        (
            ['run', 'grasp_sim', 'no_such_exe'],
            "cell: no executable 'no_such_exe' in package 'grasp_sim'",
        ),
    ],
)
def test_run_rejects_unknown_package_or_executable(args, message):
    result = run_cell_command(*args)
    assert result.returncode != 0
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(message), result.stderr


@pytest.mark.parametrize(
    'text, message',
    [
        ('nodes: [', 'is not valid YAML at line'),
        ('nodes: []', "'nodes' must be a non-empty list"),
        ('nodes:\n  - {name: sim, package: grasp_sim}', "'executable' must be a non-empty string"),
        ('nodes:\n  - {name: sim, package: no_pkg, executable: x}', "package 'no_pkg' not found"),
        (
            'nodes:\n  - {name: "bad name", package: grasp_sim, executable: sim_node}',
            'not a valid ROS name',
        ),
    ],
)
def test_up_rejects_a_malformed_cell(tmp_path, text, message):
    path = tmp_path / 'bad.yaml'
    path.write_text(text)
    result = run_cell_command('up', str(path))
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], result.stderr


def test_up_rejects_a_missing_cell_file(tmp_path):
    result = run_cell_command('up', str(tmp_path / 'nothing.yaml'))
    assert result.returncode == 2
    assert result.stderr.strip().endswith('No such file or directory')


def test_nodes_die_with_a_killed_runner(ros_node, tmp_path):
    path = write_cell(tmp_path, [SIM_NODE, MONITOR_NODE])
    up = subprocess.Popen(
        [CELL, 'up', path],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        stdin=subprocess.DEVNULL,
    )
    latest = status_listener(ros_node)
    assert spin_until(ros_node, lambda: cell_ready(latest), 60.0)
    nodes = [pid for pid, command in descendants(up.pid) if 'lib/grasp_' in command]
    assert len(nodes) == 2
    os.kill(up.pid, signal.SIGKILL)  # ./cell execs the runner: no chance to stop its nodes
    up.wait(30)

    def gone():
        return all(
            not os.path.exists(f'/proc/{pid}')
            or open(f'/proc/{pid}/stat').read().rsplit(')', 1)[1].split()[0] == 'Z'
            for pid in nodes
        )

    assert spin_until(ros_node, gone, 30.0)


SHM = '/dev/shm'
PARTICIPANT = """
import sys, time
import rclpy
from std_msgs.msg import String
rclpy.init()
node = rclpy.create_node(sys.argv[1])
node.create_publisher(String, 'shm_probe', 1)
print('up', flush=True)
time.sleep(600)
"""


def _segments():
    """Fast DDS's shared-memory segments in /dev/shm (fastrtps_ + 16 hex digits)."""
    names = os.listdir(SHM) if os.path.isdir(SHM) else []
    return {n for n in names if n.startswith('fastrtps_') and len(n) == 25}


def _segments_of(pid):
    """The segments process ``pid`` owns: it holds the flock of each one's ``_el`` file
    (/proc/locks; other runs on this machine make segments too, and a participant maps
    its peers' segments as well)."""
    with open('/proc/locks') as locks:
        held = {
            int(fields[5].rsplit(':', 1)[1])
            for fields in (line.split() for line in locks)
            if fields[1] == 'FLOCK' and fields[4] == str(pid)
        }
    owned = set()
    for name in _segments():
        try:
            if os.stat(os.path.join(SHM, name + '_el')).st_ino in held:
                owned.add(name)
        except FileNotFoundError:
            pass
    return owned


def _participant(name):
    process = subprocess.Popen(
        [sys.executable, '-c', PARTICIPANT, name], stdout=subprocess.PIPE, text=True
    )
    assert process.stdout.readline().strip() == 'up'
    return process


@pytest.mark.skipif(isolation.shutil.which('fastdds') is None, reason='no fastdds tool')
def test_the_shared_memory_of_a_killed_participant_is_cleaned_and_a_live_ones_kept():
    killed = _participant('shm_killed')
    live = _participant('shm_live')
    mine, theirs = _segments_of(killed.pid), _segments_of(live.pid)
    try:
        assert mine and theirs  # each participant made a segment of its own
        killed.kill()  # no chance to close its participant: its segment stays behind
        killed.wait(10)
        assert mine <= _segments()
        report = isolation.clean_shared_memory()
        assert 'zombie segments cleaned' in report, report
        assert not mine & _segments()
        assert theirs <= _segments()  # a live participant's segment is left alone
    finally:
        live.kill()
        live.wait(10)
        isolation.clean_shared_memory()


def test_setup_names_what_is_missing(tmp_path):
    wrong = subprocess.run(
        [CELL, 'setup'],
        capture_output=True,
        text=True,
        env=dict(os.environ, CELL_PYTHON='python3.11-missing'),
    )
    assert wrong.returncode == 2
    assert 'Python 3.11 not found' in wrong.stderr and 'python3.11-venv' in wrong.stderr
    # a PATH with everything but cmake
    bin_dir = tmp_path / 'bin'
    bin_dir.mkdir()
    for directory in os.environ['PATH'].split(os.pathsep):
        if not os.path.isdir(directory):
            continue
        for name in os.listdir(directory):
            target = bin_dir / name
            if name != 'cmake' and not target.exists():
                target.symlink_to(os.path.join(directory, name))
    no_cmake = subprocess.run(
        [CELL, 'setup'], capture_output=True, text=True, env=dict(os.environ, PATH=str(bin_dir))
    )
    assert no_cmake.returncode == 2
    assert "cmake not found; install Debian's cmake" in no_cmake.stderr
