"""Several processes learning one learner at once lose no update: the final weights equal
the same updates applied one by one in the order the store committed them, each cell's
eligibility traces its own (issue 18). Runs on both backends (conftest.py)."""

import math
import multiprocessing

import numpy as np
import pytest

from grasp_common.store import Store
from grasp_learner.learner_core import ORIENTATION, POSITION, PersistentLearner

WORKERS, UPDATES = 4, 20


def _transition(kind, rng):
    """A random step of a learner of ``kind``: ('learn', args) or ('trail', args)."""
    if kind == ORIENTATION:
        state = [rng.uniform(0.0, 0.08)] + list(rng.uniform(0.0, math.pi, 4))
        actions = [[a] for a in np.linspace(-math.pi / 2, math.pi / 2, 13)]
    else:
        state = [rng.uniform(0.0, 0.06), rng.uniform(-0.01, 0.01)]
        actions = [[x, 0.0] for x in np.linspace(-0.03, 0.03, 7)]
    action = actions[rng.integers(len(actions))]
    reward = float(rng.uniform(-3.0, 0.0))
    if rng.random() < 0.2:
        return 'trail', (state, [actions[rng.integers(len(actions))] for _ in range(2)], reward)
    terminal = bool(rng.random() < 0.3)
    next_state = None if terminal else state
    next_action = None if terminal else actions[rng.integers(len(actions))]
    episode_start = bool(rng.random() < 0.3)
    return 'learn', (state, action, reward, next_state, next_action, terminal, episode_start)


def _with_episode(what, arguments, episode):
    return arguments + (episode,) if what == 'learn' else arguments


def _apply(learner, what, arguments):
    if what == 'trail':
        return learner.learn_trail(*arguments)
    return learner.learn(*arguments)


def _worker(location, kind, worker, barrier, results):
    learner = PersistentLearner(Store(location), 'shared', kind, seed=worker)
    rng = np.random.default_rng(100 + worker)
    barrier.wait()
    log = []
    for _ in range(UPDATES):
        what, arguments = _transition(kind, rng)
        arguments = _with_episode(what, arguments, f'/cell_{worker}/grasp_supervisor')
        if rng.random() < 0.5:  # a cell selects between its updates
            learner.select(arguments[0])
        delta = _apply(learner, what, arguments)
        log.append((learner.last_commit, what, arguments, delta))
    results.put(log)


@pytest.mark.parametrize('kind', [ORIENTATION, POSITION])
def test_concurrent_updates_equal_the_same_updates_one_by_one_in_commit_order(
    fresh_store, tmp_path, kind
):
    location = fresh_store()
    PersistentLearner(Store(location), 'shared', kind)  # created before the workers start
    context = multiprocessing.get_context('spawn')
    barrier, results = context.Barrier(WORKERS), context.Queue()
    processes = [
        context.Process(target=_worker, args=(location, kind, k, barrier, results))
        for k in range(WORKERS)
    ]
    for process in processes:
        process.start()
    logs = [results.get(timeout=300) for _ in processes]
    for process in processes:
        process.join()
    committed = sorted(entry for log in logs for entry in log)
    # version 1 is the creation; every update committed one version, none twice
    assert [entry[0] for entry in committed] == list(range(2, 2 + WORKERS * UPDATES))

    replay = PersistentLearner(Store(str(tmp_path / 'replay.db')), 'shared', kind)
    for _, what, arguments, delta in committed:
        assert _apply(replay, what, arguments) == delta  # the same TD error each time
    shared = Store(location)
    _, _, weights, _, steps = shared.load_learner('shared')
    assert np.array_equal(weights, replay.sarsa.q.weights)
    for k in range(WORKERS):  # each cell's trail, as the same steps left it
        episode = f'/cell_{k}/grasp_supervisor'
        traces = shared.load_traces('shared', episode)
        assert np.array_equal(traces, replay.store.load_traces('shared', episode))
    assert steps == sum(what == 'learn' for _, what, _, _ in committed)
    assert not np.array_equal(
        weights, PersistentLearner(Store(fresh_store()), 'x', kind).sarsa.q.weights
    )


def test_a_learner_takes_up_what_another_process_committed(store_location):
    first = PersistentLearner(Store(store_location), 'ledge', POSITION)
    second = PersistentLearner(Store(store_location), 'ledge', POSITION)
    state, action = [0.02, 0.004], [0.01, 0.0]
    before = second.sarsa.q_value(state, action)
    first.learn(state, action, -0.05, terminal=True)
    assert second.select(state, greedy=True) is not None  # a select refreshes
    assert second.sarsa.q_value(state, action) == pytest.approx(first.sarsa.q_value(state, action))
    assert second.sarsa.q_value(state, action) != before
    second.learn(state, action, -0.05, terminal=True)  # learned on top of first's update
    assert second.steps == 2 and Store(store_location).load_learner('ledge')[4] == 2


