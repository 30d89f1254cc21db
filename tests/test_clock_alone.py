"""Every node of the default cell survives any /clock, on sim time and with no simulator
to give it a good one first (issue 44: one /clock of sec = -1 killed orientation_learner
started alone; in the full cell the simulator's clock came first and it lived).

All the cell's nodes but the simulator run here, each in its own process and each on sim
time, so each meets the bad messages as its first clock. They get a negative time, the
largest time a Clock can carry, a jump back from it, and zero. Every process must still
run, and every node must still beat (grasp_common.heartbeat: its executor runs).
"""

import os
import threading
import time
from pathlib import Path

import pytest
import yaml
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock

from grasp_bringup import cell_description, runner
from grasp_bringup.testing import ROOT, leave_graph, spin_until, write_cell
from grasp_common.heartbeat import TOPIC
from grasp_msgs.msg import Heartbeat

CELL = os.path.join(ROOT, 'src', 'grasp_bringup', 'config', 'cell.yaml')


def nodes_without_the_simulator():
    cell = yaml.safe_load(Path(CELL).read_text())
    base = os.path.dirname(CELL)
    nodes = []
    for node in cell['nodes']:
        if node['package'] == 'grasp_sim':
            continue
        params = [
            p if p.startswith('package://') else os.path.join(base, p)
            for p in node.get('parameters', [])
        ]
        nodes.append(dict(node, parameters=params, use_sim_time=True))
    return nodes


def clock(sec, nanosec=0):
    message = Clock()
    message.clock.sec, message.clock.nanosec = sec, nanosec
    return message


@pytest.mark.slow
def test_every_node_alone_on_sim_time_survives_any_clock(tmp_path, probe):
    nodes = nodes_without_the_simulator()
    assert len(nodes) >= 10 and all(n['use_sim_time'] for n in nodes)
    cell = runner.Cell(
        cell_description.load(write_cell(tmp_path, nodes)),
        env=dict(os.environ, CELL_STORE=str(tmp_path / 'cell.db')),
    )
    outcome = {}
    thread = threading.Thread(target=lambda: outcome.update(result=cell.run()), daemon=True)
    thread.start()
    beats = {}
    probe.create_subscription(
        Heartbeat, TOPIC, lambda m: beats.__setitem__(m.node, time.monotonic()), 50
    )
    names = {f'/{n["name"]}' for n in nodes}
    try:
        publisher = probe.create_publisher(
            Clock, '/clock', QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)
        )
        # every node on sim time subscribes to /clock; all of them beat before the test
        assert spin_until(
            probe,
            lambda: publisher.get_subscription_count() >= len(nodes) and names <= set(beats),
            120.0,
        ), (publisher.get_subscription_count(), sorted(names - set(beats)), outcome)
        for message in (
            clock(-1),
            clock(-1, 999_999_999),
            clock(2**31 - 1, 999_999_999),
            clock(5),
            clock(0),
            clock(-(2**31)),
        ):
            publisher.publish(message)
            spin_until(probe, lambda: False, 0.3)
        sent = time.monotonic()
        spin_until(probe, lambda: all(beats.get(n, 0) > sent for n in names), 20.0)
        silent = sorted(n for n in names if beats.get(n, 0) <= sent)
        dead = {c.name: c.process.poll() for c in cell.children if c.process.poll() is not None}
        assert not dead and 'result' not in outcome, (dead, outcome)
        assert not silent, f'no beat after the clocks from {silent}'
    finally:
        leave_graph(probe)
        cell.request_stop('test over')
        thread.join(60.0)
