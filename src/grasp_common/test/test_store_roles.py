"""A fleet's PostgreSQL store reached over TLS with a role per machine
(grasp_common.store_roles, issue 18): a cell adds trials only as itself and writes no
learner; the knowledge role writes the learners and no trial; no connection without TLS
or with a wrong password. Against a real server (TCP on loopback, a self-signed
certificate)."""

import numpy as np
import pytest

from grasp_common.store import Store
from grasp_common.store_roles import main, secure

PASSWORDS = {'knowledge': 'k-secret', 'cell_0': 'zero-secret', 'cell_1': 'one-secret'}


@pytest.fixture(scope='module')
def server():
    from grasp_common.postgres_server import start_for_test

    made = start_for_test(listen='127.0.0.1', clients='127.0.0.1/32', tls=True)
    yield made
    made.stop()


@pytest.fixture
def fleet_store(server):
    """``url(role)``: a secured store's URL for that role, over TLS."""
    owner = server.create_database('roles')
    secure(
        owner,
        ('knowledge', PASSWORDS['knowledge']),
        {c: PASSWORDS[c] for c in PASSWORDS if c != 'knowledge'},
    )
    return lambda role, password=None: server.tcp_url(owner, role, password or PASSWORDS[role])


def _trial(store, trial_id, name='ledge_3'):
    store.add_trial(trial_id, name, 'orientation', {'penalty': -0.5})


def test_connections_are_tls_and_each_role_sees_every_trial(fleet_store):
    import psycopg

    with psycopg.connect(fleet_store('cell_0')) as db:
        (tls,) = db.execute('SELECT ssl FROM pg_stat_ssl WHERE pid = pg_backend_pid()').fetchone()
        assert tls is True
    zero, one = Store(fleet_store('cell_0')), Store(fleet_store('cell_1'))
    _trial(zero, 'a-1')
    _trial(one, 'b-1', 'l_shape')
    assert [t['trial_id'] for t in zero.trials()] == ['a-1', 'b-1']
    with psycopg.connect(fleet_store('knowledge')) as db:
        cells = db.execute('SELECT trial_id, cell FROM trials ORDER BY id').fetchall()
    assert cells == [('a-1', 'cell_0'), ('b-1', 'cell_1')]  # the role that added it


def test_a_cell_adds_trials_only_as_itself_and_changes_none(fleet_store):
    import psycopg

    _trial(Store(fleet_store('cell_1')), 'b-1')
    with psycopg.connect(fleet_store('cell_0'), autocommit=True) as db:
        with pytest.raises(psycopg.errors.InsufficientPrivilege, match='row-level security'):
            db.execute(
                'INSERT INTO trials (trial_id, object_name, learner, record, created, cell) '
                "VALUES ('x', 'ledge_3', 'orientation', '{}', 0, 'cell_1')"
            )
        with pytest.raises(psycopg.errors.InsufficientPrivilege):
            db.execute("UPDATE trials SET record = '{}' WHERE trial_id = 'b-1'")
        with pytest.raises(psycopg.errors.InsufficientPrivilege):
            db.execute('DELETE FROM trials')
    zero = Store(fleet_store('cell_0'))
    with pytest.raises(psycopg.errors.InsufficientPrivilege):
        zero.create_learner('x', 'position', {}, np.zeros(3), np.zeros(3))
    zero.save_grasp(
        'ledge_3',
        dict(
            u=0.01,
            v=0.0,
            yaw=0.1,
            direction=0.0,
            hold_torque=0.001,
            orientation_penalty=-0.1,
            stable=True,
        ),
    )
    assert zero.load_grasp('ledge_3')['u'] == pytest.approx(0.01)


def test_the_knowledge_role_learns_and_adds_no_trial(fleet_store):
    import psycopg

    knowledge = Store(fleet_store('knowledge'))
    assert knowledge.create_learner('ledge', 'position', {}, np.zeros(3), np.zeros(3))
    result, version = knowledge.update_learner('ledge', lambda w, t, s: (w + 1, t, s + 1, 'ok'))
    assert (result, version) == ('ok', 2)
    with pytest.raises(psycopg.errors.InsufficientPrivilege):
        _trial(knowledge, 'k-1')


@pytest.mark.parametrize('change', ['no tls', 'wrong password'])
def test_no_connection_without_tls_or_with_a_wrong_password(fleet_store, change):
    import psycopg

    url = fleet_store('cell_0', 'guess' if change == 'wrong password' else None)
    if change == 'no tls':
        url = url.split('?')[0] + '?sslmode=disable'
    with pytest.raises(psycopg.OperationalError, match='no encryption|password authentication'):
        psycopg.connect(url, connect_timeout=5).close()


def test_bad_arguments_are_clear_errors(capsys, tmp_path):
    with pytest.raises(SystemExit):
        main(['postgresql://x@/y', '--knowledge', 'no-password'])
    assert 'is not NAME:PASSWORD' in capsys.readouterr().err
    assert main([str(tmp_path / 'cell.db'), '--knowledge', 'k:p']) == 2
    assert 'roles are for a PostgreSQL store' in capsys.readouterr().err
