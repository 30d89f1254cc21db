"""The store keeps every committed step; a learner reopened from it is the same learner."""

import numpy as np
import pytest

from grasp_common.store import Store, StoreError
from grasp_learner.learner_core import ORIENTATION, POSITION, PersistentLearner


def test_a_reopened_learner_continues_exactly(store_location):
    path = store_location
    store = Store(path)
    learner = PersistentLearner(store, 'orientation', ORIENTATION, seed=3)
    state = [0.022, 1.5, 1.5, 1.5, 1.5]
    action, _ = learner.select(state)
    learner.learn(state, action, -0.4, state, action)
    learner.learn(state, action, -0.1, terminal=True)
    weights = learner.sarsa.q.weights.copy()
    greedy_q = learner.select(state, greedy=True)[1]
    store.close()
    again = PersistentLearner(Store(path), 'orientation', ORIENTATION, seed=3)
    assert again.steps == 2
    assert np.array_equal(again.sarsa.q.weights, weights)
    assert again.select(state, greedy=True)[1] == pytest.approx(greedy_q)


def test_position_learners_by_id_and_copies(store_location):
    store = Store(store_location)
    first = PersistentLearner(store, 'ledge', POSITION)
    first.learn([0.01, 0.005], [0.01, 0.0], -0.5, terminal=True)
    copy = first.copy_to('ledge_b')
    assert np.array_equal(copy.sarsa.q.weights, first.sarsa.q.weights) and copy.steps == 0
    assert store.learner_ids(POSITION) == ['ledge', 'ledge_b']
    with pytest.raises(ValueError, match='state must be 2 finite'):
        first.learn([np.nan, 0.0], [0.0, 0.0], -1.0, terminal=True)
    with pytest.raises(ValueError, match='is a position learner'):
        PersistentLearner(store, 'ledge', ORIENTATION)


def test_trials_are_recorded(store_location):
    store = Store(store_location)
    store.add_trial('t1', 'ledge_3', 'orientation', {'penalty': -0.2})
    assert store.trials('ledge_3') == [
        {'trial_id': 't1', 'object_name': 'ledge_3', 'learner': 'orientation', 'penalty': -0.2}
    ]


def test_a_bad_store_file_is_a_clear_error(tmp_path):
    path = tmp_path / 'bad.db'
    path.write_bytes(b'this is not a database' * 100)
    with pytest.raises(StoreError, match='cannot open the store'):
        Store(str(path))


def test_a_knowledge_base_survives_a_reopen(store_location):
    from grasp_learner.kamon import Example, KnowledgeBase

    path = store_location
    store = Store(path)
    kb = KnowledgeBase(examples=[Example((0.1, 0.05), (0.1, 0.2, 0.03), 95.0, 3, 0.1)], trials=7)
    store.save_knowledge('kamon', kb.to_dict())
    store.close()
    store = Store(path)
    again = KnowledgeBase.from_dict(store.load_knowledge('kamon'))
    assert again.trials == 7 and again.examples[0].to_dict() == kb.examples[0].to_dict()
    assert store.load_knowledge('nothing') is None
    store.close()


def _open_and_close(path, barrier, results):
    barrier.wait()
    try:
        Store(path).close()
        results.put('ok')
    except StoreError as error:
        results.put(str(error))


def test_processes_opening_a_fresh_store_together_all_succeed(fresh_store):
    # the cell starts both learners at once on a new file; 4 processes at a barrier
    # failed to open it in a third of the cases before the open retried "locked"
    import multiprocessing

    context = multiprocessing.get_context('spawn')
    outcomes = []
    for _ in range(8):
        path = fresh_store()
        barrier, results = context.Barrier(4), context.Queue()
        processes = [
            context.Process(target=_open_and_close, args=(path, barrier, results))
            for _ in range(4)
        ]
        for process in processes:
            process.start()
        outcomes += [results.get(timeout=60) for _ in processes]
        for process in processes:
            process.join()
    assert outcomes == ['ok'] * 32


