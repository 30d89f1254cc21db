"""Keep DDS on this machine: private network namespaces and per-run domain ids.

No rclpy import. ``./cell test`` and ``./cell learn`` re-execute themselves under
``unshare -rn`` (a user and network namespace holding only loopback) unless the current
namespace already has nothing but loopback; where unshare is not allowed they go on
with ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` alone and say so.
"""

import fcntl
import os
import shutil
import socket
import struct
import subprocess
import sys
import tempfile

_SIOCGIFFLAGS = 0x8913
_SIOCSIFFLAGS = 0x8914
_IFF_UP = 0x1
ISOLATED_ENV = 'CELL_NETNS'


def interfaces():
    """Names of the network interfaces of the current namespace.

    Asked of the kernel (if_nameindex), not read from /sys/class/net, which shows the
    namespace /sys was mounted in.
    """
    return sorted(name for _, name in socket.if_nameindex())


def only_loopback():
    return interfaces() == ['lo']


def loopback_up():
    """Bring ``lo`` up in a fresh namespace (needs no ``ip`` binary)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        request = struct.pack('16sh', b'lo', 0)
        flags = struct.unpack('16sh', fcntl.ioctl(sock, _SIOCGIFFLAGS, request))[1]
        if not flags & _IFF_UP:
            fcntl.ioctl(sock, _SIOCSIFFLAGS, struct.pack('16sh', b'lo', flags | _IFF_UP))


def unshare_allowed():
    unshare = shutil.which('unshare')
    if not unshare:
        return False
    return (
        subprocess.run(
            [unshare, '-rn', 'true'], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
        ).returncode
        == 0
    )


def isolate_or_continue(argv, log=sys.stderr):
    """Re-exec ``argv`` in a private network namespace, or return if that is not needed.

    In the re-executed process (marked by CELL_NETNS=1) loopback is brought up first.
    """
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    if os.environ.get(ISOLATED_ENV) == '1':
        loopback_up()
        return
    if only_loopback():
        return
    if not unshare_allowed():
        print(
            'cell: warning: unshare -rn is not allowed here; running without a private '
            'network namespace (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST only)',
            file=log,
        )
        return
    os.environ[ISOLATED_ENV] = '1'
    os.execvp('unshare', ['unshare', '-rn', *argv])


class DomainLease:
    """Hold a ROS_DOMAIN_ID no other run on this machine holds, while the lease is open.

    Fast DDS's shared-memory transport crosses network namespaces, so parallel test runs
    are kept apart by domain id, leased through lock files.
    """

    def __init__(self, first=1, last=100, directory=None):
        self.directory = directory or os.path.join(tempfile.gettempdir(), 'cell-domains')
        self.range = range(first, last + 1)
        self.domain_id = None
        self._file = None

    def __enter__(self):
        os.makedirs(self.directory, exist_ok=True)
        start = os.getpid() % len(self.range)
        for k in range(len(self.range)):
            domain = self.range[(start + k) % len(self.range)]
            handle = open(os.path.join(self.directory, f'{domain}.lock'), 'w')
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                handle.close()
                continue
            self._file, self.domain_id = handle, domain
            return self
        raise RuntimeError('no free ROS domain id: every lease is held')

    def __exit__(self, *exc):
        if self._file:
            self._file.close()
        return False


def clean_shared_memory(timeout=60.0):
    """Remove the shared-memory files of DDS participants that are gone: ``fastdds shm
    clean`` (Fast DDS's own tool; it leaves every segment and port whose lock a live
    process holds). A node that exits without closing its participant (SIGKILL, a crash,
    the Fast DDS clean-up hang ``node_main`` cuts short) leaves its 32 MB segment
    (config/fastdds.xml) and port files in /dev/shm: memory that is never given back, and
    port files a new participant of the same domain opens again. Returns the tool's
    report lines ('' where it is not installed or failed)."""
    tool = shutil.which('fastdds')
    if tool is None:
        return ''
    try:
        done = subprocess.run(
            [tool, 'shm', 'clean'], capture_output=True, text=True, timeout=timeout
        )
    except (OSError, subprocess.SubprocessError):
        return ''
    if done.returncode != 0:
        return ''
    return ' '.join(line.strip() for line in done.stdout.splitlines()[1:] if line.strip())
