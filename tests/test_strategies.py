"""The supervisor's one-trial strategies through the node graph (``./cell learn
--strategy``): Kamon's scheme grades each trial from the side camera, learns from the
grade and keeps its knowledge base in the store across sessions."""

import csv
import subprocess

from cell_testing import CELL
from grasp_learner.kamon import KnowledgeBase
from grasp_learner.store import Store


def learn(out, *extra):
    return subprocess.run([CELL, 'learn', '--out', str(out), *extra], stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, text=True, timeout=900)


def test_kamon_learns_from_side_view_grades_and_keeps_its_knowledge(tmp_path):
    store_path = str(tmp_path / 'cell.db')
    job = learn(tmp_path, '--objects', 'ledge_5', 'ledge_3', '--presentations', '1', '--strategy', 'kamon')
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
    if grades[0] >= 90:         # stored; only a later trial graded below 90 could delete it
        assert len(knowledge.examples) >= 1 or grades[1] < 90
    store.close()

    # a second session on the same store goes on from that knowledge
    job = learn(tmp_path, '--objects', 'ledge_5', '--presentations', '1', '--strategy', 'kamon', '--keep-store')
    assert job.returncode == 0, job.stdout[-3000:]
    store = Store(store_path)
    assert KnowledgeBase.from_dict(store.load_knowledge('kamon')).trials == 3
    assert len(store.trials()) == 3
    store.close()


def test_an_unknown_strategy_is_refused(tmp_path):
    job = learn(tmp_path, '--objects', 'ledge_5', '--strategy', 'magic')
    assert job.returncode == 2 and "invalid choice: 'magic'" in job.stdout
