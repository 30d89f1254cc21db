"""Signs of life: which threads of a node still run, and which nodes stopped answering.

The process table sees a node die, not a node that hangs: an executor stuck in a callback,
the simulator's stepping loop blocked on a lock, a process stopped. Each node process beats
(`grasp_common.node_main` sends grasp_msgs/Heartbeat on ``/cell/heartbeat`` from a timer of
its main executor, with how long each of its other threads has been silent), and
`cell_monitor` keeps a `HealthBook` of the beats. No rclpy here: the rules are unit-tested.
"""

import math
import threading
import time

# the topic every node beats on (absolute: one for the whole graph of a namespace-less cell)
TOPIC = '/cell/heartbeat'


class Beats:
    """A node's own record of when each of its threads last ran (steady clock, s).

    `beat(thread)` is cheap (one dict store under a lock); call it from every turn of a
    thread's loop. `silent()` gives, per thread, the seconds since its last beat.
    """

    def __init__(self, clock=time.monotonic):
        self._clock = clock
        self._last = {}
        self._lock = threading.Lock()

    def beat(self, thread):
        with self._lock:
            self._last[thread] = self._clock()

    def clear(self):
        with self._lock:
            self._last.clear()

    def silent(self):
        now = self._clock()
        with self._lock:
            return {name: max(0.0, now - at) for name, at in sorted(self._last.items())}


class HealthBook:
    """What `cell_monitor` knows of every node that has ever beaten.

    A node is unresponsive when no beat arrived for `timeout` seconds (its main executor
    stopped: a hung callback, a stopped process), or when a beat says one of its threads has
    been silent for longer than `timeout` (the simulator's loop, a side executor). A thread's
    silence is counted on from the last beat only while the node still beats (its last beat
    less than half the timeout ago): a stopped process, whose last beat gave its loop an age
    of a few tenths of a second on a loaded machine, is reported for its missing beats, not
    for its loop.
    """

    def __init__(self, timeout):
        if not (timeout > 0.0 and math.isfinite(timeout)):
            raise ValueError(f'timeout must be a positive finite number of seconds, got {timeout}')
        self.timeout = timeout
        self._nodes = {}  # node -> (last beat received, {thread: when it last ran})

    def record(self, node, threads, silent, now):
        """Record one beat received at `now` (the monitor's steady clock, s).

        Returns the reason when the beat is malformed (it is then ignored), else ''.
        """
        if not node:
            return 'a heartbeat without a node name'
        if len(threads) != len(silent):
            return f'heartbeat of {node}: {len(threads)} threads but {len(silent)} ages'
        if not all(math.isfinite(s) and s >= 0.0 for s in silent):
            return f'heartbeat of {node}: thread ages must be finite and >= 0'
        # when each thread was last known to run: the latest evidence wins, so that one stale
        # or forged beat claiming a long silence cannot outweigh the node's own fresh beats
        _, ran = self._nodes.get(node, (now, {}))
        for thread, quiet in zip(threads, silent, strict=True):
            ran[thread] = max(ran.get(thread, -math.inf), now - quiet)
        self._nodes[node] = (now, ran)
        return ''

    def forget_if_left(self, node, now):
        """Forget a node that is no longer on the graph if it left while still beating (its
        last beat less than half the timeout ago): a node that ends leaves the graph at
        once, one that hangs leaves it only when its DDS lease runs out, long after its last
        beat, and stays watched (so it is reported). True when forgotten."""
        received, _ = self._nodes.get(node, (None, None))
        if received is not None and now - received < self.timeout / 2:
            del self._nodes[node]
            return True
        return False

    def nodes(self):
        return sorted(self._nodes)

    def unresponsive(self, now):
        """[(node, what stopped answering), ...] for the nodes that stopped, by name."""
        found = []
        for node, (received, ran) in sorted(self._nodes.items()):
            quiet = now - received
            if quiet > self.timeout:
                found.append((node, f'no heartbeat for {quiet:.1f} s (its executor is stuck)'))
                continue
            # after the node's own silence passes half the timeout, only what its last beat
            # said: a thread already silent then for longer than the timeout
            until = now if quiet < self.timeout / 2 else received
            late = [(t, now - at) for t, at in ran.items() if until - at > self.timeout]
            if late:
                what = ', '.join(f'its {t} thread has not run for {s:.1f} s' for t, s in late)
                found.append((node, what))
        return found
