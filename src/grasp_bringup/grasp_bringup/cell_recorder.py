"""cell_recorder: records topics of the cell to an MCAP file (rosbag2 and Foxglove read it).

rosbag2 is not on PyPI; this node does what ``ros2 bag record -s mcap TOPIC ...`` does for
the cell: it subscribes to each of ``topics`` once a publisher shows its type, takes the
messages serialized as they come off the wire (no decoding), and writes them with their
``ros2msg`` schemas (grasp_bringup.recording). It flushes every ``flush_period`` seconds, so
a crash loses at most that much; on a stop it writes the file's index. A topic that never
appears is named in the log at the end.
"""

import json
import os
import time

from ament_index_python.packages import get_package_share_directory
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from grasp_bringup import recording
from grasp_common import node_main, parameters
from grasp_common.parameters import Parameter

DEFAULT_TOPICS = [
    'joint_states',
    'force_torque_sensor_broadcaster/wrench',
    'arm_controller/joint_trajectory',  # what the arm was commanded (arm_command: topic)
    'grasp_executor/phase',
    'grasp_executor/tool_pose',
    'hand_camera/pose',
    'vision/observation',
    'vision/side_view',
    'self_valuation/valuation',
    'cell/status',
]

PARAMETERS = (
    Parameter('topics', DEFAULT_TOPICS, 'topics to record (images are large: add them by name)'),
    Parameter('path', '', 'the MCAP file; empty: ./var/recordings/cell-<date>-<time>.mcap'),
    Parameter('compression', 'zstd', 'of the chunks', choices=('zstd', 'lz4', 'none')),
    Parameter(
        'flush_period', 1.0, 'of wall time between flushes: what a crash can lose', 's', 0.05
    ),
    Parameter(
        'discovery_period', 1.0, 'of wall time between looks for topics not yet seen', 's', 0.05
    ),
)


def _msg_text(package, name):
    path = os.path.join(get_package_share_directory(package), 'msg', f'{name}.msg')
    with open(path) as f:
        return f.read()


def _fields_of(package, name):
    import importlib

    return getattr(importlib.import_module(f'{package}.msg'), name).get_fields_and_field_types()


def _message_class(type_name):
    import importlib

    package, kind, name = type_name.split('/')
    return getattr(importlib.import_module(f'{package}.{kind}'), name)


class CellRecorder(Node):
    def __init__(self):
        super().__init__('cell_recorder')
        v = parameters.declare(self, PARAMETERS)
        path = v['path'] or os.path.join(
            os.getcwd(), 'var', 'recordings', time.strftime('cell-%Y%m%d-%H%M%S.mcap')
        )
        self.recording = recording.Recording(path, v['compression'])
        self.wanted = {self.resolve_topic_name(t): t for t in v['topics']}
        self.subscribed = {}
        self._qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(v['discovery_period'], self._discover, clock=steady)
        # what it has written so far, per topic (JSON, latched): the learn job waits on it
        # before it stops the cell, so that no message still on its way here is lost
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self._counts = self.create_publisher(String, '~/counts', latched)
        self.create_timer(v['flush_period'], self._flush, clock=steady)
        self.get_logger().info(f'recording {len(self.wanted)} topics to {path}')
        self._discover()

    def _discover(self):
        types = dict(self.get_topic_names_and_types())
        for topic in self.wanted:
            if topic in self.subscribed or topic not in types:
                continue
            type_name = types[topic][0]
            try:
                cls = _message_class(type_name)
                definition = recording.message_definition(type_name, _msg_text, _fields_of)
            except (ImportError, AttributeError, OSError) as error:
                self.get_logger().warning(f'{topic}: cannot record {type_name}: {error}')
                self.subscribed[topic] = None
                continue
            self.recording.add_topic(topic, type_name, definition)
            self.subscribed[topic] = self.create_subscription(
                cls,
                topic,
                lambda data, topic=topic: self._on_message(topic, data),
                self._qos,
                raw=True,
            )
            self.get_logger().info(f'recording {topic} ({type_name})')

    def _flush(self):
        self.recording.flush()
        self._counts.publish(String(data=json.dumps(self.recording.counts, sort_keys=True)))

    def _on_message(self, topic, data):
        self.recording.write(topic, data, time.time_ns())

    def close(self):
        missing = [t for t in self.wanted if t not in self.subscribed]
        counts = ', '.join(f'{t} {n}' for t, n in self.recording.counts.items())
        self.recording.close()
        print(f'cell_recorder: wrote {self.recording.path}: {counts or "nothing"}', flush=True)
        if missing:
            print(f'cell_recorder: never seen: {", ".join(missing)}', flush=True)


def main(args=None):
    node_main.entry(CellRecorder, args=args, fatal=(ValueError, OSError))


if __name__ == '__main__':
    main()
