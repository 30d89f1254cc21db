"""A fuzz campaign on a running cell: every interface its nodes offer, fed by hypothesis.

The interfaces are read from the graph, not listed by hand: every topic a node of the cell
subscribes to, every service it serves (but rclpy's own parameter and type-description
services) and every action (its ``_action/send_goal`` service). Each gets `examples` inputs
built by `grasp_bringup.fuzz.message` from its type, with `hints` for the fields that need
a known value to reach past the first check (a learner that exists, the arm's joint names):

- service: the call must be answered within `call_timeout`; a refusal (``success`` false)
  must say why (``message`` not empty);
- action: the goal must be accepted or rejected within `call_timeout`; an accepted goal is
  cancelled at once and must end within `result_timeout`;
- topic: the messages are published; afterwards every node must still beat.

After every input, every node process of the cell must still run (`crash` otherwise: the
input is kept in `findings`), and after every interface every node must have beaten within
`silence` seconds, or again within as long a grace after it (`hang`). `check_store` then
reads the cell's store: every number it holds must be finite.
"""

import importlib
import json
import math
import threading
import time

import rclpy
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import seed as hypothesis_seed
from rclpy.executors import MultiThreadedExecutor
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from grasp_bringup import fuzz
from grasp_common import node_main
from grasp_common.action_client import SafeActionClient
from grasp_common.heartbeat import TOPIC as HEARTBEAT_TOPIC
from grasp_common.heartbeat import HealthBook
from grasp_msgs.msg import Heartbeat

# rclpy's own services on every node: not the cell's interfaces
SKIPPED_SERVICE_TYPES = ('rcl_interfaces/', 'type_description_interfaces/')
# the action protocol's own topics: rclpy's client takes them, not the cell's code
SKIPPED_TOPIC_PARTS = ('/_action/',)
SKIPPED_TOPICS = ('/parameter_events',)


def interface_class(type_name):
    """'grasp_msgs/srv/SpawnObject' -> the class."""
    package, kind, name = type_name.split('/')
    return getattr(importlib.import_module(f'{package}.{kind}'), name)


