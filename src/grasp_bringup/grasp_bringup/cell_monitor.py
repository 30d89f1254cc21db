"""cell_monitor: reports which nodes of the cell are alive, answering, and whether sim time runs.

Publishes grasp_msgs/CellStatus on ``cell/status`` (latched) every ``period`` seconds of
wall time (a stopped /clock must not stop the report; a simulator paused while idle says
so on ``sim/paused``), and asks the simulator's
``sim/list_objects`` for the catalog it offers. It watches every node's heartbeat
(``/cell/heartbeat``, sent by grasp_common.node_main): a node still on the graph whose beats
stop, or one of whose threads stops running, is reported as unresponsive and, with
``stop_on_unresponsive``, the monitor exits with code 3, naming it: ``./cell up`` and the
launch file then stop the cell as they do when a node dies.
"""

import time

from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile
from rosgraph_msgs.msg import Clock as ClockMsg
from std_msgs.msg import Bool

from grasp_common import node_main, parameters
from grasp_common.heartbeat import TOPIC as HEARTBEAT_TOPIC
from grasp_common.heartbeat import HealthBook
from grasp_common.parameters import Parameter
from grasp_msgs.msg import CellStatus, Heartbeat
from grasp_msgs.srv import ListObjects


def _ancestors(namespace):
    """``/a/b`` -> ``/a/b``, ``/a``, ``''`` (the root)."""
    namespace = namespace.rstrip('/')
    while True:
        yield namespace
        if not namespace:
            return
        namespace = namespace.rsplit('/', 1)[0]


def present(name, names, namespace):
    """Whether the expected node ``name`` is among ``names`` (fully qualified): an absolute
    name as it is; a relative one in the monitor's namespace or one above it, as a fleet's
    cell finds its own nodes in /cell_K and the shared knowledge nodes in the root."""
    if name.startswith('/'):
        return name in names
    return any(f'{ns}/{name}' in names for ns in _ancestors(namespace))


def watched(node, namespace):
    """Whether the monitor in ``namespace`` answers for ``node`` (fully qualified): the
    nodes in and below its namespace, and those in the namespaces above it (a fleet's
    shared nodes), not another cell's."""
    own = namespace.rstrip('/')
    node_namespace = node.rsplit('/', 1)[0]
    return node.startswith(own + '/') or node_namespace in _ancestors(own)


PARAMETERS = (
    Parameter(
        'expected_nodes',
        ['sim'],
        'names of the nodes the cell should have (relative: in its namespace or one above)',
    ),
    Parameter('period', 1.0, 'of wall time between reports', 's', 0.01),
    Parameter(
        'heartbeat_timeout',
        10.0,
        'of steady time without a beat (or a thread of a node not running) before the node'
        ' is unresponsive',
        's',
        1.0,
        600.0,
    ),
    Parameter(
        'stop_on_unresponsive',
        True,
        'exit with code 3 when a node is unresponsive, so that the runner stops the cell',
    ),
)

EXIT_UNRESPONSIVE = 3

CATALOG_RETRY = 5.0  # s of steady time without an answer: sim/list_objects is asked again


