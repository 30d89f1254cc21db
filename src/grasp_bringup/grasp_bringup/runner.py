"""Start ROS nodes as processes, the way ``ros2 run`` and ``ros2 launch`` do.

Used by ``./cell run`` (one node) and ``./cell up`` (a whole cell description). No rclpy
import: a node's executable is found through the ament index, exactly as ros2run does
(``<prefix of PKG>/lib/PKG/EXE``).
"""

import contextlib
import os
import signal
import subprocess
import sys
import threading
import time

from ament_index_python.packages import PackageNotFoundError, get_package_prefix

from grasp_bringup import isolation


class RunnerError(RuntimeError):
    """A node cannot be started; the message is one line for the user."""


def find_executable(package, executable):
    """Return the path of PKG's executable EXE, as ``ros2 run PKG EXE`` resolves it."""
    try:
        prefix = get_package_prefix(package)
    except (PackageNotFoundError, ValueError):
        raise RunnerError(f"package '{package}' not found") from None
    base = os.path.join(prefix, 'lib', package)
    path = os.path.join(base, executable)
    if os.sep in executable or not (os.path.isfile(path) and os.access(path, os.X_OK)):
        available = sorted(
            e
            for e in (os.listdir(base) if os.path.isdir(base) else [])
            if os.access(os.path.join(base, e), os.X_OK)
        )
        hint = f' (it has: {", ".join(available)})' if available else ''
        raise RunnerError(f"no executable '{executable}' in package '{package}'{hint}")
    return path


def _die_with_parent():
    """In the child before exec: get SIGTERM when the runner dies, however it dies
    (prctl PR_SET_PDEATHSIG), so that no node outlives a killed cell."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGTERM, 0, 0, 0)  # PR_SET_PDEATHSIG = 1
    except (OSError, AttributeError):
        pass


class _Child:
    def __init__(self, name, argv, env, output):
        self.name = name
        self.last_line = ''  # what the node said last: why it ended, when it says so
        self.process = subprocess.Popen(
            argv,
            env=env,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            start_new_session=True,
            preexec_fn=_die_with_parent,
        )
        self._pump = threading.Thread(target=self._forward, args=(output,), daemon=True)
        self._pump.start()

    def _forward(self, output):
        prefix = f'[{self.name}] '.encode()
        for line in iter(self.process.stdout.readline, b''):
            if line.strip():
                self.last_line = line.decode(errors='replace').strip()
            output.write(prefix + line)
            output.flush()

    def signal(self, sig):
        if self.process.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(self.process.pid, sig)

    def join_output(self):
        self._pump.join(timeout=2.0)


class Cell:
    """A set of node processes that live and die together."""

    def __init__(self, description, env=None, output=None, prefix=()):
        """``prefix``: a command every node is run under, its arguments before the node's
        (``nsenter --net=...``: the nodes run in another network namespace, tests'
        second host)."""
        self.description = description
        self.prefix = list(prefix)
        self.env = dict(os.environ if env is None else env)
        self.output = output or sys.stdout.buffer
        self.children = []
        self._stop = threading.Event()
        self.reason = ''

    def commands(self):
        """Return ``(name, argv)`` for every node; raises RunnerError before starting any."""
        result = []
        for node in self.description.nodes:
            exe = find_executable(node.package, node.executable)
            result.append(
                (
                    node.label,
                    [
                        *self.prefix,
                        exe,
                        *node.arguments,
                        *node.ros_arguments(self.description.namespace),
                    ],
                )
            )
        return result

    def request_stop(self, reason=''):
        if not self._stop.is_set():
            self.reason = reason
        self._stop.set()

    def run(self, poll_period=0.1, stop_timeout=10.0):
        """Start every node, wait until one exits or a stop is requested, stop the rest.

        Returns ``(exit_code, message)``: 0 when stopped on request, 1 when a node died.
        """
        commands = self.commands()
        # what dead participants left in /dev/shm (a crashed or killed run) goes first
        isolation.clean_shared_memory()
        for name, argv in commands:
            self.children.append(_Child(name, argv, self.env, self.output))
        dead = None
        while not self._stop.is_set():
            for child in self.children:
                code = child.process.poll()
                if code is not None:
                    child.join_output()
                    dead = (child.name, code, child.last_line)
                    break
            if dead:
                break
            self._stop.wait(poll_period)
        self.stop(stop_timeout)
        isolation.clean_shared_memory()  # and what this cell's killed nodes left
        if dead:
            name, code, last = dead
            # a node that ended itself says why last; one killed by a signal said nothing of it
            said = f' (it said: {last})' if last and code > 0 else ''
            return 1, f"node '{name}' exited with code {code}{said}; stopped the others"
        return 0, self.reason or 'stopped'

    def stop(self, timeout=10.0):
        """SIGINT every node (rclpy shuts down cleanly on it), then SIGTERM, then SIGKILL."""
        for sig, wait in ((signal.SIGINT, timeout), (signal.SIGTERM, 3.0), (signal.SIGKILL, 3.0)):
            alive = [c for c in self.children if c.process.poll() is None]
            if not alive:
                break
            for child in alive:
                child.signal(sig)
            deadline = time.monotonic() + wait
            for child in alive:
                with contextlib.suppress(subprocess.TimeoutExpired):
                    child.process.wait(max(0.0, deadline - time.monotonic()))
        for child in self.children:
            child.join_output()

    def exit_codes(self):
        return {c.name: c.process.returncode for c in self.children}
