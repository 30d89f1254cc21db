"""cell_recorder writes what the simulator publishes to an MCAP file that a reader decodes:
channels with their ros2msg schemas, every message deserializable with its own type."""

import json
import math
import threading

from mcap.reader import NonSeekingReader, make_reader
from rclpy.qos import DurabilityPolicy, QoSProfile
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from grasp_bringup import cell_description, recording, runner
from grasp_bringup.testing import SIM_NODE, leave_graph, spin_until, write_cell

TOPICS = ['joint_states', 'force_torque_sensor_broadcaster/wrench', '/clock', 'not/there']


def test_the_definition_carries_every_nested_type_once():
    texts = {
        ('pkg', 'Outer'): 'std_msgs/Header header\npkg/Inner[] inner\n',
        ('pkg', 'Inner'): 'builtin_interfaces/Time stamp\n',
        ('std_msgs', 'Header'): 'builtin_interfaces/Time stamp\nstring frame_id\n',
        ('builtin_interfaces', 'Time'): 'int32 sec\nuint32 nanosec\n',
    }
    fields = {
        ('pkg', 'Outer'): {'header': 'std_msgs/Header', 'inner': 'sequence<pkg/Inner>'},
        ('pkg', 'Inner'): {'stamp': 'builtin_interfaces/Time'},
        ('std_msgs', 'Header'): {'stamp': 'builtin_interfaces/Time', 'frame_id': 'string'},
        ('builtin_interfaces', 'Time'): {'sec': 'int32', 'nanosec': 'uint32'},
    }
    text = recording.message_definition(
        'pkg/msg/Outer', lambda p, n: texts[(p, n)], lambda p, n: fields[(p, n)]
    )
    assert text.startswith('std_msgs/Header header\npkg/Inner[] inner\n' + '=' * 80)
    assert [line for line in text.splitlines() if line.startswith('MSG: ')] == [
        'MSG: std_msgs/Header',
        'MSG: pkg/Inner',
        'MSG: builtin_interfaces/Time',
    ]


def test_a_recording_of_the_simulator_reads_back(probe, tmp_path):
    path = tmp_path / 'cell.mcap'
    settings = tmp_path / 'recorder.yaml'
    topics = ', '.join(f"'{t}'" for t in TOPICS)
    settings.write_text(
        f"/**:\n  ros__parameters:\n    topics: [{topics}]\n    path: '{path}'\n"
        '    flush_period: 0.2\n'
    )
    recorder = {
        'name': 'cell_recorder',
        'package': 'grasp_bringup',
        'executable': 'cell_recorder',
        'parameters': [str(settings)],
        'use_sim_time': False,
    }
    cell = runner.Cell(cell_description.load(write_cell(tmp_path, [SIM_NODE, recorder])))
    outcome = {}
    thread = threading.Thread(target=lambda: outcome.update(result=cell.run()), daemon=True)
    thread.start()
    try:

        def recorded():  # the flushed chunks of a file still being written hold enough
            seen = []
            if path.exists():
                with open(path, 'rb') as f:
                    try:
                        for _, channel, _ in NonSeekingReader(f).iter_messages(
                            log_time_order=False
                        ):
                            seen.append(channel.topic)
                    except Exception:  # the end: a chunk not written yet, no footer
                        pass
            return all(seen.count(t) >= 20 for t in ('/joint_states', '/clock'))

        assert spin_until(probe, recorded, 60.0), outcome
        # what it says it has written (the learn job waits on it before a stop)
        said = {}
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        probe.create_subscription(
            String, '/cell_recorder/counts', lambda m: said.update(json.loads(m.data)), latched
        )
        assert spin_until(probe, lambda: said.get('/joint_states', 0) >= 20, 30.0), said
    finally:
        leave_graph(probe)  # before the cell's nodes leave (testing.leave_graph)
        cell.request_stop('test over')
        thread.join(30.0)
    assert outcome['result'][0] == 0, outcome
    with open(path, 'rb') as f:
        reader = make_reader(f)
        summary = reader.get_summary()  # written on the stop: the file is complete
        channels = {c.topic: summary.schemas[c.schema_id] for c in summary.channels.values()}
        assert set(channels) == {
            '/joint_states',
            '/force_torque_sensor_broadcaster/wrench',
            '/clock',
        }
        assert channels['/joint_states'].name == 'sensor_msgs/msg/JointState'
        assert channels['/joint_states'].encoding == 'ros2msg'
        assert b'MSG: std_msgs/Header' in channels['/joint_states'].data
        last = None
        for _, _, message in reader.iter_messages(topics=['/joint_states']):
            last = deserialize_message(message.data, JointState)
        assert last is not None and len(last.name) == len(last.position) >= 7
        assert all(math.isfinite(p) for p in last.position)
        assert summary.statistics.channel_message_counts
        written = {
            summary.channels[k].topic: n
            for k, n in summary.statistics.channel_message_counts.items()
        }
        assert 20 <= said['/joint_states'] <= written['/joint_states']
