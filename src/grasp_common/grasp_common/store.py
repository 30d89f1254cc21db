"""The cell's store: learner weights, trial records, the object library, learned grasps and
Kamon's knowledge base, one atomic commit per change, so that a killed knowledge node
restarts exactly where its last committed step left it. No rclpy.

Two backends, chosen by the store's location (the ``store_url`` parameter, or
``$CELL_STORE``): a SQLite file (a path, or ``sqlite:///relative/path.db`` and
``sqlite:////absolute/path.db`` as SQLAlchemy spells them; WAL) for one machine, and
PostgreSQL (``postgresql://user@host/db``, psycopg 3) for a fleet whose knowledge nodes run
on several machines. Both hold the same tables and answer the same methods.

Several processes may learn one learner at once (two cells, or two replicas of a knowledge
node): ``update_learner`` reads the learner's last committed state under a lock (SQLite:
the write lock of ``BEGIN IMMEDIATE``; PostgreSQL: ``SELECT ... FOR UPDATE``), applies the
update to it and commits with the next version number, so that no update is lost and every
update is applied to the weights it was computed from.
"""

import contextlib
import json
import os
import sqlite3
import threading
import time

import numpy as np

from grasp_common.parameters import Parameter

# the learners table gained ``version`` (a counter of committed changes) with the fleet
# work; a store file from before gets the column on open
TABLES = {
    'learners': (
        'learner_id TEXT PRIMARY KEY, kind TEXT NOT NULL, config TEXT NOT NULL, '
        'weights {blob} NOT NULL, traces {blob} NOT NULL, steps INTEGER NOT NULL, '
        'updated {real} NOT NULL, version INTEGER NOT NULL DEFAULT 0'
    ),
    'trials': (
        'id {serial}, trial_id TEXT NOT NULL, object_name TEXT NOT NULL, '
        'learner TEXT NOT NULL, record TEXT NOT NULL, created {real} NOT NULL'
    ),
    'objects': (
        'object_name TEXT PRIMARY KEY, tree TEXT NOT NULL, learner_id TEXT NOT NULL, '
        'updated {real} NOT NULL{order_column}'
    ),
    'grasps': 'object_name TEXT PRIMARY KEY, grasp TEXT NOT NULL, updated {real} NOT NULL',
    'knowledge': 'name TEXT PRIMARY KEY, data TEXT NOT NULL, updated {real} NOT NULL',
    # eligibility traces of a learner's episodes by who runs them (a cell of a fleet):
    # two cells learning one learner at once each keep their own trail
    'traces': (
        'learner_id TEXT NOT NULL, episode TEXT NOT NULL, traces {blob} NOT NULL, '
        'updated {real} NOT NULL, PRIMARY KEY (learner_id, episode)'
    ),
}


def default_store_url():
    """The store every knowledge node opens unless told otherwise: $CELL_STORE, else
    ./var/cell.db."""
    return os.environ.get('CELL_STORE', os.path.join(os.getcwd(), 'var', 'cell.db'))


# the ``store_url`` parameter of every node that opens the store
STORE_URL = Parameter(
    'store_url',
    '',
    'the store: a SQLite path or sqlite:/// URL, or postgresql://...; '
    'empty: $CELL_STORE or ./var/cell.db',
)

POSTGRES_SCHEMES = ('postgresql://', 'postgres://')


class StoreError(RuntimeError):
    """The store cannot be opened or holds something unexpected."""


def sqlite_path(location):
    """The file of a SQLite location: a plain path, or a ``sqlite:///`` URL (SQLAlchemy's
    spelling: three slashes and a relative path, four for an absolute one)."""
    if location.startswith('sqlite:///'):
        return location[len('sqlite:///') :]
    if location.startswith('sqlite:'):
        raise StoreError(f"store '{location}': a SQLite URL is sqlite:///PATH")
    return location


def describe(location):
    """The location with any password left out, for logs."""
    if location.startswith(POSTGRES_SCHEMES) and '@' in location:
        scheme, rest = location.split('://', 1)
        credentials, host = rest.rsplit('@', 1)
        return f'{scheme}://{credentials.split(":", 1)[0]}@{host}'
    return location


