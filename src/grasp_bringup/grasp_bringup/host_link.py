"""Two hosts on one machine: a second network namespace joined to this one by a veth pair,
each end with an address of its own (issue 18's fleet across machines, tested here). No
rclpy.

Made from inside a private namespace (``./cell test`` runs in one, as root of its user
namespace): the second namespace is created by a holder process (``unshare -n``), the
link by ``ip link add ... type veth peer ... netns``, and a process is run on the other
host under :attr:`HostLink.prefix` (``nsenter --net``). Nothing is changed outside the
private namespace; both namespaces and the link vanish when the holder ends.

Fast DDS's shared-memory transport crosses network namespaces, so the processes on either
side are given :func:`dds_environment` (only UDP, that is only the link, and a discovery
range beyond localhost: both namespaces hold nothing but loopback and the link).
"""

import json
import os
import shutil
import subprocess
import time

from grasp_bringup import isolation


def dds_environment():
    """What a ROS process on either host needs: discovery beyond localhost, and Fast DDS's
    fleet profile (UDP on every interface, no shared memory: config/fastdds_hosts.xml)."""
    from ament_index_python.packages import get_package_share_directory

    profile = os.path.join(
        get_package_share_directory('grasp_bringup'), 'config', 'fastdds_hosts.xml'
    )
    return {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET', 'FASTRTPS_DEFAULT_PROFILES_FILE': profile}


class HostLinkUnavailable(RuntimeError):
    """This machine or namespace cannot make a second host (no tools, or not allowed)."""


def _tool(name):
    found = shutil.which(name) or shutil.which(name, path='/usr/sbin:/sbin')
    if not found:
        raise HostLinkUnavailable(f"'{name}' not found (Debian: iproute2, util-linux)")
    return found


class HostLink:
    """``with HostLink() as link: subprocess.run([*link.prefix, 'ip', 'addr'])``."""

    def __init__(self, local='10.77.0.1', remote='10.77.0.2', prefix_length=24, name='cl'):
        self.local, self.remote, self.prefix_length = local, remote, prefix_length
        self.network = f'{local.rsplit(".", 1)[0]}.0/{prefix_length}'
        self.local_device, self.remote_device = f'{name}-local', f'{name}-remote'
        self._holder = None

    def start(self):
        if not isolation.only_loopback():
            raise HostLinkUnavailable(
                'not in a private network namespace holding only loopback (./cell test is)'
            )
        self._ip, unshare, self._nsenter = _tool('ip'), _tool('unshare'), _tool('nsenter')
        self._holder = subprocess.Popen(
            [unshare, '-n', 'sleep', 'infinity'], stderr=subprocess.PIPE, text=True
        )
        mine = os.readlink('/proc/self/ns/net')
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline:
            if self._holder.poll() is not None:
                raise HostLinkUnavailable(
                    f'unshare -n is not allowed here: {self._holder.stderr.read().strip()}'
                )
            try:
                if os.readlink(f'/proc/{self._holder.pid}/ns/net') != mine:
                    break
            except OSError:
                pass
            time.sleep(0.02)
        else:
            self.stop()
            raise HostLinkUnavailable('the second namespace did not appear')
        try:
            self._run(
                'link', 'add', self.local_device, 'type', 'veth', 'peer', 'name',
                self.remote_device, 'netns', str(self._holder.pid),
            )  # fmt: skip
            for device, address, remote in (
                (self.local_device, self.local, False),
                (self.remote_device, self.remote, True),
            ):
                self._run('addr', 'add', f'{address}/{self.prefix_length}', 'dev', device,
                          remote=remote)  # fmt: skip
                self._run('link', 'set', device, 'up', remote=remote)
                # no default route in either namespace: DDS's discovery multicast needs one
                self._run('route', 'add', '224.0.0.0/4', 'dev', device, remote=remote)
            self._run('link', 'set', 'lo', 'up', remote=True)
        except HostLinkUnavailable:
            self.stop()
            raise
        return self

    @property
    def prefix(self):
        """The command prefix that runs a command on the other host."""
        return [self._nsenter, f'--net=/proc/{self._holder.pid}/ns/net']

    def _run(self, *arguments, remote=False):
        command = [*(self.prefix if remote else []), self._ip, *arguments]
        done = subprocess.run(command, capture_output=True, text=True, timeout=30)
        if done.returncode:
            raise HostLinkUnavailable(f'{" ".join(arguments)}: {done.stderr.strip()}')
        return done.stdout

    def traffic(self):
        """``(bytes received, bytes sent)`` on this host's end of the link."""
        (device,) = json.loads(self._run('-s', '-j', 'link', 'show', 'dev', self.local_device))
        stats = device['stats64']
        return stats['rx']['bytes'], stats['tx']['bytes']

    def stop(self):
        if self._holder is not None and self._holder.poll() is None:
            self._holder.kill()
            self._holder.wait(10)

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()
        return False