class Campaign:
    def __init__(
        self,
        cell,
        *,
        hints=None,
        call_timeout=10.0,
        result_timeout=60.0,
        silence=5.0,
        max_length=8,
    ):
        """cell: a running grasp_bringup.runner.Cell (its children are the node processes).
        hints: {interface name: {field path: strategy}}."""
        self.cell = cell
        self.hints = hints or {}
        self.call_timeout = call_timeout
        self.result_timeout = result_timeout
        self.max_length = max_length
        self.tally = fuzz.Tally()
        self.findings = []  # (interface, outcome, the input's repr)
        self.node = rclpy.create_node('fuzz_campaign')
        self._health = HealthBook(silence)
        self._heartbeats = self.node.create_subscription(
            Heartbeat, HEARTBEAT_TOPIC, self._on_heartbeat, 50
        )
        self._executor = MultiThreadedExecutor(num_threads=2)
        self._executor.add_node(self.node)
        self._spinner = threading.Thread(target=self._executor.spin, daemon=True)
        self._spinner.start()
        self._entities = []  # kept to the end: destroying and creating again can deadlock
        self._acts = {}  # (kind, name) -> the input's sender, made once

    def close(self):
        self._executor.shutdown(timeout_sec=5.0)
        self._spinner.join(timeout=5.0)
        node_main.destroy_node(self.node, with_actions=not self._spinner.is_alive())

    # -------------------------------------------------------------- the graph
    def _on_heartbeat(self, msg):
        self._health.record(msg.node, msg.threads, msg.silent, time.monotonic())

    def interfaces(self):
        """[(kind, name, type, node), ...] that the nodes on the graph offer (a process's side
        nodes included; not this campaign's own), by name."""
        found = {}
        for name, namespace in self.node.get_node_names_and_namespaces():
            if name == self.node.get_name():
                continue
            for service, types in self.node.get_service_names_and_types_by_node(name, namespace):
                kind = 'service'
                if '/_action/' in service:
                    if not service.endswith('/_action/send_goal'):
                        continue
                    kind, service = 'action', service[: -len('/_action/send_goal')]
                    types = [t[: -len('_SendGoal')] for t in types]
                if types[0].startswith(SKIPPED_SERVICE_TYPES):
                    continue
                found[(kind, service)] = (types[0], name)
            for topic, types in self.node.get_subscriber_names_and_types_by_node(name, namespace):
                if topic in SKIPPED_TOPICS or any(p in topic for p in SKIPPED_TOPIC_PARTS):
                    continue
                found.setdefault(('topic', topic), (types[0], name))
        order = {'service': 0, 'action': 1, 'topic': 2}
        rows = [(k, n, t, node) for (k, n), (t, node) in found.items()]
        # /clock last: a clock thrown about changes every node's time
        return sorted(rows, key=lambda r: (r[1] == '/clock', order[r[0]], r[1]))

    def node_names(self):
        return {child.name for child in self.cell.children}

    def dead(self):
        return sorted(c.name for c in self.cell.children if c.process.poll() is not None)

    def silent_nodes(self, grace=None):
        """Nodes on the graph that stopped beating (a beat in another name is not a node:
        the heartbeat topic itself is fuzzed) and did not beat again within `grace` seconds
        (default: the silence itself). The grace tells a hung node from a starved machine:
        on two loaded cores every process, this observer included, can stall for seconds
        at once, and then every node beats again; a hung executor does not."""
        grace = self._health.timeout if grace is None else grace
        found = self._silent_now()
        deadline = time.monotonic() + grace
        while found and time.monotonic() < deadline:
            time.sleep(0.1)
            still = {node for node, _ in found}
            found = [(node, what) for node, what in self._silent_now() if node in still]
        return found

    def _silent_now(self):
        on_graph = {
            (ns.rstrip('/') + '/' + name) for name, ns in self.node.get_node_names_and_namespaces()
        }
        found = self._health.unresponsive(time.monotonic())
        return [(node, what) for node, what in found if node in on_graph]

    # -------------------------------------------------------------- driving
    def run(self, examples, action_examples=None, seed=0, only=None):
        """Fuzz every interface (or those named in `only`); returns the Tally."""
        for kind, name, type_name, _node in self.interfaces():
            if only and name not in only:
                continue
            if self.dead():
                break
            count = action_examples if kind == 'action' and action_examples else examples
            self.fuzz_one(kind, name, type_name, count, seed)
        return self.tally

    def fuzz_one(self, kind, name, type_name, examples, seed=0):
        cls = interface_class(type_name)
        target = {'service': lambda c: c.Request, 'action': lambda c: c.Goal}.get(
            kind, lambda c: c
        )(cls)
        strategy = fuzz.message(target, max_length=self.max_length, hints=self.hints.get(name))
        # one client, action client or publisher per interface for the campaign's life: a
        # new one per call would be a new DDS endpoint that every node of the graph
        # discovers and keeps (a soak saw every node's RSS grow 15-36 % an hour so)
        if (kind, name) not in self._acts:
            self._acts[(kind, name)] = {
                'service': self._service,
                'action': self._action,
                'topic': self._topic,
            }[kind](name, cls)
        act = self._acts[(kind, name)]

        @settings(
            max_examples=examples,
            database=None,
            deadline=None,
            phases=(Phase.generate,),
            suppress_health_check=list(HealthCheck),
        )
        @hypothesis_seed(seed)
        @given(strategy)
        def one(value):
            if self.dead():
                return
            outcome = act(value)
            if self.dead():
                outcome = 'crash'
            self.tally.add(name, outcome)
            if outcome in ('crash', 'hang', 'unexplained'):
                self.findings.append((name, outcome, repr(value)[:2000]))

        one()
        if kind == 'topic' and not self.dead():
            time.sleep(2 * 0.5)  # two heartbeat periods: the node had time to show a hang
        for node, what in self.silent_nodes():
            self.tally.add(name, 'hang')
            self.findings.append((name, 'hang', f'{node}: {what}'))

    def _wait(self, future, timeout):
        done = threading.Event()
        future.add_done_callback(lambda _: done.set())
        return done.wait(timeout)

    def _service(self, name, cls):
        client = self.node.create_client(cls, name)
        self._entities.append(client)
        client.wait_for_service(timeout_sec=self.call_timeout)

        def act(request):
            future = client.call_async(request)
            if not self._wait(future, self.call_timeout):
                client.remove_pending_request(future)
                return 'hang'
            response = future.result()
            if not hasattr(response, 'success') or response.success:
                return 'accepted'
            return 'rejected' if response.message.strip() else 'unexplained'

        return act

    def _action(self, name, cls):
        # rclpy's ActionClient loses a goal response that arrives before send_goal_async has
        # registered it (the executor runs in another thread); SafeActionClient does not
        client = SafeActionClient(self.node, cls, name)
        self._entities.append(client)
        client.wait_for_server(timeout_sec=self.call_timeout)

        def act(goal):
            sent = client.send_goal_async(goal)
            if not self._wait(sent, self.call_timeout):
                return 'hang'
            handle = sent.result()
            if not handle.accepted:
                return 'rejected'
            result = handle.get_result_async()
            handle.cancel_goal_async()
            if not self._wait(result, self.result_timeout):
                return 'hang'
            return 'accepted'

        return act

    def _topic(self, name, cls):
        # the strongest offer (reliable, transient local) matches every subscription's QoS
        qos = QoSProfile(
            depth=10,
            reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL,
        )
        publisher = self.node.create_publisher(cls, name, qos)
        self._entities.append(publisher)
        deadline = time.monotonic() + self.call_timeout
        while publisher.get_subscription_count() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)

        def act(msg):
            publisher.publish(msg)
            time.sleep(0.005)  # a stream, not a burst that only fills queues
            return 'accepted'

        return act