class _Sqlite:
    """One SQLite connection (WAL, FULL synchronous) in autocommit mode."""

    placeholder = '?'
    lock_clause = ''  # BEGIN IMMEDIATE already holds the database's write lock
    name_lock = ''  # the same

    def __init__(self, path, open_timeout):
        directory = os.path.dirname(os.path.abspath(path))
        os.makedirs(directory, exist_ok=True)
        # Processes starting together (the two learners of a cell) open a fresh file at
        # once; switching it to WAL takes an exclusive lock for which SQLite's busy
        # handler is not always called, so "database is locked" is retried here.
        deadline = time.monotonic() + open_timeout
        while True:
            try:
                self.db = self._open(path)
                return
            except sqlite3.OperationalError as error:
                busy = 'locked' in str(error) or 'busy' in str(error)
                if not busy or time.monotonic() > deadline:
                    raise StoreError(f'cannot open the store {path}: {error}') from None
                time.sleep(0.02)
            except sqlite3.DatabaseError as error:
                raise StoreError(f'cannot open the store {path}: {error}') from None

    @staticmethod
    def _open(path):
        db = sqlite3.connect(path, timeout=30.0, check_same_thread=False, isolation_level=None)
        try:
            db.execute('PRAGMA journal_mode=WAL')
            db.execute('PRAGMA synchronous=FULL')
            types = dict(blob='BLOB', real='REAL', serial='INTEGER PRIMARY KEY AUTOINCREMENT')
            for table, columns in TABLES.items():
                columns = columns.format(order_column='', **types)
                db.execute(f'CREATE TABLE IF NOT EXISTS {table} ({columns})')
            have = {row[1] for row in db.execute('PRAGMA table_info(learners)')}
            if 'version' not in have:
                db.execute('ALTER TABLE learners ADD COLUMN version INTEGER NOT NULL DEFAULT 0')
        except BaseException:
            db.close()
            raise
        return db

    # the order objects were first stored in: the rowid, which an upsert keeps
    objects_order = 'rowid'

    def execute(self, sql, parameters=()):
        return self.db.execute(sql, parameters).fetchall()

    @contextlib.contextmanager
    def transaction(self):
        self.db.execute('BEGIN IMMEDIATE')
        try:
            yield
        except BaseException:
            self.db.execute('ROLLBACK')
            raise
        self.db.execute('COMMIT')

    def close(self):
        self.db.close()


class _Postgres:
    """One psycopg 3 connection in autocommit mode; transactions are explicit."""

    placeholder = '%s'
    lock_clause = ' FOR UPDATE'
    # a lock on a name whose row may not exist yet (FOR UPDATE locks only rows that do)
    name_lock = 'SELECT pg_advisory_xact_lock(7160318, hashtext(?))'
    objects_order = 'seq'

    def __init__(self, url, open_timeout):
        try:
            import psycopg
        except ImportError:
            raise StoreError(
                f'store {describe(url)}: PostgreSQL needs psycopg (pip install psycopg)'
            ) from None
        self._errors = (psycopg.Error,)
        try:
            self.db = psycopg.connect(url, autocommit=True, connect_timeout=int(open_timeout))
            types = dict(blob='BYTEA', real='DOUBLE PRECISION', serial='BIGSERIAL PRIMARY KEY')
            with self.db.transaction():
                # one schema creation at a time: concurrent CREATE TABLE IF NOT EXISTS
                # can collide on PostgreSQL's catalog
                self.db.execute('SELECT pg_advisory_xact_lock(7160317)')
                # only the missing ones: a role that may not create tables (a cell's,
                # grasp_common.store_roles) is refused even CREATE TABLE IF NOT EXISTS
                present = {
                    row[0]
                    for row in self.db.execute(
                        'SELECT tablename FROM pg_tables WHERE schemaname = current_schema()'
                    )
                }
                for table, columns in TABLES.items():
                    if table in present:
                        continue
                    order = ', seq BIGSERIAL' if table == 'objects' else ''
                    columns = columns.format(order_column=order, **types)
                    self.db.execute(f'CREATE TABLE IF NOT EXISTS {table} ({columns})')
        except psycopg.Error as error:
            raise StoreError(f'cannot open the store {describe(url)}: {error}') from None

    def execute(self, sql, parameters=()):
        cursor = self.db.execute(sql.replace('?', '%s'), parameters)
        return cursor.fetchall() if cursor.description else []

    @contextlib.contextmanager
    def transaction(self):
        with self.db.transaction():
            yield

    def close(self):
        self.db.close()


