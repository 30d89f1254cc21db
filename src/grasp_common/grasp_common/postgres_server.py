"""A throwaway PostgreSQL server: ``initdb`` and ``pg_ctl`` in a temporary directory,
reached through a Unix socket there (and TCP only on an address it is given: the
two-host test's private link), torn down on close. The store's
tests run against it. No rclpy.

PostgreSQL refuses to run as root. Where this process is root (a CI container, or inside
the ``unshare -rn`` namespace of ``./cell test``), the server runs in a nested user
namespace in which this process appears as an ordinary user (``unshare --map-user``):
the files stay this process's own, nothing is changed on the machine.
"""

import glob
import os
import shutil
import subprocess
import tempfile
import unittest
import urllib.parse
from pathlib import Path


class PostgresUnavailable(RuntimeError):
    """No PostgreSQL server programs here, or the server did not start."""


def _program(name):
    found = shutil.which(name)
    if found:
        return found
    # Debian keeps the server programs out of PATH
    candidates = sorted(glob.glob(f'/usr/lib/postgresql/*/bin/{name}'))
    if candidates:
        return candidates[-1]
    raise PostgresUnavailable(
        f"PostgreSQL's {name} not found (Debian: apt-get install postgresql)"
    )


def _as_user(command):
    """``command`` run as a non-root user: as it is, or in a nested user namespace."""
    if os.geteuid() != 0:
        return command
    unshare = shutil.which('unshare')
    if not unshare:
        raise PostgresUnavailable('PostgreSQL does not run as root, and unshare is missing')
    return [unshare, '--map-user=1000', '--map-group=1000', *command]


class TemporaryPostgres:
    """``with TemporaryPostgres() as server: server.url('cell')``."""

    USER = 'cell'

    PORT = 5432

    def __init__(self, directory=None, listen='', clients='', tls=False):
        """``listen``: an IP address to take TCP connections on as well (port 5432),
        from the network ``clients`` (CIDR): trusted (only for private test networks), or
        with ``tls`` only over TLS (a self-signed certificate made here) and a password."""
        if bool(listen) != bool(clients):
            raise ValueError('listen and clients go together')
        if tls and not listen:
            raise ValueError('tls is for TCP connections: give listen and clients')
        self.listen, self.clients, self.tls = listen, clients, tls
        self._own_directory = directory is None
        self.directory = directory or tempfile.mkdtemp(prefix='cell-pg-')
        self.data = os.path.join(self.directory, 'data')
        self._databases = 0

    def start(self, timeout=60.0):
        initdb, pg_ctl = _program('initdb'), _program('pg_ctl')
        run = dict(capture_output=True, text=True, timeout=timeout)
        made = subprocess.run(
            _as_user(
                [initdb, '-D', self.data, '-U', self.USER, '--auth=trust', '-E', 'UTF8']
                + ['--no-sync']
            ),
            **run,
        )
        if made.returncode:
            raise PostgresUnavailable(f'initdb failed: {made.stderr.strip()[-500:]}')
        options = (
            f"-k {self.directory} -c listen_addresses='{self.listen}' -p {self.PORT} "
            '-c max_connections=100'
        )
        if self.tls:
            options += ' ' + self._certificate(run)
        if self.clients:
            entry = (
                f'hostssl all all {self.clients} scram-sha-256'
                if self.tls
                else f'host all {self.USER} {self.clients} trust'
            )
            hba_path = os.path.join(self.data, 'pg_hba.conf')
            with open(hba_path) as hba:
                rules = hba.read()
            if self.tls:  # only the TLS rule for TCP: initdb's trusts 127.0.0.1
                rules = ''.join(
                    line for line in rules.splitlines(True) if not line.startswith('host')
                )
            with open(hba_path, 'w') as hba:
                hba.write(rules + entry + '\n')
        log = os.path.join(self.directory, 'server.log')
        started = subprocess.run(
            _as_user([pg_ctl, '-D', self.data, '-o', options, '-l', log, '-w', 'start']), **run
        )
        if started.returncode:
            tail = Path(log).read_text()[-800:] if os.path.exists(log) else started.stderr
            raise PostgresUnavailable(f'the PostgreSQL server did not start: {tail}')
        self._pg_ctl = pg_ctl
        return self

    def _certificate(self, run):
        """A self-signed server certificate for ``listen`` (openssl); the server options."""
        openssl = shutil.which('openssl')
        if not openssl:
            raise PostgresUnavailable('tls needs openssl (Debian: apt-get install openssl)')
        crt, key = (os.path.join(self.data, f'server.{s}') for s in ('crt', 'key'))
        made = subprocess.run(
            [openssl, 'req', '-x509', '-newkey', 'rsa:2048', '-nodes', '-days', '2']
            + ['-subj', f'/CN={self.listen}', '-keyout', key, '-out', crt],
            **run,
        )
        if made.returncode:
            raise PostgresUnavailable(f'no certificate: {made.stderr.strip()[-300:]}')
        os.chmod(key, 0o600)
        self.certificate = crt
        return f'-c ssl=on -c ssl_cert_file={crt} -c ssl_key_file={key}'

    def url(self, database='postgres'):
        return f'postgresql://{self.USER}@/{database}?host={self.directory}'

    def tcp_url(self, database_url, user=None, password=None):
        """The same database as ``database_url`` (create_database's) through the TCP
        address (``listen``); with ``tls``, as ``user`` with ``password``, the server's
        certificate checked."""
        if not self.listen:
            raise ValueError('this server takes no TCP connections (no listen address)')
        database = urllib.parse.urlsplit(database_url).path.lstrip('/')
        login = f'{user or self.USER}:{password}' if password else (user or self.USER)
        url = f'postgresql://{login}@{self.listen}:{self.PORT}/{database}'
        if self.tls:
            url += f'?sslmode=verify-ca&sslrootcert={self.certificate}'
        return url

    def create_database(self, prefix='cell'):
        """A new, empty database; its URL (by the Unix socket, as the owner)."""
        import psycopg

        self._databases += 1
        name = f'{prefix}_{os.getpid()}_{self._databases}'
        with psycopg.connect(self.url(), autocommit=True) as db:
            db.execute(f'CREATE DATABASE {name}')
        return self.url(name)

    def stop(self):
        if getattr(self, '_pg_ctl', None):
            subprocess.run(
                _as_user([self._pg_ctl, '-D', self.data, '-m', 'immediate', '-w', 'stop']),
                capture_output=True,
                timeout=60,
            )
            self._pg_ctl = None
        if self._own_directory:
            shutil.rmtree(self.directory, ignore_errors=True)

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()
        return False


def start_for_test(**options):
    """A started TemporaryPostgres(**options) for a test, or the test skipped with the
    reason (unittest.SkipTest, which pytest takes as a skip); where CELL_REQUIRE_POSTGRES=1
    (.ci/run) it fails instead."""
    try:
        return TemporaryPostgres(**options).start()
    except PostgresUnavailable as error:
        if os.environ.get('CELL_REQUIRE_POSTGRES') == '1':
            raise PostgresUnavailable(
                f'PostgreSQL is required here (CELL_REQUIRE_POSTGRES=1): {error}'
            ) from None
        raise unittest.SkipTest(f'no PostgreSQL server here: {error}') from None
