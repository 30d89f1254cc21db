"""What every test of the repository shares: its markers, and a ROS domain of its own for
each pytest-xdist worker.

``./cell test`` leases one ROS_DOMAIN_ID for the session. Under ``-n N`` each worker
brings up cells of its own, whose nodes would meet the other workers' nodes of the same
names on that domain: a worker leases a second domain here and its node processes
inherit it. The lease lives as long as the worker.

Markers, set from where a test lives (pytest.ini registers them):
- ``unit``: ``src/*/test``, the packages' own tests, no node graph needed;
- ``graph``: ``tests/``, the tests across packages, most bring nodes up;
- ``load``: set by a module itself (``pytestmark``): a test about the machine's speed,
  run again by CI beside CPU burners.
"""

import os

import pytest

_leases = []


def pytest_configure(config):
    if os.environ.get('PYTEST_XDIST_WORKER') is None or 'ROS_DOMAIN_ID' not in os.environ:
        return
    from grasp_bringup import isolation

    lease = isolation.DomainLease().__enter__()
    _leases.append(lease)
    os.environ['ROS_DOMAIN_ID'] = str(lease.domain_id)


def pytest_unconfigure(config):
    while _leases:
        _leases.pop().__exit__(None, None, None)


def pytest_collection_modifyitems(config, items):
    root = str(config.rootpath)
    for item in items:
        where = os.path.relpath(str(item.path), root).split(os.sep)
        if where[0] == 'tests':
            item.add_marker(pytest.mark.graph)
        elif where[0] == 'src' and len(where) > 2 and where[2] == 'test':
            item.add_marker(pytest.mark.unit)
