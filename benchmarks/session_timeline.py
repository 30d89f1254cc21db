"""What a recorded session asked of the simulator, in order: each trajectory sent to the
arm, each trial phase, each camera pose at rest and observation, each valuation, and the
stretches the simulator stood paused, with their wall time (recording) and sim time
(header stamps).
Run: ./cell bench session_timeline SESSION.mcap [--from SIM_S] [--to SIM_S]

Make the recording with ``./cell learn --record --out DIR`` (DIR/session.mcap). A paused
simulator repeats its last joint state: a run of joint states with one stamp is printed
as one PAUSED line.
"""

import argparse
import importlib
import math
import sys

from mcap.reader import make_reader
from rclpy.serialization import deserialize_message

SKIPPED = {'/force_torque_sensor_broadcaster/wrench', '/cell/status'}


def message_type(name):
    package, _, kind = name.split('/')
    return getattr(importlib.import_module(f'{package}.msg'), kind)


def stamp_of(msg):
    header = getattr(msg, 'header', None)
    return None if header is None else header.stamp.sec + header.stamp.nanosec * 1e-9


def describe(topic, msg):
    if topic.endswith('/phase'):
        return f'{msg.trial_id} phase {msg.phase}'
    if topic.endswith('joint_trajectory'):
        end = msg.points[-1].time_from_start if msg.points else None
        span = end.sec + end.nanosec * 1e-9 if end else 0.0
        return f'{len(msg.points)} points over {span:.3f} s'
    if topic.endswith('observation'):
        return f'status {msg.status}'
    return ''


def main():
    parser = argparse.ArgumentParser(prog='./cell bench session_timeline')
    parser.add_argument('mcap')
    parser.add_argument('--from', dest='start', type=float, default=-math.inf, metavar='SIM_S')
    parser.add_argument('--to', dest='end', type=float, default=math.inf, metavar='SIM_S')
    args = parser.parse_args()
    try:
        stream = open(args.mcap, 'rb')  # noqa: SIM115 (opened apart for its error, closed by the with below)
    except OSError as error:
        print(f'session_timeline: {error}', file=sys.stderr)
        return 2
    types, first, last_joints, paused = {}, None, None, None
    print('    wall s      sim s  what')
    with stream:
        for schema, channel, record in make_reader(stream).iter_messages():
            first = record.log_time if first is None else first
            wall = (record.log_time - first) * 1e-9
            if channel.topic in SKIPPED:
                continue
            if schema.name not in types:
                types[schema.name] = message_type(schema.name)
            msg = deserialize_message(record.data, types[schema.name])
            sim = stamp_of(msg)
            if channel.topic == '/joint_states':
                if last_joints is not None and sim == last_joints:
                    paused = paused or (wall, sim)
                elif paused is not None:
                    if args.start <= paused[1] <= args.end:
                        print(
                            f'{paused[0]:10.3f} {paused[1]:10.3f}  PAUSED for '
                            f'{wall - paused[0]:.3f} s of wall time'
                        )
                    paused = None
                last_joints = sim
                continue
            at = sim if sim else (last_joints or 0.0)  # a trajectory's stamp 0 means now
            if args.start <= at <= args.end:
                print(f'{wall:10.3f} {at:10.3f}  {channel.topic} {describe(channel.topic, msg)}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
