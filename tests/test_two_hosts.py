"""Two machines on one (issue 18): the knowledge nodes and the PostgreSQL store on one
host, a cell on another, joined by a link of their own (a veth pair between two network
namespaces, grasp_bringup.host_link). DDS discovers across the link (UDP only: no shared
memory), each host reaches PostgreSQL over TLS with a role of its own
(grasp_common.store_roles), and a learn_grasp goal in the remote cell learns the
knowledge on the other side. Twice: over the bare link, and over a WireGuard tunnel on it
(every packet on the veth pair but WireGuard's dropped, DDS on the tunnel only)."""

import json
import os
import subprocess
import sys
import threading

import pytest

from grasp_bringup import fleet, host_link, runner
from grasp_bringup.testing import ROOT

FLEET = os.path.join(ROOT, 'src', 'grasp_bringup', 'config', 'fleet.yaml')
DRIVER = os.path.join(ROOT, 'tests', 'two_hosts_driver.py')


@pytest.fixture(params=['veth', 'wireguard'])
def link(request):
    try:
        made = host_link.HostLink(tunnel=request.param == 'wireguard').start()
    except host_link.HostLinkUnavailable as why:
        if os.environ.get('CELL_REQUIRE_LINK') == '1':
            raise
        pytest.skip(f'no second host here: {why}')
    yield made
    made.stop()


@pytest.fixture
def postgres(link):
    from grasp_common.postgres_server import start_for_test

    server = start_for_test(listen=link.local, clients=link.network, tls=True)
    yield server
    server.stop()


@pytest.mark.slow
def test_a_cell_on_another_host_learns_the_knowledge_across_the_link(link, postgres, tmp_path):
    import psycopg

    from grasp_common.store import Store
    from grasp_common.store_roles import secure

    local = postgres.create_database('hosts')  # the owner's URL, by Unix socket
    secure(local, ('knowledge', 'k-secret'), {'cell_0': 'zero-secret'})
    # each host its own role, over TLS: the knowledge nodes' and the remote cell's
    knowledge_url = postgres.tcp_url(local, 'knowledge', 'k-secret')
    cell_url = postgres.tcp_url(local, 'cell_0', 'zero-secret')
    description = fleet.load(FLEET, cells=1)
    env = dict(os.environ, **host_link.dds_environment(tunnel=link.tunnel))
    hosts = {
        'knowledge': runner.Cell(
            fleet.part(description, 'knowledge'),
            env=dict(env, CELL_STORE=knowledge_url),
            output=open(tmp_path / 'knowledge.log', 'wb'),  # noqa: SIM115 (the cell's log, written for the cell's life)
        ),
        'cell_0': runner.Cell(
            fleet.part(description, 'cell_0'),
            env=dict(env, CELL_STORE=cell_url),
            output=open(tmp_path / 'cell_0.log', 'wb'),  # noqa: SIM115 (the cell's log, written for the cell's life)
            prefix=link.prefix,
        ),
    }
    outcomes = {}
    threads = [
        threading.Thread(target=lambda h=h, c=c: outcomes.update({h: c.run()}), daemon=True)
        for h, c in hosts.items()
    ]
    for thread in threads:
        thread.start()
    before = link.traffic()
    try:
        driven = subprocess.run(
            [sys.executable, DRIVER, '/cell_0', 'ledge_3', '3'],
            env=dict(env, CELL_STORE=local),
            capture_output=True,
            text=True,
            timeout=600,
        )
        assert not outcomes, f'a host stopped: {outcomes}'
    finally:
        for cell in hosts.values():
            cell.request_stop('test over')
        for thread in threads:
            thread.join(60.0)
    logs = {h: (tmp_path / f'{h}.log').read_text()[-1500:] for h in hosts}
    assert driven.returncode == 0, (driven.stdout[-1500:], driven.stderr[-1500:], logs)
    row = json.loads(driven.stdout.strip().splitlines()[-1])
    assert row['trials'] >= 1 and row['best_trial'] >= 1, row
    received, sent = (now - then for now, then in zip(link.traffic(), before, strict=True))
    assert received > 100_000 and sent > 100_000, 'the hosts talked across the link'
    if link.tunnel:  # ... and only through the tunnel
        assert link.dropped() == 0, "packets other than WireGuard's were sent on the veth"
    store = Store(local)
    # written across the link: the remote supervisor's trials (over TLS, as cell_0) ...
    assert {t['object_name'] for t in store.trials()} == {'ledge_3'}
    with psycopg.connect(local) as db:
        assert db.execute('SELECT DISTINCT cell FROM trials').fetchall() == [('cell_0',)]
    assert len(store.trials()) == row['trials']
    # ... and the knowledge nodes' learning from its calls (over DDS)
    assert store.load_traces('orientation', '/cell_0/grasp_supervisor') is not None
    assert store.learner_version('orientation') > 1
    assert [name for name, *_ in store.objects()] == ['ledge_3']
    store.close()
