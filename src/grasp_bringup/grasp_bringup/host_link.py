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

``HostLink(tunnel=True)`` closes the link as a fleet across machines should be closed
without DDS security (docs/fleet.md): a WireGuard tunnel over the veth pair (wireguard-go,
the userspace implementation, as this kernel has no WireGuard module; keys made by ``wg``),
each host's addresses (:attr:`local`, :attr:`remote`) on the tunnel, and on either end of
the veth an nftables rule that drops every packet but WireGuard's (:meth:`dropped` counts
the IPv4 ones). Fast DDS is held to the tunnel by its interface whitelist
(``dds_environment(tunnel=True)``: config/fastdds_tunnel.xml).
"""

import json
import os
import shutil
import subprocess
import tempfile
import time

from grasp_bringup import isolation

WIREGUARD_PORT = 51820  # UDP, on both hosts' ends of the veth pair
TUNNEL_DEVICES = ('wg-local', 'wg-remote')  # whitelisted in config/fastdds_tunnel.xml


def dds_environment(tunnel=False):
    """What a ROS process on either host needs: discovery beyond localhost, and Fast DDS's
    fleet profile (UDP, no shared memory: config/fastdds_hosts.xml on every interface,
    config/fastdds_tunnel.xml on WireGuard interfaces only)."""
    from ament_index_python.packages import get_package_share_directory

    profile = os.path.join(
        get_package_share_directory('grasp_bringup'),
        'config',
        'fastdds_tunnel.xml' if tunnel else 'fastdds_hosts.xml',
    )
    return {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET', 'FASTRTPS_DEFAULT_PROFILES_FILE': profile}


class HostLinkUnavailable(RuntimeError):
    """This machine or namespace cannot make a second host (no tools, or not allowed)."""


def _tool(name, package='iproute2, util-linux'):
    found = shutil.which(name) or shutil.which(name, path='/usr/sbin:/sbin')
    if not found:
        raise HostLinkUnavailable(f"'{name}' not found (Debian: {package})")
    return found


class HostLink:
    """``with HostLink() as link: subprocess.run([*link.prefix, 'ip', 'addr'])``."""

    def __init__(
        self,
        local='10.77.0.1',
        remote='10.77.0.2',
        prefix_length=24,
        name='cl',
        tunnel=False,
        tunnel_local='10.78.0.1',
        tunnel_remote='10.78.0.2',
    ):
        # the veth pair's addresses; with a tunnel, local and remote are the tunnel's
        self.link_local, self.link_remote, self.prefix_length = local, remote, prefix_length
        self.tunnel = tunnel
        self.local, self.remote = (tunnel_local, tunnel_remote) if tunnel else (local, remote)
        self.network = f'{self.local.rsplit(".", 1)[0]}.0/{prefix_length}'
        self.local_device, self.remote_device = f'{name}-local', f'{name}-remote'
        self._holder, self._daemons, self._keys = None, [], None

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
                (self.local_device, self.link_local, False),
                (self.remote_device, self.link_remote, True),
            ):
                self._run('addr', 'add', f'{address}/{self.prefix_length}', 'dev', device,
                          remote=remote)  # fmt: skip
                self._run('link', 'set', device, 'up', remote=remote)
                if not self.tunnel:
                    # no default route in either namespace: DDS's discovery multicast needs one
                    self._run('route', 'add', '224.0.0.0/4', 'dev', device, remote=remote)
            self._run('link', 'set', 'lo', 'up', remote=True)
            if self.tunnel:
                self._start_tunnel()
        except HostLinkUnavailable:
            self.stop()
            raise
        return self

    def _start_tunnel(self):
        wireguard_go = _tool('wireguard-go', 'wireguard-go')
        wg, nft = _tool('wg', 'wireguard-tools'), _tool('nft', 'nftables')
        self._keys = tempfile.mkdtemp(prefix='host-link-')
        # wireguard-go refuses to start where the kernel has the module, unless told
        env = dict(os.environ, WG_I_PREFER_BUGGY_USERSPACE_TO_POLISHED_KMOD='1')
        sides = (
            (False, TUNNEL_DEVICES[0], self.local_device, self.local, self.link_remote),
            (True, TUNNEL_DEVICES[1], self.remote_device, self.remote, self.link_local),
        )
        public = {}
        for remote, device, *_ in sides:
            self._daemons.append(
                subprocess.Popen(
                    [*(self.prefix if remote else []), wireguard_go, '-f', device],
                    env=env,
                    stdout=subprocess.DEVNULL,
                    stderr=subprocess.PIPE,
                    text=True,
                )
            )
            private = self._wg(wg, 'genkey').strip()
            with open(os.open(os.path.join(self._keys, device), os.O_CREAT | os.O_WRONLY, 0o600),
                      'w') as key:  # fmt: skip
                key.write(private + '\n')
            public[device] = self._wg(wg, 'pubkey', given=private).strip()
        deadline = time.monotonic() + 10.0
        while not all(os.path.exists(f'/var/run/wireguard/{d}.sock') for d in TUNNEL_DEVICES):
            ended = [d for d in self._daemons if d.poll() is not None]
            if ended or time.monotonic() > deadline:
                why = ended[0].stderr.read().strip() if ended else 'no control socket in 10 s'
                raise HostLinkUnavailable(f'wireguard-go did not start: {why}')
            time.sleep(0.05)
        for (remote, device, veth, address, endpoint), peer_side in zip(
            sides, sides[::-1], strict=True
        ):
            peer, peer_address = peer_side[1], peer_side[3]
            self._wg(
                wg, 'set', device, 'listen-port', str(WIREGUARD_PORT),
                'private-key', os.path.join(self._keys, device), 'peer', public[peer],
                'endpoint', f'{endpoint}:{WIREGUARD_PORT}',
                'allowed-ips', f'{peer_address}/32,224.0.0.0/4',  # the peer and multicast
            )  # fmt: skip
            self._run('addr', 'add', f'{address}/{self.prefix_length}', 'dev', device,
                      remote=remote)  # fmt: skip
            self._run('link', 'set', device, 'up', remote=remote)
            self._run('route', 'add', '224.0.0.0/4', 'dev', device, remote=remote)
            rules = (
                'table inet host_link {\n chain input {\n'
                '  type filter hook input priority 0; policy accept;\n'
                f'  iifname "{veth}" udp dport {WIREGUARD_PORT} accept\n'
                f'  iifname "{veth}" meta nfproto ipv4 counter drop\n'
                f'  iifname "{veth}" drop\n }}\n}}\n'
            )
            done = subprocess.run(
                [*(self.prefix if remote else []), nft, '-f', '-'],
                input=rules,
                capture_output=True,
                text=True,
                timeout=30,
            )
            if done.returncode:
                raise HostLinkUnavailable(f'nft: {done.stderr.strip()}')
        self._nft = nft

    def _wg(self, wg, *arguments, given=None):
        done = subprocess.run(
            [wg, *arguments], input=given, capture_output=True, text=True, timeout=30
        )
        if done.returncode:
            raise HostLinkUnavailable(f'wg {arguments[0]}: {done.stderr.strip()}')
        return done.stdout

    def dropped(self):
        """IPv4 packets the two veth ends dropped for not being WireGuard's (tunnel only)."""
        total = 0
        for remote in (False, True):
            done = subprocess.run(
                [*(self.prefix if remote else []), self._nft, '-j', 'list', 'table', 'inet',
                 'host_link'],
                capture_output=True, text=True, timeout=30, check=True,
            )  # fmt: skip
            for item in json.loads(done.stdout)['nftables']:
                for expression in item.get('rule', {}).get('expr', []):
                    total += expression.get('counter', {}).get('packets', 0)
        return total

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
        """``(bytes received, bytes sent)`` on this host's end of the link (the tunnel's
        when there is one)."""
        device = TUNNEL_DEVICES[0] if self.tunnel else self.local_device
        (shown,) = json.loads(self._run('-s', '-j', 'link', 'show', 'dev', device))
        stats = shown['stats64']
        return stats['rx']['bytes'], stats['tx']['bytes']

    def stop(self):
        for daemon in self._daemons:
            if daemon.poll() is None:
                daemon.terminate()
                try:
                    daemon.wait(10)
                except subprocess.TimeoutExpired:
                    daemon.kill()
        self._daemons = []
        if self._keys is not None:
            shutil.rmtree(self._keys, ignore_errors=True)
            self._keys = None
        if self._holder is not None and self._holder.poll() is None:
            self._holder.kill()
            self._holder.wait(10)
        # the kernel removes the veth pair with the holder's namespace, later on a loaded
        # machine: the link is gone when stop returns, so that the next one can start
        deadline = time.monotonic() + 10.0
        while self.local_device in isolation.interfaces() and time.monotonic() < deadline:
            time.sleep(0.05)

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()
        return False