def test_a_new_learner_starts_flat_at_initial_q_and_keeps_to_what_reached_the_goal(store_location):
    store = Store(store_location)
    learner = PersistentLearner(store, 'orientation', ORIENTATION, seed=1)
    state = [0.022, 1.5, 1.5, 1.5, 1.5]
    assert learner.config['initial_q'] == -1.0
    values = [learner.sarsa.q_value(state, a) for a in learner.config['actions']]
    assert values == pytest.approx([-1.0] * len(values))
    # one rotation that reached the goal at a small penalty: greedy keeps to it (with Q
    # starting at 0, above every penalty, it would try every untried rotation first)
    chosen = learner.config['actions'][len(learner.config['actions']) // 2]
    learner.learn(state, chosen, -0.02, terminal=True)
    assert learner.select(state, greedy=True)[0] == pytest.approx(chosen)
    # a learner created with initial_q 0 starts at 0; the store keeps what it started with
    optimistic = PersistentLearner(store, 'optimistic', POSITION, config={'initial_q': 0.0})
    assert optimistic.sarsa.q_value([0.01, 0.0], [0.0, 0.0]) == pytest.approx(0.0)
    again = PersistentLearner(store, 'orientation', ORIENTATION)
    assert np.array_equal(again.sarsa.q.weights, learner.sarsa.q.weights)
    with pytest.raises(ValueError, match="unknown learner setting 'initial'"):
        PersistentLearner(store, 'bad', POSITION, config={'initial': -1.0})


def test_learned_grasps_round_trip_and_refuse_what_is_not_finite(store_location):
    import math

    import pytest

    from grasp_learner.supervisor_core import (
        ObjectGrasp,
        TrialScore,
        grasp_from_record,
        learned_grasp_record,
    )

    store = Store(store_location)
    best = TrialScore(
        ObjectGrasp(0.01, -0.002, 1.7, 0.1), (1, 1, -0.001, -0.05), True, 0.001, -0.05, 3, True
    )
    store.save_grasp('ledge_3', learned_grasp_record(best))
    again = Store(store_location)
    assert grasp_from_record(again.load_grasp('ledge_3')) == ObjectGrasp(0.01, -0.002, 1.7, 0.1)
    assert again.load_grasp('nothing') is None
    with pytest.raises(ValueError, match='finite'):
        store.save_grasp('x', dict(learned_grasp_record(best), u=math.nan))
    with pytest.raises(ValueError, match='needs u'):
        store.save_grasp('x', {'u': 0.0})
    dropped = TrialScore(ObjectGrasp(), (0, 0, -math.inf, -math.inf), False, 0.0, -3.0, 1, False)
    assert learned_grasp_record(dropped) is None


@pytest.mark.parametrize('reward', [1.7e308, -1e300, float('inf'), float('nan'), 2e6])
def test_a_learn_that_would_poison_the_weights_is_refused_and_nothing_changes(
    store_location, reward
):
    path = store_location
    learner = PersistentLearner(Store(path), 'ledge', POSITION, seed=2)
    state, action = [0.01, 0.001], list(learner.select([0.01, 0.001])[0])
    learner.learn(state, action, -1.0, state, action, False)
    weights, steps = learner.sarsa.q.weights.copy(), learner.steps
    with pytest.raises(ValueError):
        learner.learn(state, action, reward, state, action, False)
    with pytest.raises(ValueError):
        learner.learn_trail(state, [action], reward)
    assert np.array_equal(learner.sarsa.q.weights, weights) and learner.steps == steps
    reopened = PersistentLearner(Store(path), 'ledge', POSITION)
    assert np.array_equal(reopened.sarsa.q.weights, weights)
    assert reopened.select(state)[0] is not None


def test_a_huge_but_accepted_reward_that_overflows_is_refused(store_location, monkeypatch):
    from grasp_learner import learner_core

    monkeypatch.setattr(learner_core, 'MAX_REWARD', float('inf'))
    path = store_location
    learner = PersistentLearner(Store(path), 'ledge', POSITION, seed=2)
    state, action = [0.01, 0.001], list(learner.select([0.01, 0.001])[0])
    refused = 0
    for _ in range(5):  # 1.7e308 steps overflow the weights within a few updates
        before = learner.sarsa.q.weights.copy()
        try:
            learner.learn(state, action, 1.7e308, state, action, False)
        except ValueError as error:
            assert 'non-finite' in str(error)
            assert np.array_equal(learner.sarsa.q.weights, before)
            refused += 1
        assert np.all(np.isfinite(learner.sarsa.q.weights))
    assert refused >= 1
    assert np.all(np.isfinite(PersistentLearner(Store(path), 'ledge', POSITION).sarsa.q.weights))


def test_the_store_refuses_non_finite_weights(store_location):
    store = Store(store_location)
    with pytest.raises(StoreError, match='non-finite'):
        store.save_learner('x', POSITION, {}, np.array([1.0, np.nan]), np.zeros(2), 0)
    assert store.load_learner('x') is None