def test_a_learner_alone_does_not_reload_after_its_own_episode_steps(store_location):
    store = Store(store_location)
    learner = PersistentLearner(store, 'ledge', POSITION)
    loads = []
    load = store.load_learner_versioned
    store.load_learner_versioned = lambda *a: loads.append(a) or load(*a)
    state, action = [0.02, 0.004], [0.01, 0.0]
    for _ in range(3):
        learner.select(state)
        learner.learn(state, action, -0.5, state, action, episode='/cell_0/grasp_supervisor')
    learner.select(state)
    assert loads == [], 'what it committed itself it holds already'
    assert np.array_equal(learner.sarsa.q.weights, load('ledge')[2])
    PersistentLearner(Store(store_location), 'ledge', POSITION).learn(
        state, action, -0.5, terminal=True
    )
    learner.select(state)  # another process committed: taken up
    assert len(loads) == 1 and np.array_equal(learner.sarsa.q.weights, load('ledge')[2])


def test_a_learner_created_by_two_processes_at_once_is_created_once(store_location):
    store = Store(store_location)
    assert store.create_learner('x', POSITION, {}, np.zeros(3), np.zeros(3)) is True
    assert store.create_learner('x', POSITION, {}, np.ones(3), np.zeros(3)) is False
    assert np.array_equal(store.load_learner('x')[2], np.zeros(3))
    with pytest.raises(KeyError, match="no learner 'nothing'"):
        store.update_learner('nothing', lambda w, t, s: (w, t, s, None))


def _two_steps(location, second_episode, second_starts):
    """cell_0 takes a step of an episode it has not finished; then a second step, of
    ``second_episode``; the learner's weights after both."""
    state, action = [0.02, 0.004], [0.01, 0.0]
    PersistentLearner(Store(location), 'ledge', POSITION).learn(
        state, action, -0.5, state, action, episode='/cell_0/grasp_supervisor'
    )
    PersistentLearner(Store(location), 'ledge', POSITION).learn(
        [0.05, -0.004],
        [-0.01, 0.0],
        -0.5,
        terminal=True,
        episode_start=second_starts,
        episode=second_episode,
    )
    return Store(location).load_learner('ledge')


def test_each_episode_keeps_its_own_traces(fresh_store):
    # a second cell's step starts from no trail, not from the first cell's ...
    _, _, weights, own, _ = _two_steps(fresh_store(), '/cell_1/grasp_supervisor', False)
    assert not np.any(own), "an episode's steps leave the learner's own traces alone"
    fresh = _two_steps(fresh_store(), '/cell_0/grasp_supervisor', True)[2]
    assert np.array_equal(weights, fresh)
    # ... which it would have taken up had both been one episode
    mixed = _two_steps(fresh_store(), '/cell_0/grasp_supervisor', False)[2]
    assert not np.array_equal(weights, mixed)


def _learn_until_killed(location, kind, committed):
    learner = PersistentLearner(Store(location), 'shared', kind)
    rng = np.random.default_rng(7)
    while True:
        what, arguments = _transition(kind, rng)
        _apply(learner, what, arguments)
        committed.value = learner.last_commit  # after the commit returned


def test_a_learner_killed_mid_update_leaves_exactly_its_first_updates(fresh_store, tmp_path):
    import os
    import signal
    import time

    location = fresh_store()
    PersistentLearner(Store(location), 'shared', POSITION)
    context = multiprocessing.get_context('spawn')
    # no lock: a worker killed while it held the Value's lock left this test waiting on it
    # for ever (seen once in CI); one aligned 64-bit word is written and read whole
    committed = context.Value('q', 0, lock=False)
    worker = context.Process(target=_learn_until_killed, args=(location, POSITION, committed))
    worker.start()
    deadline = time.monotonic() + 120.0
    while committed.value < 31 and time.monotonic() < deadline:
        time.sleep(0.005)
    os.kill(worker.pid, signal.SIGKILL)  # wherever it is: in a transaction, or between
    worker.join()
    seen = committed.value - 1  # updates the worker saw committed (version 1: creation)
    assert seen >= 30
    store = Store(location)
    version = store.learner_version('shared')
    # every update it saw committed is there, and at most the one it was making besides
    assert seen <= version - 1 <= seen + 1
    replay = PersistentLearner(Store(str(tmp_path / 'replay.db')), 'shared', POSITION)
    rng = np.random.default_rng(7)  # the worker's updates, in its order
    for _ in range(version - 1):
        _apply(replay, *_transition(POSITION, rng))
    assert np.array_equal(store.load_learner('shared')[2], replay.sarsa.q.weights)


def _append_to_knowledge(location, worker, count):
    store = Store(location)
    for k in range(count):
        store.update_knowledge(
            'kamon', lambda data, k=k: ({'log': (data or {'log': []})['log'] + [[worker, k]]}, k)
        )


def test_replicas_updating_one_knowledge_base_at_once_lose_no_update(store_location):
    context = multiprocessing.get_context('spawn')
    workers = [
        context.Process(target=_append_to_knowledge, args=(store_location, w, 15))
        for w in range(3)
    ]
    for worker in workers:
        worker.start()
    for worker in workers:
        worker.join(120)
        assert worker.exitcode == 0
    store = Store(store_location)
    log = store.load_knowledge('kamon')['log']
    assert len(log) == 45  # every update on top of the last one committed
    for w in range(3):
        assert [k for who, k in log if who == w] == list(range(15))
    # an update that raises commits nothing
    before = store.knowledge_updated('kamon')
    with pytest.raises(ValueError):
        store.update_knowledge('kamon', lambda data: (_ for _ in ()).throw(ValueError('no')))
    assert store.knowledge_updated('kamon') == before
    assert len(store.load_knowledge('kamon')['log']) == 45
