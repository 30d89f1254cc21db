"""The main job survives its learners: SIGKILL both learner nodes in the middle of
``./cell learn``, start it again on the same store, and nothing committed is lost."""

import os
import signal
import time

import numpy as np
import pytest

from grasp_bringup.testing import cell_learn, descendants
from grasp_common.store import Store

# CI runs this module again beside CPU burners:
# killed learners and a learning session on a busy machine.
pytestmark = pytest.mark.load

LEARNERS = ('lib/grasp_learner/orientation_learner', 'lib/grasp_learner/position_learner')


def wait_for_trials(store_path, count, job, timeout=300.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and job.poll() is None:
        if os.path.exists(store_path) and len(Store(store_path).trials()) >= count:
            return True
        time.sleep(0.5)
    return False


@pytest.mark.slow
def test_learners_killed_mid_session_lose_nothing_and_learning_goes_on(tmp_path):
    store_path = str(tmp_path / 'cell.db')
    job = cell_learn(tmp_path, '--objects', 'ledge_3', 'l_shape', '--presentations', '3')
    try:
        assert wait_for_trials(store_path, 3, job), job.communicate(timeout=60)[0][-3000:]
        learners = [
            pid for pid, command in descendants(job.pid) if any(s in command for s in LEARNERS)
        ]
        assert len(learners) == 2
        for pid in learners:
            os.kill(pid, signal.SIGKILL)
        output, _ = job.communicate(timeout=120)
    finally:
        if job.poll() is None:
            os.killpg(job.pid, signal.SIGKILL)
    assert job.returncode == 1, output[-3000:]
    assert 'exited with code -9' in output and 'continue with --keep-store' in output

    store = Store(store_path)
    before = store.trials()
    orientation = store.load_learner('orientation')
    position = {name: store.load_learner(name) for name in ('ledge_3', 'l_shape')}
    learned = {
        'orientation': orientation[4],
        'position': sum(p[4] for p in position.values() if p),
    }
    done = {k: sum(t['learner'] == k for t in before) for k in learned}
    # every trial is written before its transition is learned: at most the last one of
    # each learner is without its committed step
    for kind in learned:
        assert done[kind] - 1 <= learned[kind] <= done[kind], (kind, learned, done)
    # three trials: the first is an orientation step, the others either learner's
    assert learned['orientation'] >= 1 and learned['orientation'] + learned['position'] >= 2

    job = cell_learn(
        tmp_path, '--objects', 'ledge_5', '--presentations', '1', '--steps', '3', '--keep-store'
    )
    output, _ = job.communicate(timeout=600)
    assert job.returncode == 0, output[-3000:]
    store = Store(store_path)
    after = store.trials()
    assert after[: len(before)] == before  # no committed trial lost
    new = after[len(before) :]
    assert 1 <= len(new) <= 3, output[-3000:]
    # the hand camera's view of the holds came through the graph (hold_view): the parts
    # it saw lifted firmly hang where a firm grip keeps them
    seen = [t['hang'] for t in after if t['lifted'] and t.get('hang') is not None]
    assert seen, [(t['lifted'], t.get('hang')) for t in after]
    assert min(seen) < 0.004, seen
    # and its grip view (grip_view): the part the fingers closed on stayed where they
    # closed on it, in the hand camera's depth, in at least one of the holds
    shifts = [t['grip_shift'] for t in after if t['lifted'] and t.get('grip_shift') is not None]
    assert shifts, [(t['lifted'], t.get('grip_shift')) for t in after]
    assert min(shifts) < 0.002, shifts
    steps = store.load_learner('orientation')[4]
    new_orientation = sum(t['learner'] == 'orientation' for t in new)
    assert steps == learned['orientation'] + new_orientation  # went on from the saved step
    # the weights went on from the saved ones: they changed, and only where trials taught
    assert (
        not np.array_equal(store.load_learner('orientation')[2], orientation[2])
        or new_orientation == 0
    )
