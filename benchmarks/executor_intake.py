"""CPU per message of an rclpy subscriber to the streams the executor's intake and the
valuation take (WrenchStamped and JointState), by executor.
Run: ./cell bench executor_intake [--messages N] [--rate HZ] [--timeout S]

For each executor (rclpy's SingleThreadedExecutor, grasp_common.intake's polling loop,
rclpy's experimental EventsExecutor) a
subscriber process spins it on a thread, a publisher process sends ``--messages`` of
each type at ``--rate`` Hz, and the subscriber prints its own CPU seconds per message
received. A subscriber that gives no answer within ``--timeout`` s of wall time is
reported and killed.
"""

import argparse
import os
import subprocess
import sys
import threading
import time


def publish(messages, rate):
    import rclpy
    from geometry_msgs.msg import WrenchStamped
    from sensor_msgs.msg import JointState

    rclpy.init()
    node = rclpy.create_node('intake_publisher')
    wrench = node.create_publisher(WrenchStamped, 'intake/wrench', 100)
    joints = node.create_publisher(JointState, 'intake/joint_states', 100)
    time.sleep(2.0)  # discovery
    state = JointState(name=[f'joint{i}' for i in range(9)])
    state.position = state.velocity = state.effort = [0.0] * 9
    for _ in range(messages):
        wrench.publish(WrenchStamped())
        joints.publish(state)
        time.sleep(1.0 / rate)
    time.sleep(1.0)


def subscribe(kind, messages):
    import rclpy
    from geometry_msgs.msg import WrenchStamped
    from sensor_msgs.msg import JointState

    rclpy.init()
    node = rclpy.create_node('intake_subscriber')
    count = [0]

    def taken(_):
        count[0] += 1

    subscriptions = [
        node.create_subscription(WrenchStamped, 'intake/wrench', taken, 100),
        node.create_subscription(JointState, 'intake/joint_states', taken, 100),
    ]
    if kind == 'polling':
        from grasp_common.intake import PollingIntake

        intake = PollingIntake(subscriptions)
        threading.Thread(target=intake.run, args=(rclpy.ok,), daemon=True).start()
        executor = None
    elif kind == 'events':
        from rclpy.experimental import EventsExecutor

        executor = EventsExecutor()
    else:
        executor = rclpy.executors.SingleThreadedExecutor()
    if executor is not None:
        executor.add_node(node)
        threading.Thread(target=executor.spin, daemon=True).start()
    while count[0] == 0:
        time.sleep(0.01)
    cpu, first = time.process_time(), count[0]
    while count[0] < 1.8 * messages:
        time.sleep(0.05)
    time.sleep(1.5)  # the stream's end
    received = count[0] - first
    print(f'{received} {(time.process_time() - cpu) / max(received, 1)}', flush=True)
    os._exit(0)


def main():
    parser = argparse.ArgumentParser(prog='./cell bench executor_intake')
    parser.add_argument('--messages', type=int, default=3000, help='of each type')
    parser.add_argument('--rate', type=float, default=500.0, help='Hz, of each type')
    parser.add_argument('--timeout', type=float, default=60.0, help='s for each executor')
    parser.add_argument(
        '--executors',
        nargs='+',
        default=['single_threaded', 'polling', 'events'],
        choices=['single_threaded', 'polling', 'events'],
    )
    parser.add_argument('--role', help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.role == 'publisher':
        return publish(args.messages, args.rate)
    if args.role:
        return subscribe(args.role, args.messages)
    common = ['--messages', str(args.messages), '--rate', str(args.rate)]
    print(
        f'rclpy subscriber, WrenchStamped + JointState at {args.rate:g} Hz each, '
        f'{args.messages} of each:'
    )
    for kind in args.executors:
        subscriber = subprocess.Popen(
            [sys.executable, __file__, '--role', kind, *common],
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            text=True,
        )
        publisher = subprocess.Popen([sys.executable, __file__, '--role', 'publisher', *common])
        try:
            out, _ = subscriber.communicate(timeout=args.timeout)
            received, cpu = out.split()
            print(
                f'  {kind:16s}: {int(received)} messages, {float(cpu) * 1e6:5.0f} us of CPU each'
            )
        except (subprocess.TimeoutExpired, ValueError):
            subscriber.kill()
            subscriber.wait()
            print(f'  {kind:16s}: no answer in {args.timeout:g} s (killed)')
        publisher.kill()
        publisher.wait()
    return 0


if __name__ == '__main__':
    sys.exit(main())
