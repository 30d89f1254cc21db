"""The store's backends: every test that takes ``store_location`` (or ``fresh_store``) runs
once on a SQLite file and once on a real PostgreSQL server started for the session
(grasp_common.postgres_server). Without PostgreSQL here those cases are skipped, with the
reason; ``CELL_REQUIRE_POSTGRES=1`` (set by ``.ci/run``) makes that a failure instead."""

import pytest


@pytest.fixture(scope='session')
def postgres_server():
    from grasp_common.postgres_server import start_for_test

    server = start_for_test()
    yield server
    server.stop()


@pytest.fixture(params=['sqlite', 'postgresql'])
def fresh_store(request, tmp_path):
    """A function returning the location of a new, empty store on each call."""
    if request.param == 'sqlite':
        count = iter(range(1_000_000))
        return lambda: str(tmp_path / f'cell{next(count)}.db')
    server = request.getfixturevalue('postgres_server')
    return server.create_database


@pytest.fixture
def store_location(fresh_store):
    return fresh_store()
