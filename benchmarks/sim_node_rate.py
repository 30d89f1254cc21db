"""Physics steps per wall second of the simulator node with its streams taken: the rate a
learning loop's motions get, without the rest of the cell's noise.
Run: ./cell bench sim_node_rate [--seconds S] [--repeats K] [--env NAME=VALUE ...]

Starts ``grasp_sim sim_node`` (the cell's sim.yaml) and two subscriber processes: a driver
that takes /clock, joint_states and the wrench (as the executor does) and sends the arm a
new 0.5 s motion whenever the last one has ended, and a listener that takes joint_states
and the wrench (as the valuation does). The driver prints the sim time per wall second
over ``--seconds`` of wall time after a warm-up, and the steps per second that makes.
``--env`` sets a variable for all three processes (e.g.
RMW_FASTRTPS_PUBLICATION_MODE=ASYNCHRONOUS); with several, each runs in turn,
``--repeats`` times, alternated with the plain run. ``--busy-core`` adds a run beside a
single-threaded process that keeps one core busy (matrix products), as the cell's other
nodes do.
"""

import argparse
import os
import subprocess
import sys
import time

JOINTS = [f'panda_joint{i}' for i in range(1, 8)]
POSES = ([0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8], [0.3, -0.1, 0.2, -2.0, 0.1, 2.1, 0.6])


def listen(seconds):
    import rclpy
    from geometry_msgs.msg import WrenchStamped
    from sensor_msgs.msg import JointState

    rclpy.init()
    node = rclpy.create_node('rate_listener')
    node.create_subscription(JointState, 'joint_states', lambda m: None, 10)
    node.create_subscription(
        WrenchStamped, 'force_torque_sensor_broadcaster/wrench', lambda m: None, 200
    )
    end = time.monotonic() + seconds
    try:
        while time.monotonic() < end and rclpy.ok():
            rclpy.spin_once(node, timeout_sec=0.1)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        return  # stopped by the benchmark
    rclpy.try_shutdown()


def drive(seconds, warmup):
    import rclpy
    from builtin_interfaces.msg import Duration
    from geometry_msgs.msg import WrenchStamped
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    rclpy.init()
    node = rclpy.create_node('rate_driver')
    state = dict(sim=None, end=None, k=0, samples=[])
    trajectory = node.create_publisher(JointTrajectory, 'arm_controller/joint_trajectory', 10)

    def on_clock(msg):
        now = msg.clock.sec + msg.clock.nanosec * 1e-9
        state['sim'] = now
        state['samples'].append((time.monotonic(), now))
        if state['end'] is None or now >= state['end']:
            state['k'] += 1
            msg = JointTrajectory(joint_names=JOINTS)
            point = JointTrajectoryPoint(positions=POSES[state['k'] % 2])
            point.time_from_start = Duration(sec=0, nanosec=500_000_000)
            msg.points = [point]
            trajectory.publish(msg)
            state['end'] = now + 0.55

    node.create_subscription(Clock, '/clock', on_clock, 10)
    node.create_subscription(JointState, 'joint_states', lambda m: None, 10)
    node.create_subscription(
        WrenchStamped, 'force_torque_sensor_broadcaster/wrench', lambda m: None, 200
    )
    give_up = time.monotonic() + warmup + seconds + 30  # wall s: the simulator's start too
    while time.monotonic() < give_up and rclpy.ok():
        rclpy.spin_once(node, timeout_sec=0.1)
        samples = state['samples']
        if samples and samples[-1][0] - samples[0][0] >= warmup + seconds:
            break
    samples = [s for s in state['samples'] if s[0] >= state['samples'][0][0] + warmup]
    rclpy.shutdown()
    if len(samples) < 2:
        print('no /clock from the simulator')
        return 1
    (w0, s0), (w1, s1) = samples[0], samples[-1]
    rate = (s1 - s0) / (w1 - w0)
    from grasp_sim.cell_sim import SimConfig  # the node's physics step (sim.yaml sets none)

    step = SimConfig.time_step
    print(f'{rate:.3f} sim s per wall s, {rate / step:.0f} steps/s, {len(JOINTS)} joints')
    return 0


def busy(seconds):
    import numpy as np

    a = np.random.default_rng(0).random((300, 300))
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        a @ a


def one_run(seconds, warmup, extra):
    extra = dict(extra)
    burner = None
    busy_core = extra.pop('BUSY_CORE', None)
    env = dict(os.environ, **extra)
    if busy_core:
        one_thread = dict(env, OPENBLAS_NUM_THREADS='1', OMP_NUM_THREADS='1')
        burner = subprocess.Popen(
            [sys.executable, __file__, '--role', 'busy', '--seconds', str(seconds + warmup + 30)],
            env=one_thread,
        )
    root = os.environ.get('CELL_ROOT', os.getcwd())
    sim = subprocess.Popen(
        [
            sys.executable,
            '-m',
            'grasp_sim.sim_node',
            '--ros-args',
            '--params-file',
            os.path.join(root, 'src', 'grasp_sim', 'config', 'sim.yaml'),
            '-p',
            'pause_when_idle:=0.0',
        ],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    listener = subprocess.Popen(
        [sys.executable, __file__, '--role', 'listen', '--seconds', str(seconds + warmup + 20)],
        env=env,
    )
    try:
        out = subprocess.run(
            [
                sys.executable,
                __file__,
                '--role',
                'drive',
                '--seconds',
                str(seconds),
                '--warmup',
                str(warmup),
            ],
            env=env,
            capture_output=True,
            text=True,
            timeout=seconds + warmup + 60,
        ).stdout.strip()
    finally:
        for p in (sim, listener, burner):
            if p is not None:
                p.terminate()
                p.wait(10)
    return out


def main():
    parser = argparse.ArgumentParser(prog='./cell bench sim_node_rate')
    parser.add_argument('--seconds', type=float, default=20.0)
    parser.add_argument('--warmup', type=float, default=8.0)
    parser.add_argument('--repeats', type=int, default=1)
    parser.add_argument('--env', nargs='*', default=[], metavar='NAME=VALUE')
    parser.add_argument('--busy-core', action='store_true', help='also beside a busy core')
    parser.add_argument('--role', choices=['listen', 'drive', 'busy'], help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.role == 'listen':
        return listen(args.seconds)
    if args.role == 'drive':
        return drive(args.seconds, args.warmup)
    if args.role == 'busy':
        return busy(args.seconds)
    variants = [('plain', {})] + [(e, dict([e.split('=', 1)])) for e in args.env]
    if args.busy_core:
        variants.append(('beside a busy core', {'BUSY_CORE': '1'}))
    print(f'sim_node stepping with its streams taken ({args.seconds:g} s of wall time each):')
    for k in range(args.repeats):
        for name, extra in variants if k % 2 == 0 else variants[::-1]:
            print(f'  {name:45s}: {one_run(args.seconds, args.warmup, extra)}', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
