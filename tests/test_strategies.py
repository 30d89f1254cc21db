"""The supervisor's one-trial strategies through the node graph (``./cell learn
--strategy``): Kamon's scheme grades each trial from the side camera, learns from the
grade and keeps its knowledge base in the store across sessions."""

import csv
import subprocess

import pytest

from grasp_bringup.testing import cell_learn, leave_graph
from grasp_common.store import Store
from grasp_learner.kamon import KnowledgeBase


def learn(out, *extra):
    """The finished ``./cell learn`` (returncode, stdout)."""
    job = cell_learn(out, *extra)
    stdout, _ = job.communicate(timeout=900)
    return subprocess.CompletedProcess(job.args, job.returncode, stdout)


@pytest.mark.slow
def test_kamon_learns_from_side_view_grades_and_keeps_its_knowledge(tmp_path):
    store_path = str(tmp_path / 'cell.db')
    job = learn(
        tmp_path, '--objects', 'ledge_5', 'ledge_3', '--presentations', '1', '--strategy', 'kamon'
    )
    assert job.returncode == 0, job.stdout[-3000:]
    with open(tmp_path / 'learn.csv') as f:
        rows = list(csv.DictReader(f))
    assert [r['trials'] for r in rows] == ['1', '1']
    grades = [float(r['grade']) for r in rows]
    assert all(0 <= g <= 100 for g in grades), grades
    store = Store(store_path)
    records = store.trials()
    assert [t['learner'] for t in records] == ['kamon', 'kamon']
    assert [t['grade'] for t in records] == grades
    knowledge = KnowledgeBase.from_dict(store.load_knowledge('kamon'))
    assert knowledge.trials == 2
    if grades[0] >= 90:  # stored; only a later trial graded below 90 could delete it
        assert len(knowledge.examples) >= 1 or grades[1] < 90
    store.close()

    # a second session on the same store goes on from that knowledge
    job = learn(
        tmp_path,
        *['--objects', 'ledge_5', '--presentations', '1', '--strategy', 'kamon', '--keep-store'],
    )
    assert job.returncode == 0, job.stdout[-3000:]
    store = Store(store_path)
    assert KnowledgeBase.from_dict(store.load_knowledge('kamon')).trials == 3
    assert len(store.trials()) == 3
    store.close()


def test_an_unknown_strategy_is_refused(tmp_path):
    job = learn(tmp_path, '--objects', 'ledge_5', '--strategy', 'magic')
    assert job.returncode == 2 and "invalid choice: 'magic'" in job.stdout


KAMON_NODE = {
    'name': 'kamon_learner',
    'package': 'grasp_learner',
    'executable': 'kamon_learner',
    'parameters': ['package://grasp_learner/config/kamon_learner.yaml'],
    'use_sim_time': False,
}


def rectangle_observation():
    """A 100 x 40 mm silhouette seen at (0.5, 0) along x, as the vision reports it."""
    from geometry_msgs.msg import Point

    from grasp_msgs.msg import ObjectObservation

    obs = ObjectObservation(
        status=ObjectObservation.STATUS_OK, axis_angle=0.0, major_length=0.1, minor_length=0.04
    )
    obs.header.frame_id = 'table'
    obs.centroid.x, obs.centroid.y = 0.5, 0.0
    obs.contour = [
        Point(x=0.5 + x, y=y)
        for x, y in ((-0.05, -0.02), (0.05, -0.02), (0.05, 0.02), (-0.05, 0.02))
    ]
    return obs