def hints(joint_names, catalog, learner_ids):
    """Field strategies that reach past the first check of each interface."""
    from hypothesis import strategies as st

    names = st.lists(st.sampled_from(joint_names) | fuzz.TEXT, max_size=len(joint_names) + 1)
    some_id = st.sampled_from(learner_ids) | fuzz.TEXT
    objects = st.sampled_from(catalog) | fuzz.TEXT | st.sampled_from(['/etc/passwd', 'x.urdf'])
    strategies = st.sampled_from(['zhang', 'hybrid', 'kamon', 'heuristic', 'centroid'])
    return {
        '/joint_states': {'name': names},
        '/arm_controller/joint_trajectory': {'joint_names': names},
        '/sim/spawn_object': {'name': objects},
        '/learn_grasp': {'strategy': strategies | fuzz.TEXT, 'object_name': objects},
        **{
            f'/{kind}_learner/{service}': {'learner_id': some_id}
            for kind in ('orientation', 'position')
            for service in ('select_action', 'learn', 'learn_trail')
        },
        '/position_learner/create': {'learner_id': some_id, 'copy_from': some_id},
        '/object_similarity/store': {'learner_id': some_id},
    }


def prepare(campaign, expected, timeout=60.0):
    """Wait until the graph shows the `expected` interface names; read the arm's joint
    names and the catalog, make a position learner ('fuzz_learner'), and set the hints
    from them. Returns False when the cell did not come up in `timeout` s."""
    from sensor_msgs.msg import JointState

    from grasp_msgs.srv import CreateLearner, ListObjects

    node = campaign.node
    joints = {}
    node.create_subscription(JointState, 'joint_states', lambda m: joints.update(m=m), 10)
    listing = node.create_client(ListObjects, 'sim/list_objects')
    create = node.create_client(CreateLearner, 'position_learner/create')
    if not (listing.wait_for_service(timeout_sec=timeout) and create.wait_for_service(timeout)):
        return False
    catalog = listing.call(ListObjects.Request(), timeout_sec=20.0).catalog
    made = create.call(CreateLearner.Request(learner_id='fuzz_learner'), timeout_sec=20.0)
    if made is None or not made.success:
        return False
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        seen = {name for _, name, *_ in campaign.interfaces()}
        if 'm' in joints and expected <= seen:
            campaign.hints = hints(list(joints['m'].name), list(catalog), ['fuzz_learner'])
            return True
        time.sleep(0.2)
    return False


def check_store(path):
    """Every number the store at `path` holds, learners' weights included, is finite:
    returns the problems found ([] when none)."""
    import sqlite3

    import numpy as np

    from grasp_common.store import Store

    problems = []
    Store(path).close()  # the schema, for a cell that never wrote
    with sqlite3.connect(path) as db:
        for learner_id, weights, traces in db.execute(
            'SELECT learner_id, weights, traces FROM learners'
        ):
            for key, blob in (('weights', weights), ('traces', traces)):
                if not np.all(np.isfinite(np.frombuffer(blob, '<f8'))):
                    problems.append(f'learner {learner_id}: non-finite {key}')
        for table, column in (
            ('trials', 'record'),
            ('objects', 'tree'),
            ('grasps', 'grasp'),
            ('knowledge', 'data'),
        ):
            for key, text in db.execute(f'SELECT rowid, {column} FROM {table}'):
                if not _finite(json.loads(text)):
                    problems.append(f'{table} row {key}: a non-finite number')
    return problems


def _finite(value):
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, dict):
        return all(_finite(v) for v in value.values())
    if isinstance(value, list):
        return all(_finite(v) for v in value)
    return True