class Store:
    """The cell's store at ``location`` (see the module's docstring); thread-safe."""

    def __init__(self, location, open_timeout=10.0):
        location = str(location)
        if location.startswith(POSTGRES_SCHEMES):
            self._backend = _Postgres(location, open_timeout)
        else:
            self._backend = _Sqlite(sqlite_path(location), open_timeout)
        self._lock = threading.Lock()
        self.path = describe(location)

    def _query(self, sql, parameters=()):
        with self._lock:
            return self._backend.execute(sql, parameters)

    def close(self):
        self._backend.close()

    # ------------------------------------------------------------ learners
    _UPSERT_LEARNER = (
        'INSERT INTO learners (learner_id, kind, config, weights, traces, steps, updated, '
        'version) VALUES (?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT(learner_id) DO UPDATE SET '
        'kind=excluded.kind, config=excluded.config, weights=excluded.weights, '
        'traces=excluded.traces, steps=excluded.steps, updated=excluded.updated, '
        'version=excluded.version'
    )

    @staticmethod
    def _learner_row(learner_id, kind, config, weights, traces, steps, version):
        if not (np.all(np.isfinite(weights)) and np.all(np.isfinite(traces))):
            raise StoreError(f"learner '{learner_id}': non-finite weights or traces, not stored")
        return (
            learner_id,
            kind,
            json.dumps(config),
            np.asarray(weights, '<f8').tobytes(),
            np.asarray(traces, '<f8').tobytes(),
            int(steps),
            time.time(),
            int(version),
        )

    def save_learner(self, learner_id, kind, config, weights, traces, steps):
        """Write a learner's whole state in one transaction (replacing what was stored);
        non-finite weights or traces are refused (StoreError), never stored. Returns the
        new version."""
        with self._lock, self._backend.transaction():
            rows = self._backend.execute(
                'SELECT version FROM learners WHERE learner_id = ?' + self._backend.lock_clause,
                (learner_id,),
            )
            version = rows[0][0] + 1 if rows else 1
            row = self._learner_row(learner_id, kind, config, weights, traces, steps, version)
            self._backend.execute(self._UPSERT_LEARNER, row)
        return version

    def create_learner(self, learner_id, kind, config, weights, traces):
        """Store a new learner unless one of that id exists (then nothing changes: of two
        processes creating it at once, one creates it). True if this call created it."""
        row = self._learner_row(learner_id, kind, config, weights, traces, 0, 1)
        with self._lock, self._backend.transaction():
            created = self._backend.execute(
                'INSERT INTO learners (learner_id, kind, config, weights, traces, steps, '
                'updated, version) VALUES (?, ?, ?, ?, ?, ?, ?, ?) '
                'ON CONFLICT(learner_id) DO NOTHING RETURNING learner_id',
                row,
            )
        return bool(created)

    @staticmethod
    def _decode_learner(row):
        kind, config, weights, traces, steps, version = row
        return (
            kind,
            json.loads(config),
            np.frombuffer(bytes(weights), '<f8').copy(),
            np.frombuffer(bytes(traces), '<f8').copy(),
            steps,
            version,
        )

    _SELECT_LEARNER = (
        'SELECT kind, config, weights, traces, steps, version FROM learners WHERE learner_id = ?'
    )

    def load_learner(self, learner_id):
        """``(kind, config, weights, traces, steps)`` or None."""
        rows = self._query(self._SELECT_LEARNER, (learner_id,))
        return self._decode_learner(rows[0])[:5] if rows else None

    def load_learner_versioned(self, learner_id):
        """``(kind, config, weights, traces, steps, version)`` or None."""
        rows = self._query(self._SELECT_LEARNER, (learner_id,))
        return self._decode_learner(rows[0]) if rows else None

    def learner_version(self, learner_id):
        """The number of committed changes of a learner (None: no such learner)."""
        rows = self._query('SELECT version FROM learners WHERE learner_id = ?', (learner_id,))
        return rows[0][0] if rows else None

    def update_learner(self, learner_id, update, episode=''):
        """Apply ``update(weights, traces, steps) -> (weights, traces, steps, result)`` to
        the learner's last committed state and commit what it returns, all under the
        learner's lock: concurrent updates from any number of processes are applied one
        after another, none lost. ``episode``: whose traces the update reads and writes
        (a cell's name; empty: the learner's own). An exception from ``update`` commits
        nothing. Returns ``(result, version)``; KeyError for an unknown learner."""
        with self._lock, self._backend.transaction():
            rows = self._backend.execute(
                self._SELECT_LEARNER + self._backend.lock_clause, (learner_id,)
            )
            if not rows:
                raise KeyError(f"no learner '{learner_id}' in the store")
            kind, config, weights, own, steps, version = self._decode_learner(rows[0])
            traces = own
            if episode:
                found = self._backend.execute(
                    'SELECT traces FROM traces WHERE learner_id = ? AND episode = ?',
                    (learner_id, episode),
                )
                traces = np.zeros_like(weights)
                if found:
                    traces = np.frombuffer(bytes(found[0][0]), '<f8').copy()
            weights, traces, steps, result = update(weights, traces, steps)
            row = self._learner_row(
                learner_id, kind, config, weights, own if episode else traces, steps, version + 1
            )
            if episode:
                if not np.all(np.isfinite(traces)):
                    raise StoreError(f"learner '{learner_id}': non-finite traces, not stored")
                self._backend.execute(
                    'INSERT INTO traces VALUES (?, ?, ?, ?) ON CONFLICT(learner_id, episode) '
                    'DO UPDATE SET traces = excluded.traces, updated = excluded.updated',
                    (learner_id, episode, np.asarray(traces, '<f8').tobytes(), time.time()),
                )
            self._backend.execute(self._UPSERT_LEARNER, row)
        return result, version + 1

    def load_traces(self, learner_id, episode):
        """The eligibility traces of ``episode`` on a learner (see update_learner), or None."""
        rows = self._query(
            'SELECT traces FROM traces WHERE learner_id = ? AND episode = ?', (learner_id, episode)
        )
        return np.frombuffer(bytes(rows[0][0]), '<f8').copy() if rows else None

    def learner_ids(self, kind=None):
        rows = self._query(
            'SELECT learner_id FROM learners' + (' WHERE kind = ?' if kind else ''),
            (kind,) if kind else (),
        )
        return sorted(r[0] for r in rows)

    # ------------------------------------------------------------ trials
    def add_trial(self, trial_id, object_name, learner, record):
        self._query(
            'INSERT INTO trials (trial_id, object_name, learner, record, created) '
            'VALUES (?, ?, ?, ?, ?)',
            (trial_id, object_name, learner, json.dumps(record), time.time()),
        )

    def trials(self, object_name=None):
        rows = self._query(
            'SELECT trial_id, object_name, learner, record FROM trials'
            + (' WHERE object_name = ?' if object_name else '')
            + ' ORDER BY id',
            (object_name,) if object_name else (),
        )
        return [dict(trial_id=t, object_name=o, learner=k, **json.loads(r)) for t, o, k, r in rows]

    # ------------------------------------------------------------ object library
    def save_object(self, object_name, parent, length, learner_id):
        """Store (or replace) an object's medial-axis tree and position learner id; the
        learner must be a stored position learner (StoreError otherwise)."""
        tree = json.dumps(
            {'parent': [int(p) for p in parent], 'length': [float(v) for v in length]}
        )
        with self._lock, self._backend.transaction():
            rows = self._backend.execute(
                'SELECT kind FROM learners WHERE learner_id = ?', (learner_id,)
            )
            if not rows or rows[0][0] != 'position':
                raise StoreError(
                    f"object '{object_name}': no position learner '{learner_id}' in the store"
                )
            self._backend.execute(
                'INSERT INTO objects (object_name, tree, learner_id, updated) '
                'VALUES (?, ?, ?, ?) ON CONFLICT(object_name) DO UPDATE SET '
                'tree = excluded.tree, learner_id = excluded.learner_id, updated = '
                'excluded.updated',
                (object_name, tree, learner_id, time.time()),
            )

    def objects(self):
        """``[(object_name, parent, length, learner_id)]`` in the order they were stored."""
        rows = self._query(
            'SELECT object_name, tree, learner_id FROM objects ORDER BY '
            + self._backend.objects_order
        )
        result = []
        for name, tree, learner_id in rows:
            try:
                t = json.loads(tree)
                result.append((name, t['parent'], t['length'], learner_id))
            except (ValueError, KeyError, TypeError):
                raise StoreError(f"object '{name}' has a malformed tree in the store") from None
        return result

    # ------------------------------------------------------------ learned grasps
    GRASP_FIELDS = ('u', 'v', 'yaw', 'direction', 'hold_torque', 'orientation_penalty')

    def save_grasp(self, object_name, grasp):
        """Store (or replace) an object's learned grasp: a dict of finite numbers ``u``, ``v``
        (m, object frame), ``yaw``, ``direction`` (rad, to the axis), ``hold_torque`` (N m)
        and ``orientation_penalty``, and ``stable``."""
        try:
            values = {k: float(grasp[k]) for k in self.GRASP_FIELDS}
        except (KeyError, TypeError, ValueError) as error:
            raise ValueError(
                f'a learned grasp needs {", ".join(self.GRASP_FIELDS)} ({error})'
            ) from None
        if not object_name or not all(np.isfinite(list(values.values()))):
            raise ValueError('a learned grasp needs an object name and finite values')
        values['stable'] = bool(grasp.get('stable', False))
        self._query(
            'INSERT INTO grasps VALUES (?, ?, ?) ON CONFLICT(object_name) DO UPDATE SET '
            'grasp = excluded.grasp, updated = excluded.updated',
            (object_name, json.dumps(values, allow_nan=False), time.time()),
        )

    def load_grasp(self, object_name):
        """The learned grasp of ``object_name`` (see save_grasp), or None."""
        rows = self._query('SELECT grasp FROM grasps WHERE object_name = ?', (object_name,))
        if not rows:
            return None
        try:
            return json.loads(rows[0][0])
        except ValueError:
            raise StoreError(
                f"learned grasp of '{object_name}' is malformed in the store"
            ) from None

    # ------------------------------------------------------------ Kamon's knowledge base
    _UPSERT_KNOWLEDGE = (
        'INSERT INTO knowledge VALUES (?, ?, ?) ON CONFLICT(name) DO UPDATE SET '
        'data = excluded.data, updated = excluded.updated'
    )

    @staticmethod
    def _decode_knowledge(name, rows):
        try:
            return json.loads(rows[0][0]) if rows else None
        except ValueError:
            raise StoreError(f"knowledge base '{name}' is malformed in the store") from None

    def save_knowledge(self, name, data):
        """Store (or replace) a knowledge base (a JSON-able dict) in one commit."""
        self._query(self._UPSERT_KNOWLEDGE, (name, json.dumps(data, allow_nan=False), time.time()))

    def update_knowledge(self, name, update):
        """Apply ``update(data or None) -> (data, result)`` to the knowledge base ``name`` as
        last committed and commit what it returns, under a lock on the name: replicas of a
        knowledge node (cells of a fleet) lose no update. An exception from ``update``
        commits nothing. Returns ``(result, updated)``: ``updated`` as knowledge_updated
        gives it from now on."""
        with self._lock, self._backend.transaction():
            if self._backend.name_lock:
                self._backend.execute(self._backend.name_lock, (name,))
            rows = self._backend.execute('SELECT data FROM knowledge WHERE name = ?', (name,))
            data, result = update(self._decode_knowledge(name, rows))
            updated = time.time()
            self._backend.execute(
                self._UPSERT_KNOWLEDGE, (name, json.dumps(data, allow_nan=False), updated)
            )
        return result, updated

    def knowledge_updated(self, name):
        """When the knowledge base ``name`` was last committed (s since the epoch), or None."""
        rows = self._query('SELECT updated FROM knowledge WHERE name = ?', (name,))
        return rows[0][0] if rows else None

    def load_knowledge(self, name):
        """The knowledge base stored as ``name``, or None."""
        rows = self._query('SELECT data FROM knowledge WHERE name = ?', (name,))
        return self._decode_knowledge(name, rows)
