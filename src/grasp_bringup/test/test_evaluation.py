"""The evaluation's figures from hand-made rows, and one short run of it in the cell."""

import csv
import math

import pytest

from grasp_bringup import evaluation


def row(strategy, iteration, name, grade, trials=1, first=None, stable=True, torque=0.001):
    r = dict(strategy=strategy, iteration=iteration, object=name, trials=trials, grade=grade,
             success=grade >= 80, stable=stable, hold_torque=torque, optimal=stable and torque < 0.002, steps=trials)
    if first is not None:
        r['first_success_trial'] = first
    return r


def test_trials_to_first_success_by_hand():
    rows = [row('kamon', 1, 'a', 0, 1, 0), row('kamon', 2, 'a', 100, 1, 1),     # 2 trials for a
            row('kamon', 1, 'b', 100, 1, 1),                                     # 1 for b
            row('kamon', 1, 'c', 0, 3, 0), row('kamon', 2, 'c', 0, 3, 0)]        # never: 6 + 1
    assert evaluation.trials_to_first_success(rows) == pytest.approx((2 + 1 + 7) / 3)


def test_summary_and_pairwise_by_hand():
    rows = [row('kamon', 1, 'a', 100), row('kamon', 2, 'a', 100), row('centroid', 1, 'a', 0, stable=False),
            row('centroid', 2, 'a', 100, torque=0.004)]
    table = evaluation.summarize(rows, ['kamon', 'centroid'])
    assert table['kamon']['mean_grade'] == 100 and table['centroid']['mean_grade'] == 50
    assert table['centroid']['success'] == 0.5 and table['centroid']['optimal'] == 0.0
    assert table['centroid']['torque'] == pytest.approx(0.004)             # only stable trials count
    (a, b, n, mean, better, worse, p), = evaluation.pairwise(rows, ['kamon', 'centroid'])
    assert (a, b, n, mean, better, worse) == ('kamon', 'centroid', 2, 50.0, 1, 0)
    assert 0 < p <= 1


def test_a_short_evaluation_writes_its_report(tmp_path):
    code = evaluation.main(['--objects', 'ledge_5', '--strategies', 'kamon', 'centroid', '--iterations', '2',
                            '--jobs', '1', '--out', str(tmp_path)])
    assert code == 0
    with open(tmp_path / 'trials.csv') as f:
        rows = list(csv.DictReader(f))
    assert sorted((r['strategy'], r['iteration']) for r in rows) == [
        ('centroid', '1'), ('centroid', '2'), ('kamon', '1'), ('kamon', '2')]
    for r in rows:
        assert r['trials'] == '1' and 0 <= float(r['grade']) <= 100
        assert math.isnan(float(r['hold_torque'])) or float(r['hold_torque']) >= 0
    report = (tmp_path / 'report.md').read_text()
    assert '| kamon |' in report and '| centroid |' in report and (tmp_path / 'grades.png').stat().st_size > 0


def test_bad_arguments_are_refused(tmp_path, capsys):
    with pytest.raises(SystemExit):
        evaluation.main(['--objects', str(tmp_path / 'missing.urdf')])
    assert 'no URDF file' in capsys.readouterr().err
    with pytest.raises(SystemExit):
        evaluation.main(['--iterations', '0'])


BOX_URDF = """<?xml version="1.0"?>
<robot name="user_bar">
  <link name="base">
    <inertial><origin xyz="0 0 0.0075"/><mass value="0.12"/>
      <inertia ixx="0.0000045" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.0075"/><geometry><box size="0.10 0.02 0.015"/></geometry></visual>
    <collision><origin xyz="0 0 0.0075"/><geometry><box size="0.10 0.02 0.015"/></geometry></collision>
  </link>
</robot>
"""


def test_any_urdf_can_be_evaluated(tmp_path):
    urdf = tmp_path / 'objects' / 'user_bar.urdf'
    urdf.parent.mkdir()
    urdf.write_text(BOX_URDF)
    code = evaluation.main(['--objects', str(urdf), '--strategies', 'centroid', '--iterations', '1', '--jobs', '1',
                            '--out', str(tmp_path / 'out')])
    assert code == 0
    with open(tmp_path / 'out' / 'trials.csv') as f:
        (r,) = list(csv.DictReader(f))
    assert r['object'] == 'user_bar' and r['trials'] == '1', r
