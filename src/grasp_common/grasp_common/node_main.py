"""The one `main()` of every node: start, spin, and end cleanly on SIGINT or SIGTERM.

`ros2 launch` sends SIGINT to the process group on Ctrl-C and then its own SIGINT (later
SIGTERM) to each node; a node's clean-up must survive these second signals and exit 0.
rclpy's signal handler shuts the context down and wakes the executors; once spinning has
ended, further SIGINT/SIGTERM are ignored while the executors stop, the node closes what
it owns (`close()`: stores, the simulation) and is destroyed.
"""

import contextlib
import faulthandler
import os
import signal
import sys
import threading
import traceback

from grasp_common import native_watchdog
from grasp_common.heartbeat import TOPIC as HEARTBEAT_TOPIC
from grasp_common.heartbeat import Beats


def run(make_node, args=None, *, threads=1, loop=None, fatal=(ValueError,), side_nodes=None):
    """Run one node process; returns (and, from an entry point, exits with) 0 on a signal.

    make_node(): builds the node after rclpy.init; an exception of `fatal` is logged as
        the reason the node cannot start (exit 1), without a traceback.
    threads: 1 for a SingleThreadedExecutor, more for a MultiThreadedExecutor.
    loop(node): a blocking body for the main thread (the simulator's stepping); the
        executor then spins in a thread of its own.
    side_nodes(node): [node, ...] of the same process holding only subscriptions, taken in
        a thread of its own by a ``grasp_common.intake.PollingIntake`` (high-rate streams
        kept off the main executor, and off any rclpy executor: cheaper per message).
    """
    import rclpy
    from rclpy.executors import (
        ExternalShutdownException,
        MultiThreadedExecutor,
        SingleThreadedExecutor,
    )

    from grasp_common.clock import guard as guard_clock

    faulthandler.register(signal.SIGUSR1)  # kill -USR1 <pid>: every thread's stack
    # rclpy's handler shuts the context down and then calls the handler it replaced; a
    # Python handler that does nothing keeps KeyboardInterrupt from cutting into rclpy's
    # own code (a half-made Task, a destroy_node): the shutdown ends spinning instead.
    _STOP.clear()
    _FAILED.clear()
    _EXIT_CODE[0] = 0
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _stop_requested)
    rclpy.init(args=args)
    if _STOP.is_set():  # a signal before rclpy's handler was there: stop now
        _ignore_signals()
        rclpy.try_shutdown()
        return 0
    # the executors first: one made while a signal shuts the context down fails half-built
    executor = MultiThreadedExecutor(num_threads=threads) if threads > 1 else None
    executor = executor or SingleThreadedExecutor()
    try:
        node = make_node()
        guard_clock(node)  # a bad /clock message is logged, not a dead node (issue 44)
    except BaseException as error:
        stopped = isinstance(error, KeyboardInterrupt) or not rclpy.ok()
        if stopped:  # a signal while starting: a stop, not a failure
            _ignore_signals()
        elif isinstance(error, fatal):
            rclpy.logging.get_logger('node_main').fatal(f'cannot start: {error}')
        executor.shutdown(timeout_sec=1.0)
        rclpy.try_shutdown()
        if stopped:
            return 0
        if isinstance(error, fatal):
            return 1
        raise
    side, code = side_nodes(node) if side_nodes else [], 0
    spinners, taking = [], threading.Event()  # taking: set while the side nodes' intake may run
    taking.set()
    try:
        _start_heartbeat(node, side)
        executor.add_node(node)
        if side:
            spinners.append(threading.Thread(target=_take, args=(side, taking), daemon=True))
            spinners[-1].start()
        if loop is None:
            executor.spin()
        else:
            spinners.append(threading.Thread(target=_spin, args=(executor,), daemon=True))
            spinners[-1].start()
            loop(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if rclpy.ok():  # an error while running, not a call racing the shutdown
            code = 1
            raise
    finally:
        _ignore_signals()
        taking.clear()
        executor.shutdown(timeout_sec=1.0)
        close = getattr(node, 'close', None)
        if close is not None:
            close()
        # the actions' handles only once no executor thread can be inside a wait on them
        for spinner in spinners:
            spinner.join(timeout=2.0)
        with_actions = not any(spinner.is_alive() for spinner in spinners)
        watchdog = threading.Timer(
            CLEANUP_TIMEOUT, _exit_without_cleanup, args=(lambda: _exit_code(code),)
        )
        watchdog.daemon = True
        watchdog.start()
        # where the clean-up hangs holding the GIL, the Timer cannot run: the stacks, then
        # the exit, from threads of C (native_watchdog)
        faulthandler.dump_traceback_later(CLEANUP_TIMEOUT + 1.0, file=sys.stderr)
        backstop = native_watchdog.arm(CLEANUP_TIMEOUT + 2.0, _exit_code(code))
        for extra in side:
            destroy_node(extra, with_actions)
        destroy_node(node, with_actions)
        rclpy.try_shutdown()
        watchdog.cancel()
        faulthandler.cancel_dump_traceback_later()
        if backstop is not None:
            backstop.cancel()
    return _exit_code(code)


def _exit_code(code):
    """1 after a failed thread, else the code ``end`` asked for, else ``code``."""
    return 1 if _FAILED.is_set() else (_EXIT_CODE[0] or code)


def _exit_without_cleanup(exit_code):
    """End the process now: its DDS clean-up did not end within CLEANUP_TIMEOUT. Fast DDS's
    destruction of a participant can wait forever on a loaded machine (CI: a learner under
    SIGTERM, in rcl_node_fini); every learning step is committed before it is answered, so
    nothing is lost by leaving the rest to the operating system."""
    print(
        f'node_main: the DDS clean-up did not end within {CLEANUP_TIMEOUT:.0f} s; '
        'exiting without it',
        file=sys.stderr,
        flush=True,
    )
    sys.stdout.flush()
    os._exit(exit_code())


_STOP = threading.Event()
_FAILED = threading.Event()
_EXIT_CODE = [0]
_BEATS = Beats()
HEARTBEAT_PERIOD = 0.5  # s of steady time between a node's beats
CLEANUP_TIMEOUT = 10.0  # s of steady time the DDS clean-up of an ending node may take


def destroy_node(node, with_actions=True):
    """Destroy a node with its action clients and servers. rclpy's destroy_node leaves them
    (they are waitables) to the garbage collector, which may run after rclpy's shutdown, at
    the interpreter's exit: there Fast DDS's destruction of their readers waited forever
    (measured: ./cell learn hung at exit after writing its report). Call it only when no
    executor thread still spins the node (destroying an action under a running wait froze
    the process, GIL held): with_actions=False leaves them, as rclpy does."""
    for waitable in list(node.waitables) if with_actions else ():
        destroy = getattr(waitable, 'destroy', None)
        if destroy is not None:
            # already gone with a context shut down: nothing left to free
            with contextlib.suppress(Exception):
                destroy()
    node.destroy_node()


def companion_node(node, suffix):
    """A second node of ``node``'s process for a subscription that must not reach ``node``'s
    executor (a high-rate stream, or one read only now and then): named ``node``'s name +
    ``suffix``, in its namespace and context, without the process's arguments (``node``'s
    remappings would rename it too: subscribe it to ``node.resolve_topic_name(...)``) and
    without parameter services."""
    import rclpy

    return rclpy.create_node(
        node.get_name() + suffix,
        namespace=node.get_namespace(),
        context=node.context,
        use_global_arguments=False,
        start_parameter_services=False,
    )


def beat(thread):
    """Mark that `thread` of this process still runs: call it from every turn of a loop
    that node_main does not spin itself (the simulator's stepping loop calls beat('loop'))."""
    _BEATS.beat(thread)


def stop(code):
    """End this node process with exit code `code`, as a signal would: spinning stops, the
    node is closed and destroyed (cell_monitor ends the cell this way when a node hangs)."""
    import rclpy

    _EXIT_CODE[0] = code
    rclpy.try_shutdown()


def _start_heartbeat(node, side):
    """Beat on /cell/heartbeat from a steady timer of the main executor, with the silence of
    every other thread of the process (a side executor's own timer, the loop's beat())."""
    from rclpy.clock import Clock, ClockType

    from grasp_msgs.msg import Heartbeat

    _BEATS.clear()
    steady = Clock(clock_type=ClockType.STEADY_TIME)
    system = Clock(clock_type=ClockType.SYSTEM_TIME)  # beats are about the process, not sim time
    publisher = node.create_publisher(Heartbeat, HEARTBEAT_TOPIC, 10)
    name = node.get_fully_qualified_name()

    def send():
        _BEATS.beat('executor')
        silent = _BEATS.silent()
        msg = Heartbeat()
        msg.header.stamp = system.now().to_msg()
        msg.node = name
        msg.threads = list(silent)
        msg.silent = [float(s) for s in silent.values()]
        publisher.publish(msg)

    node.create_timer(HEARTBEAT_PERIOD, send, clock=steady)

    if side:  # from now on the side thread beats at each look of its intake (_take)
        _BEATS.beat('side')


def _stop_requested(signum, frame):
    """Python's part of a SIGINT/SIGTERM: rclpy's part has shut the context down; before
    rclpy.init installed it, run() sees the mark and stops."""
    _STOP.set()


def _ignore_signals():
    """From here on the process is ending: later SIGINT/SIGTERM must not cut its clean-up."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, signal.SIG_IGN)


def _spin(executor):
    """An executor's spin in a thread of its own; the context's shutdown ends it quietly."""
    from rclpy.executors import ExternalShutdownException

    try:
        executor.spin()
    except ExternalShutdownException:
        pass
    except Exception:
        _thread_failed()


def _thread_failed():
    """In a spinning thread's ``except``: unless the context is shutting down (a wait set or
    a handle of a context shut down), the thread gone is a broken node: end the process
    (exit 1), the error named."""
    import rclpy

    if rclpy.ok():
        traceback.print_exc()
        _FAILED.set()
        rclpy.try_shutdown()


def _take(nodes, taking):
    """The side nodes' subscriptions taken while ``taking`` is set and the context runs,
    beating 'side'."""
    import rclpy
    from rclpy.exceptions import InvalidHandle

    from grasp_common.intake import PollingIntake

    subscriptions = [sub for n in nodes for sub in n.subscriptions]
    intake = PollingIntake(subscriptions, on_look=lambda: _BEATS.beat('side'))
    try:
        intake.run(lambda: taking.is_set() and rclpy.ok())
    except InvalidHandle:  # a subscription destroyed as the node ends
        pass
    except Exception:
        _thread_failed()


def entry(make_node, **options):
    """An entry point's body: `def main(args=None): entry(MyNode, args=args, ...)`."""
    sys.exit(run(make_node, **options))
