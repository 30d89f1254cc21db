"""The cell's store: learner weights and trial records in one SQLite file (WAL,
one atomic commit per change), so that a killed learner restarts exactly where its last
committed step left it. No rclpy.
"""

import json
import os
import sqlite3
import threading
import time

import numpy as np

from grasp_common.parameters import Parameter

SCHEMA = """
CREATE TABLE IF NOT EXISTS learners (
    learner_id TEXT PRIMARY KEY,
    kind TEXT NOT NULL,
    config TEXT NOT NULL,
    weights BLOB NOT NULL,
    traces BLOB NOT NULL,
    steps INTEGER NOT NULL,
    updated REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS trials (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    trial_id TEXT NOT NULL,
    object_name TEXT NOT NULL,
    learner TEXT NOT NULL,
    record TEXT NOT NULL,
    created REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS objects (
    object_name TEXT PRIMARY KEY,
    tree TEXT NOT NULL,
    learner_id TEXT NOT NULL,
    updated REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS grasps (
    object_name TEXT PRIMARY KEY,
    grasp TEXT NOT NULL,
    updated REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS knowledge (
    name TEXT PRIMARY KEY,
    data TEXT NOT NULL,
    updated REAL NOT NULL
);
"""


def default_store_path():
    """The store every knowledge node opens unless told otherwise: $CELL_STORE, else
    ./var/cell.db."""
    return os.environ.get('CELL_STORE', os.path.join(os.getcwd(), 'var', 'cell.db'))


# the ``store_path`` parameter of every node that opens the store
STORE_PATH = Parameter('store_path', '', 'SQLite store; empty: $CELL_STORE or ./var/cell.db')


class StoreError(RuntimeError):
    """The store file cannot be opened or holds something unexpected."""