class CellMonitor(Node):
    def __init__(self):
        super().__init__('cell_monitor')
        parameters.declare(self, PARAMETERS)
        self.add_on_set_parameters_callback(self._check_parameters)
        self._last_clock = None
        self._clock_at_last_report = None
        self._catalog = []
        self._asked = 0.0  # steady time of the last catalog request
        self._pending = None
        self._health = HealthBook(self.get_parameter('heartbeat_timeout').value)
        self._rejected_beats = 0
        # /clock comes at 100 Hz of sim time, and a rclpy callback per message cost this node
        # 0.77 CPU s per committed trial of the learning loop (docs/results/profile): a
        # report needs only the newest stamp. Its subscription (depth 1: DDS keeps the newest
        # message, the rest never reach Python) lives on a node of its own that only the
        # report spins, once.
        self._clock_node = node_main.companion_node(self, '_clock')
        self._clock_node.create_subscription(
            ClockMsg, self.resolve_topic_name('/clock'), self._on_clock, 1
        )
        self._clock_executor = SingleThreadedExecutor(context=self.context)
        self._clock_executor.add_node(self._clock_node)
        self.create_subscription(Heartbeat, HEARTBEAT_TOPIC, self._on_heartbeat, 50)
        self._sim_paused = False  # a paused simulator (pause_when_idle) stops /clock
        self.create_subscription(
            Bool,
            'sim/paused',
            self._on_sim_paused,
            QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL),
        )
        self._publisher = self.create_publisher(
            CellStatus,
            'cell/status',
            QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL),
        )
        self._list_objects = self.create_client(ListObjects, 'sim/list_objects')
        period = self.get_parameter('period').value
        self._timer = self.create_timer(
            period, self._report, clock=Clock(clock_type=ClockType.STEADY_TIME)
        )
        self._last_missing = None
        self._stopping = []  # the unresponsive nodes reported: stop at the next report
        self._seen = set()  # every node name seen on the graph
        self.get_logger().info(
            f'watching for nodes {", ".join(self.get_parameter("expected_nodes").value)}'
        )

    def _check_parameters(self, params):
        for param in params:
            if param.name == 'period' and not (param.value > 0.0):
                return SetParametersResult(successful=False, reason='period must be > 0 s')
        return SetParametersResult(successful=True)

    def _on_clock(self, msg):
        self._last_clock = msg.clock.sec + msg.clock.nanosec * 1e-9

    def _on_sim_paused(self, msg):
        self._sim_paused = bool(msg.data)

    def _on_heartbeat(self, msg):
        reason = self._health.record(msg.node, msg.threads, msg.silent, time.monotonic())
        if reason:
            self._rejected_beats += 1
            self.get_logger().warning(f'ignored: {reason}', throttle_duration_sec=10.0)

    def _on_catalog(self, future):
        self._pending = None
        response = future.result()
        if response is not None:
            self._catalog = list(response.catalog)

    def close(self):
        """The clock node's end (node_main calls this once no executor spins)."""
        self._clock_executor.shutdown(timeout_sec=1.0)
        node_main.destroy_node(self._clock_node)

    def _report(self):
        self._clock_executor.spin_once(timeout_sec=0.0)  # the newest /clock, if one came
        pending = self._pending
        if pending is not None and time.monotonic() - self._asked > CATALOG_RETRY:
            # a response lost on the way (a loaded machine: the server's send timed out)
            # never arrives: forget the request and ask again
            self._list_objects.remove_pending_request(pending)
            self._pending = None
        if not self._catalog and self._pending is None and self._list_objects.service_is_ready():
            self._asked = time.monotonic()
            self._pending = self._list_objects.call_async(ListObjects.Request())
            self._pending.add_done_callback(self._on_catalog)
        names = sorted(
            (ns.rstrip('/') + '/' + name) for name, ns in self.get_node_names_and_namespaces()
        )
        expected = self.get_parameter('expected_nodes').value
        namespace = self.get_namespace()
        msg = CellStatus()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.nodes = names
        msg.missing = [n for n in expected if not present(n, names, namespace)]
        now = time.monotonic()
        for node in self._health.nodes():  # gone from the graph soon after its last beat:
            if node not in names:  # it ended (the runner's business), it did not hang
                self._health.forget_if_left(node, now)
        self._seen.update(names)  # a beat in a name never on the graph is not a node's
        unresponsive = [
            (n, w)
            for n, w in self._health.unresponsive(now)
            if n in self._seen and watched(n, namespace)
        ]
        msg.unresponsive = [f'{node}: {what}' for node, what in unresponsive]
        msg.clock_running = (
            self._last_clock is not None and self._last_clock != self._clock_at_last_report
        )
        self._clock_at_last_report = self._last_clock
        msg.sim_paused = self._sim_paused
        msg.catalog = self._catalog
        self._publisher.publish(msg)
        if msg.missing != self._last_missing:
            self._last_missing = list(msg.missing)
            if msg.missing:
                self.get_logger().info(f'waiting for {", ".join(msg.missing)}')
            else:
                self.get_logger().info('every expected node is up')
        if self._stopping:  # reported a period ago: every subscriber had time to hear it
            for line in self._stopping:  # the last words, which the runner repeats
                self.get_logger().fatal(f'unresponsive: {line}')
            node_main.stop(EXIT_UNRESPONSIVE)
        elif unresponsive and self.get_parameter('stop_on_unresponsive').value:
            self._stopping = list(msg.unresponsive)
            for line in self._stopping:
                self.get_logger().error(f'unresponsive: {line}; ending the cell')


def main(args=None):
    node_main.entry(CellMonitor, args=args)


if __name__ == '__main__':
    main()
