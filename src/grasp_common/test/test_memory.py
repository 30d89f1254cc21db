"""keep_freed_memory: an image-sized array made again and again comes from memory the
process already has, not from fresh pages (counted as the kernel's minor page faults)."""

import os
import subprocess
import sys
import textwrap

import pytest

from grasp_common import memory

PAGE = os.sysconf('SC_PAGE_SIZE')
CHURN = textwrap.dedent(
    """
    import numpy as np
    from grasp_common import memory
    {setup}
    np.ones((480, 640)).sum()  # the first one takes its pages in any case
    before = memory.minor_faults()
    for _ in range(20):
        a = np.ones((480, 640))  # 2.4 MB, as a depth image in float64
        b = a * 2.0
        del a, b
    print((memory.minor_faults() - before) / 20)
    """
)
PAGES = 2 * 480 * 640 * 8 // PAGE  # what the two arrays of a turn would take afresh


def faults_per_turn(setup='', env=None):
    """Minor page faults per turn of the churn, in a process of its own."""
    out = subprocess.run(
        [sys.executable, '-c', CHURN.format(setup=setup)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return float(out.stdout.split()[-1])


def glibc():
    try:
        return bool(os.confstr('CS_GNU_LIBC_VERSION'))
    except (ValueError, OSError):
        return False


@pytest.fixture
def plain_environment():
    env = {k: v for k, v in os.environ.items() if k not in memory.ENVIRONMENT}
    env.pop(memory.SWITCH, None)
    return env


@pytest.mark.skipif(not glibc(), reason='mallopt is glibc')
def test_kept_memory_takes_no_fresh_pages_where_malloc_by_default_does(plain_environment):
    default = faults_per_turn(env=plain_environment)
    kept = faults_per_turn('assert memory.keep_freed_memory()', env=plain_environment)
    started = faults_per_turn(env=dict(plain_environment, **memory.ENVIRONMENT))
    assert default > 0.5 * PAGES  # the premise: by default every turn takes fresh pages
    assert kept < 0.05 * PAGES
    assert started < 0.05 * PAGES  # the environment a child is started with does the same


@pytest.mark.skipif(not glibc(), reason='mallopt is glibc')
def test_cell_malloc_default_leaves_malloc_as_it_is(plain_environment):
    env = dict(plain_environment, **{memory.SWITCH: 'default'})
    assert faults_per_turn('assert not memory.keep_freed_memory()', env=env) > 0.5 * PAGES


def test_the_environment_for_a_child_keeps_what_is_set_and_obeys_the_switch(monkeypatch):
    for name in memory.ENVIRONMENT:
        monkeypatch.delenv(name, raising=False)
    monkeypatch.delenv(memory.SWITCH, raising=False)
    assert memory.environment() == memory.ENVIRONMENT
    monkeypatch.setenv('MALLOC_TRIM_THRESHOLD_', '1')
    assert 'MALLOC_TRIM_THRESHOLD_' not in memory.environment()
    monkeypatch.setenv(memory.SWITCH, 'default')
    assert memory.environment() == {}