class Store:
    def __init__(self, path, open_timeout=10.0):
        directory = os.path.dirname(os.path.abspath(path))
        os.makedirs(directory, exist_ok=True)
        # Processes starting together (the two learners of a cell) open a fresh file at
        # once; switching it to WAL takes an exclusive lock for which SQLite's busy
        # handler is not always called, so "database is locked" is retried here.
        deadline = time.monotonic() + open_timeout
        while True:
            try:
                self._db = self._open(path)
                break
            except sqlite3.OperationalError as error:
                busy = 'locked' in str(error) or 'busy' in str(error)
                if not busy or time.monotonic() > deadline:
                    raise StoreError(f'cannot open the store {path}: {error}') from None
                time.sleep(0.02)
            except sqlite3.DatabaseError as error:
                raise StoreError(f'cannot open the store {path}: {error}') from None
        self._lock = threading.Lock()
        self.path = path

    @staticmethod
    def _open(path):
        db = sqlite3.connect(path, timeout=5.0, check_same_thread=False, isolation_level=None)
        try:
            db.execute('PRAGMA journal_mode=WAL')
            db.execute('PRAGMA synchronous=FULL')
            db.executescript(SCHEMA)
        except BaseException:
            db.close()
            raise
        return db

    def close(self):
        self._db.close()

    def save_learner(self, learner_id, kind, config, weights, traces, steps):
        """Write a learner's whole state in one transaction; non-finite weights or traces
        are refused (StoreError), never stored."""
        if not (np.all(np.isfinite(weights)) and np.all(np.isfinite(traces))):
            raise StoreError(f"learner '{learner_id}': non-finite weights or traces, not stored")
        with self._lock:
            self._db.execute('BEGIN IMMEDIATE')
            try:
                self._db.execute(
                    'INSERT INTO learners VALUES (?, ?, ?, ?, ?, ?, ?) ON CONFLICT(learner_id) '
                    'DO UPDATE SET '
                    'kind=excluded.kind, config=excluded.config, weights=excluded.weights, '
                    'traces=excluded.traces, steps=excluded.steps, updated=excluded.updated',
                    (
                        learner_id,
                        kind,
                        json.dumps(config),
                        np.asarray(weights, '<f8').tobytes(),
                        np.asarray(traces, '<f8').tobytes(),
                        int(steps),
                        time.time(),
                    ),
                )
                self._db.execute('COMMIT')
            except BaseException:
                self._db.execute('ROLLBACK')
                raise

    def load_learner(self, learner_id):
        """``(kind, config, weights, traces, steps)`` or None."""
        with self._lock:
            row = self._db.execute(
                'SELECT kind, config, weights, traces, steps FROM learners WHERE learner_id = ?',
                (learner_id,),
            ).fetchone()
        if row is None:
            return None
        kind, config, weights, traces, steps = row
        return (
            kind,
            json.loads(config),
            np.frombuffer(weights, '<f8').copy(),
            np.frombuffer(traces, '<f8').copy(),
            steps,
        )

    def learner_ids(self, kind=None):
        with self._lock:
            rows = self._db.execute(
                'SELECT learner_id FROM learners' + (' WHERE kind = ?' if kind else ''),
                (kind,) if kind else (),
            ).fetchall()
        return sorted(r[0] for r in rows)

    def add_trial(self, trial_id, object_name, learner, record):
        with self._lock:
            self._db.execute(
                'INSERT INTO trials (trial_id, object_name, learner, record, created) '
                'VALUES (?, ?, ?, ?, ?)',
                (trial_id, object_name, learner, json.dumps(record), time.time()),
            )

    def trials(self, object_name=None):
        with self._lock:
            rows = self._db.execute(
                'SELECT trial_id, object_name, learner, record FROM trials'
                + (' WHERE object_name = ?' if object_name else '')
                + ' ORDER BY id',
                (object_name,) if object_name else (),
            ).fetchall()
        return [dict(trial_id=t, object_name=o, learner=k, **json.loads(r)) for t, o, k, r in rows]

    # ------------------------------------------------------------ object library
    def save_object(self, object_name, parent, length, learner_id):
        """Store (or replace) an object's medial-axis tree and position learner id; the
        learner must be a stored position learner (StoreError otherwise)."""
        tree = json.dumps(
            {'parent': [int(p) for p in parent], 'length': [float(v) for v in length]}
        )
        with self._lock:
            row = self._db.execute(
                'SELECT kind FROM learners WHERE learner_id = ?', (learner_id,)
            ).fetchone()
            if row is None or row[0] != 'position':
                raise StoreError(
                    f"object '{object_name}': no position learner '{learner_id}' in the store"
                )
            self._db.execute(
                'INSERT INTO objects VALUES (?, ?, ?, ?) ON CONFLICT(object_name) DO UPDATE SET '
                'tree = excluded.tree, learner_id = excluded.learner_id, updated = '
                'excluded.updated',
                (object_name, tree, learner_id, time.time()),
            )

    def objects(self):
        """``[(object_name, parent, length, learner_id)]`` in the order they were stored."""
        with self._lock:
            rows = self._db.execute(
                'SELECT object_name, tree, learner_id FROM objects ORDER BY rowid'
            ).fetchall()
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
        with self._lock:
            self._db.execute(
                'INSERT INTO grasps VALUES (?, ?, ?) ON CONFLICT(object_name) DO UPDATE SET '
                'grasp = excluded.grasp, updated = excluded.updated',
                (object_name, json.dumps(values, allow_nan=False), time.time()),
            )

    def load_grasp(self, object_name):
        """The learned grasp of ``object_name`` (see save_grasp), or None."""
        with self._lock:
            row = self._db.execute(
                'SELECT grasp FROM grasps WHERE object_name = ?', (object_name,)
            ).fetchone()
        if row is None:
            return None
        try:
            return json.loads(row[0])
        except ValueError:
            raise StoreError(
                f"learned grasp of '{object_name}' is malformed in the store"
            ) from None

    # ------------------------------------------------------------ Kamon's knowledge base
    def save_knowledge(self, name, data):
        """Store (or replace) a knowledge base (a JSON-able dict) in one commit."""
        text = json.dumps(data, allow_nan=False)
        with self._lock:
            self._db.execute(
                'INSERT INTO knowledge VALUES (?, ?, ?) ON CONFLICT(name) DO UPDATE SET '
                'data = excluded.data, updated = excluded.updated',
                (name, text, time.time()),
            )

    def load_knowledge(self, name):
        """The knowledge base stored as ``name``, or None."""
        with self._lock:
            row = self._db.execute('SELECT data FROM knowledge WHERE name = ?', (name,)).fetchone()
        if row is None:
            return None
        try:
            return json.loads(row[0])
        except ValueError:
            raise StoreError(f"knowledge base '{name}' is malformed in the store") from None
