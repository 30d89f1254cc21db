"""The one `main()` of every node: start, spin, and end cleanly on SIGINT or SIGTERM.

`ros2 launch` sends SIGINT to the process group on Ctrl-C and then its own SIGINT (later
SIGTERM) to each node; a node's clean-up must survive these second signals and exit 0.
rclpy's signal handler shuts the context down and wakes the executors; once spinning has
ended, further SIGINT/SIGTERM are ignored while the executors stop, the node closes what
it owns (`close()`: stores, the simulation) and is destroyed.
"""

import faulthandler
import signal
import sys
import threading


def run(make_node, args=None, *, threads=1, loop=None, fatal=(ValueError,), side_nodes=None):
    """Run one node process; returns (and, from an entry point, exits with) 0 on a signal.

    make_node(): builds the node after rclpy.init; an exception of `fatal` is logged as
        the reason the node cannot start (exit 1), without a traceback.
    threads: 1 for a SingleThreadedExecutor, more for a MultiThreadedExecutor.
    loop(node): a blocking body for the main thread (the simulator's stepping); the
        executor then spins in a thread of its own.
    side_nodes(node): [node, ...] of the same process, each spun by a SingleThreadedExecutor
        in a thread of its own (high-rate subscriptions kept off the main executor).
    """
    import rclpy
    from rclpy.executors import (
        ExternalShutdownException,
        MultiThreadedExecutor,
        SingleThreadedExecutor,
    )

    faulthandler.register(signal.SIGUSR1)  # kill -USR1 <pid>: every thread's stack
    rclpy.init(args=args)
    try:
        node = make_node()
    except fatal as error:
        rclpy.logging.get_logger('node_main').fatal(f'cannot start: {error}')
        rclpy.try_shutdown()
        return 1
    executor = MultiThreadedExecutor(num_threads=threads) if threads > 1 else None
    executor = executor or SingleThreadedExecutor()
    executor.add_node(node)
    side = []
    for extra in side_nodes(node) if side_nodes else ():
        side_executor = SingleThreadedExecutor()
        side_executor.add_node(extra)
        threading.Thread(target=side_executor.spin, daemon=True).start()
        side.append((side_executor, extra))
    code = 0
    try:
        if loop is None:
            executor.spin()
        else:
            threading.Thread(target=executor.spin, daemon=True).start()
            loop(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if rclpy.ok():  # an error while running, not a call racing the shutdown
            code = 1
            raise
    finally:
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, signal.SIG_IGN)
        for ex, _ in side:
            ex.shutdown(timeout_sec=1.0)
        executor.shutdown(timeout_sec=1.0)
        close = getattr(node, 'close', None)
        if close is not None:
            close()
        for _, extra in side:
            extra.destroy_node()
        node.destroy_node()
        rclpy.try_shutdown()
    return code


def entry(make_node, **options):
    """An entry point's body: `def main(args=None): entry(MyNode, args=args, ...)`."""
    sys.exit(run(make_node, **options))