def test_the_kamon_node_rejects_bad_requests_and_keeps_what_it_learned(tmp_path, ros_node):
    import math
    import os
    import threading

    from grasp_bringup import cell_description, runner
    from grasp_bringup.testing import call_idempotent, call_service, write_cell
    from grasp_msgs.srv import KamonChoose, KamonLearn

    store_path = str(tmp_path / 'cell.db')
    cell = runner.Cell(
        cell_description.load(write_cell(tmp_path, [KAMON_NODE])),
        env=dict(os.environ, CELL_STORE=store_path),
    )
    thread = threading.Thread(target=cell.run, daemon=True)
    thread.start()
    try:
        choose = ros_node.create_client(KamonChoose, 'kamon_learner/choose')
        learn = ros_node.create_client(KamonLearn, 'kamon_learner/learn')
        obs = rectangle_observation()
        # the first request to the node just started: repeated until it is answered
        chosen = call_idempotent(
            ros_node, choose, KamonChoose.Request(observation=obs, max_opening=0.08)
        )
        assert chosen.success and chosen.found and chosen.source == 'heuristic', chosen.message
        assert abs(chosen.grasp.x - 0.5) < 0.05 and len(chosen.quality) == 3
        # bad requests: a NaN grade, an empty contour, an unknown estimator
        bad = call_service(
            ros_node,
            learn,
            KamonLearn.Request(location=chosen.location, quality=chosen.quality, grade=math.nan),
        )
        assert not bad.success and 'finite' in bad.message
        # absurd but finite quality parameters with a top grade were stored once, and then
        # every later choose said "not graspable"
        absurd = call_service(
            ros_node,
            learn,
            KamonLearn.Request(location=[0.0, 0.0], quality=[50.0, -3.0, 1e9], grade=100.0),
        )
        assert not absurd.success and 'quality' in absurd.message
        empty = rectangle_observation()
        empty.contour = []
        assert (
            'contour'
            in call_service(
                ros_node, choose, KamonChoose.Request(observation=empty, max_opening=0.08)
            ).message
        )
        assert (
            'estimator'
            in call_service(
                ros_node,
                choose,
                KamonChoose.Request(observation=obs, max_opening=0.08, estimator='magic'),
            ).message
        )
        learned = call_service(
            ros_node,
            learn,
            KamonLearn.Request(location=chosen.location, quality=chosen.quality, grade=96.0),
        )
        assert learned.success and learned.stored and learned.trials == 1 and learned.examples == 1
        # the stored example comes first now, through the estimators
        again = call_service(
            ros_node, choose, KamonChoose.Request(observation=obs, max_opening=0.08)
        )
        assert again.found and again.source == 'knowledge' and again.estimate == 96.0
    finally:
        leave_graph(ros_node)  # before the cell's nodes leave (testing.leave_graph)
        cell.request_stop('test over')
        thread.join(30.0)
    knowledge = KnowledgeBase.from_dict(Store(store_path).load_knowledge('kamon'))
    assert knowledge.trials == 1 and len(knowledge.examples) == 1


@pytest.mark.slow
def test_hybrid_learns_and_a_learned_grasp_is_used_without_exploring(tmp_path):
    # a hybrid goal: Kamon's proposal tried first (graded, learned by kamon_learner), refined
    # by Algorithm 1; the goal's best grasp becomes ledge_5's learned grasp
    job = learn(
        tmp_path,
        *['--objects', 'ledge_5', '--presentations', '1', '--steps', '3', '--strategy', 'hybrid'],
    )
    assert job.returncode == 0, job.stdout[-3000:]
    with open(tmp_path / 'learn.csv') as f:
        (first,) = list(csv.DictReader(f))
    assert 1 <= int(first['best_trial']) <= int(first['trials']) <= 3 and first['known'] == 'False'
    store = Store(str(tmp_path / 'cell.db'))
    records = store.trials('ledge_5')
    assert records[0]['learner'] == 'start' and 0 <= records[0]['grade'] <= 100
    assert KnowledgeBase.from_dict(store.load_knowledge('kamon')).trials == 1
    learned = store.load_grasp('ledge_5')
    store.close()
    assert learned is not None and learned['stable']
    # use_learned: one trial of that grasp, nothing explored
    job = learn(
        tmp_path, '--objects', 'ledge_5', '--presentations', '1', '--use-learned', '--keep-store'
    )
    assert job.returncode == 0, job.stdout[-3000:]
    with open(tmp_path / 'learn.csv') as f:
        (used,) = list(csv.DictReader(f))
    assert used['trials'] == '1' and used['known'] == 'True' and 0 <= float(used['grade']) <= 100
    store = Store(str(tmp_path / 'cell.db'))
    assert [t['learner'] for t in store.trials('ledge_5')][-1] == 'learned'
    store.close()
