"""Recording ROS 2 messages to MCAP, the format rosbag2 and Foxglove read. No rclpy.

`Recording` writes serialized (CDR) messages as they arrive off the wire, one channel per
topic with a ``ros2msg`` schema: the type's .msg text followed by that of every type it
uses, each after a line of 80 ``=`` and ``MSG: pkg/Type`` (the layout rosbag2's MCAP
storage writes, so `ros2 bag info`/`play` and Foxglove decode it). `flush()` finishes the
chunk in progress: a recorder that flushes every second loses at most a second to a crash.
"""

import os
import re

from mcap.writer import CompressionType, Writer

_SEPARATOR = '=' * 80
_NESTED = re.compile(r'([A-Za-z]\w*/(?:msg/)?[A-Za-z]\w*)')


def nested_types(fields):
    """The message types ('pkg/Type') named in rosidl's field types: 'std_msgs/Header',
    'sequence<geometry_msgs/Point>', 'grasp_msgs/Segment[2]', ... in order of appearance."""
    found = []
    for kind in fields.values():
        for name in _NESTED.findall(kind):
            package, _, type_name = name.rpartition('/')
            name = f'{package.split("/")[0]}/{type_name}'
            if name not in found:
                found.append(name)
    return found


def message_definition(type_name, msg_text, fields_of):
    """The ros2msg schema text of `type_name` ('pkg/msg/Type' or 'pkg/Type').

    msg_text(pkg, Type): the .msg file's text; fields_of(pkg, Type): rosidl's
    get_fields_and_field_types() of it (the dependencies are read from these)."""
    package, *_, name = type_name.split('/')
    parts, done, todo = [msg_text(package, name)], {f'{package}/{name}'}, []
    todo.extend(nested_types(fields_of(package, name)))
    while todo:
        dependency = todo.pop(0)
        if dependency in done:
            continue
        done.add(dependency)
        pkg, dep = dependency.split('/')
        parts.append(f'{_SEPARATOR}\nMSG: {pkg}/{dep}\n{msg_text(pkg, dep)}')
        todo.extend(nested_types(fields_of(pkg, dep)))
    return '\n'.join(part.rstrip('\n') for part in parts) + '\n'


class Recording:
    """One MCAP file being written; `close()` writes its summary (the index)."""

    def __init__(self, path, compression='zstd'):
        directory = os.path.dirname(os.path.abspath(path))
        os.makedirs(directory, exist_ok=True)
        self.path = path
        self._file = open(path, 'wb')  # noqa: SIM115 (open while recording; close() closes it)
        kind = {'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4}.get(compression)
        if kind is None and compression != 'none':
            raise ValueError(f"compression '{compression}' is not one of zstd, lz4, none")
        self._writer = Writer(self._file, compression=kind or CompressionType.NONE)
        self._writer.start(profile='ros2', library='grasp_bringup.recording')
        self._channels = {}
        self.counts = {}

    def add_topic(self, topic, type_name, definition):
        """Register `topic` of `type_name` ('pkg/msg/Type') with its ros2msg definition."""
        if topic in self._channels:
            return
        schema = self._writer.register_schema(type_name, 'ros2msg', definition.encode())
        self._channels[topic] = self._writer.register_channel(topic, 'cdr', schema)
        self.counts[topic] = 0

    def write(self, topic, data, log_time_ns, publish_time_ns=None):
        """A serialized (CDR) message of a registered topic, its times in ns."""
        self._writer.add_message(
            self._channels[topic],
            log_time=int(log_time_ns),
            data=bytes(data),
            publish_time=int(log_time_ns if publish_time_ns is None else publish_time_ns),
            sequence=self.counts[topic],
        )
        self.counts[topic] += 1

    def flush(self):
        self._writer.flush()

    def close(self):
        if self._file.closed:
            return
        self._writer.finish()
        self._file.close()
