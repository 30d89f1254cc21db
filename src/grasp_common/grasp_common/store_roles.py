"""Roles on a PostgreSQL store shared by a fleet across machines (issue 18). No rclpy.

A fleet's store is reached over the network, so every machine gets a login role of its
own, with only the rights its nodes need:

- the **knowledge** role (orientation and position learners, object similarity, Kamon's
  knowledge base): reads everything, writes the learners, their traces, the object
  library and the knowledge bases; writes no trial.
- one role per **cell** (its supervisor): reads everything, writes learned grasps, and
  adds trials only as itself. ``trials`` gets a ``cell`` column that defaults to the
  connected role, and row-level security refuses a row whose ``cell`` is another's; no
  cell may change or delete a trial.

Run once by the store's owner (it creates the tables if they are missing)::

    python -m grasp_common.store_roles postgresql://OWNER@HOST/cell \\
        --knowledge knowledge:PASSWORD --cell cell_0:PASSWORD --cell cell_1:PASSWORD

Connect the fleet's machines with their own role and TLS, for example
``postgresql://cell_0:PASSWORD@HOST:5432/cell?sslmode=require`` (docs/fleet.md).
"""

import argparse
import sys

from grasp_common.store import POSTGRES_SCHEMES, Store, StoreError

KNOWLEDGE_WRITES = ('learners', 'traces', 'objects', 'knowledge')
CELL_WRITES = ('grasps',)


def _role(db, name, password):
    """Create the login role ``name``, or set its password if it exists."""
    from psycopg import sql

    exists = db.execute('SELECT 1 FROM pg_roles WHERE rolname = %s', (name,)).fetchall()
    verb = 'ALTER' if exists else 'CREATE'
    db.execute(
        sql.SQL('{} ROLE {} LOGIN PASSWORD {}').format(
            sql.SQL(verb), sql.Identifier(name), sql.Literal(password)
        )
    )


def secure(url, knowledge, cells):
    """Give the store at ``url`` (its owner's URL) the knowledge role and one role per cell:
    ``knowledge``: ``(name, password)``; ``cells``: ``{name: password}``. Idempotent."""
    if not url.startswith(POSTGRES_SCHEMES):
        raise StoreError('roles are for a PostgreSQL store (a SQLite file has no users)')
    Store(url).close()  # the tables
    import psycopg
    from psycopg import sql

    with psycopg.connect(url, autocommit=True) as db, db.transaction():
        db.execute(
            'ALTER TABLE trials ADD COLUMN IF NOT EXISTS cell TEXT NOT NULL DEFAULT current_user'
        )
        db.execute('ALTER TABLE trials ENABLE ROW LEVEL SECURITY')
        db.execute('DROP POLICY IF EXISTS trials_read ON trials')
        db.execute('DROP POLICY IF EXISTS trials_own ON trials')
        db.execute('CREATE POLICY trials_read ON trials FOR SELECT USING (true)')
        db.execute(
            'CREATE POLICY trials_own ON trials FOR INSERT WITH CHECK (cell = current_user)'
        )
        everything = sql.SQL('ALL TABLES IN SCHEMA public')
        _role(db, *knowledge)
        name = sql.Identifier(knowledge[0])
        db.execute(sql.SQL('GRANT SELECT ON {} TO {}').format(everything, name))
        for table in KNOWLEDGE_WRITES:
            db.execute(
                sql.SQL('GRANT INSERT, UPDATE, DELETE ON {} TO {}').format(
                    sql.Identifier(table), name
                )
            )
        db.execute(sql.SQL('GRANT USAGE ON ALL SEQUENCES IN SCHEMA public TO {}').format(name))
        for cell, password in cells.items():
            _role(db, cell, password)
            name = sql.Identifier(cell)
            db.execute(sql.SQL('GRANT SELECT ON {} TO {}').format(everything, name))
            db.execute(sql.SQL('GRANT INSERT ON trials TO {}').format(name))
            db.execute(sql.SQL('GRANT USAGE ON SEQUENCE trials_id_seq TO {}').format(name))
            for table in CELL_WRITES:
                db.execute(
                    sql.SQL('GRANT INSERT, UPDATE ON {} TO {}').format(sql.Identifier(table), name)
                )


def _name_and_password(text):
    name, colon, password = text.partition(':')
    if not colon or not name or not password:
        raise argparse.ArgumentTypeError(f"'{text}' is not NAME:PASSWORD")
    return name, password


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog='python -m grasp_common.store_roles', description=__doc__.splitlines()[0]
    )
    parser.add_argument('url', help="the store's URL as its owner (postgresql://...)")
    parser.add_argument('--knowledge', type=_name_and_password, required=True)
    parser.add_argument('--cell', type=_name_and_password, action='append', default=[])
    args = parser.parse_args(argv)
    try:
        secure(args.url, args.knowledge, dict(args.cell))
    except StoreError as error:
        print(f'store_roles: {error}', file=sys.stderr)
        return 2
    print(f'store_roles: {args.knowledge[0]} and {len(args.cell)} cell role(s) set')
    return 0


if __name__ == '__main__':
    sys.exit(main())
