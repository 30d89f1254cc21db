"""The evaluation's figures from hand-made rows, and one short run of it in the cell."""

import csv
import json

import pytest

from grasp_evaluation import evaluation, figures, report


def row(
    strategy, iteration, name, final_grade, trials=1, first=0, seed=0, com=1.0, family='straight'
):
    return dict(
        strategy=strategy,
        seed=seed,
        iteration=iteration,
        object=name,
        family=family,
        trials=trials,
        first_success_trial=first,
        success_within_budget=bool(first),
        final_grade=final_grade,
        final_success=final_grade >= 80,
        final_held=final_grade > 0,
        com_line_mm=com,
        trial_log=[],
        note='',
    )


def test_summary_by_hand():
    rows = [
        row('zhang', 1, 'a', 100, 3, 2, com=2.0),
        row('zhang', 2, 'a', 100, 1, 1, com=1.0),
        row('zhang', 1, 'b', 0, 5, 0, com=float('nan')),
        row('zhang', 2, 'b', 100, 5, 4, com=4.0),
    ]
    t = figures.summarize(rows, ['zhang'])['zhang']
    assert t['presentations'] == 4 and t['success_within_5'] == 0.75 and t['final_success'] == 0.75
    assert t['final_grade_mean'] == 75.0 and t['trials_per_presentation'] == 3.5
    assert (
        t['trials_to_first_success'] == pytest.approx((2 + 1 + 4) / 3)
        and t['never_successful'] == 1
    )
    assert t['com_line_mm_median'] == 2.0  # NaN (no final look) left out
    by = figures.by_group(rows, ['zhang'], 'iteration')
    assert by == {'zhang': {'1': 0.5, '2': 1.0}}


def test_pairwise_on_the_same_presentations_by_hand():
    rows = [row('kamon', i, n, 100, seed=s) for s in (0, 1) for i in (1, 2) for n in 'abc'] + [
        row('centroid', i, n, 0 if n in 'ab' else 100, seed=s)
        for s in (0, 1)
        for i in (1, 2)
        for n in 'abc'
    ]
    ((a, b, n, mean, better, worse, p),) = figures.pairwise(rows, ['kamon', 'centroid'])
    assert (a, b, n, better, worse) == ('kamon', 'centroid', 12, 8, 0)
    assert mean == pytest.approx(100 * 8 / 12) and 0 < p < 0.01


def test_learning_over_presentations_by_hand():
    # zhang: first trials fail at #1 and succeed at #3 on four objects, the reverse on none;
    # centroid: one better, one worse
    rows = [row('zhang', 1, n, 100, 3, 2) for n in 'abcd'] + [
        row('zhang', 2, n, 100, 1, 1) for n in 'abcd'
    ]
    rows += [row('zhang', 3, n, 100, 1, 1) for n in 'abcd']
    rows += [row('centroid', 1, 'a', 100, 1, 1), row('centroid', 3, 'a', 0, 1, 0)]
    rows += [row('centroid', 1, 'b', 0, 1, 0), row('centroid', 3, 'b', 100, 1, 1)]
    first = figures.first_trial_by_presentation(rows, ['zhang', 'centroid'])
    assert first == {'zhang': {'1': 0.0, '2': 1.0, '3': 1.0}, 'centroid': {'1': 0.5, '3': 0.5}}
    test = figures.learning_test(rows, ['zhang', 'centroid'])
    z = test['zhang']['first_trial']
    assert (z['pairs'], z['better'], z['worse']) == (4, 4, 0) and z['p'] == 0.5**4
    assert test['zhang']['final'] == dict(pairs=4, better=0, worse=0, p=1.0)
    c = test['centroid']['first_trial']
    assert (c['better'], c['worse']) == (1, 1) and c['p'] == 0.75


def test_rescore_reads_an_earlier_run(tmp_path, capsys):
    fields = 'strategy seed iteration object first_success_trial final_success final_grade'
    lines = [','.join(fields.split())]
    for seed in (0, 1):
        lines += [f'zhang,{seed},1,{n},0,True,90.0' for n in 'abc']
        lines += [f'zhang,{seed},2,{n},1,True,100.0' for n in 'abc']
    (tmp_path / 'presentations.csv').write_text('\n'.join(lines) + '\n')
    assert evaluation.main(['--rescore', str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert '| zhang | 0.00 | 1.00 |' in out and '| zhang | 6 | 6, 0, 0.0156 |' in out
    # a second run, of another strategy on the same presentations: compared pairwise
    other = tmp_path / 'other'
    other.mkdir()
    centroid = [lines[0]] + [
        f'centroid,{s},{i},{n},0,False,0.0' for s in (0, 1) for i in (1, 2) for n in 'abc'
    ]
    (other / 'presentations.csv').write_text('\n'.join(centroid) + '\n')
    assert evaluation.main(['--rescore', str(tmp_path), str(other)]) == 0
    out = capsys.readouterr().out
    assert (
        '| centroid | 12 | 0.00 | 0.0 |' in out
        and '| zhang | centroid | 12 | +95.0 | 12 | 0 |' in out
    )
    with pytest.raises(SystemExit):  # the same run twice
        evaluation.main(['--rescore', str(tmp_path), str(tmp_path)])
    assert 'both hold zhang' in capsys.readouterr().err
    (tmp_path / 'presentations.csv').write_text('strategy,seed\nzhang,x\n')
    with pytest.raises(SystemExit):
        evaluation.main(['--rescore', str(tmp_path)])
    assert 'not a presentations.csv' in capsys.readouterr().err
    with pytest.raises(SystemExit):
        evaluation.main(['--rescore', str(tmp_path / 'missing')])


def test_valuation_errors_against_the_truth():
    t = dict(
        family='box',
        kind='orientation',
        stable=True,
        held_truth=True,
        local=True,
        moved_truth_mm=0.5,
        turned_truth_deg=0.5,
        grade=100.0,
    )
    trials = [
        t,
        dict(t, held_truth=False),
        dict(t, local=False),
        dict(t, moved_truth_mm=8.0),
        dict(t, kind='final', held_truth=False),
        dict(t, grade=40.0),  # held, hanging in the fingers, valued stable
        dict(t, grade=40.0, stable=False),  # the same, valued not stable
        dict(t, stable=False),  # held firm, valued not stable
    ]
    e = figures.valuation_errors(trials)['box']
    assert e == dict(
        trials=7,
        stable_not_held=1,
        held_not_stable=2,
        hanging_valued_stable=1,
        firm_valued_unstable=1,
        unmoved_valued_moved=1,
        moved_valued_unmoved=1,
        truly_unmoved=6,
    )


# a trial the ground truth calls firm and on the line, valued stable and graded 100
FIRM_TRIAL = dict(
    strategy='zhang',
    iteration=1,
    family='box',
    kind='position',
    stable=True,
    local=True,
    held_truth=True,
    tilt_truth_deg=1.0,
    moved_truth_mm=0.5,
    turned_truth_deg=0.5,
    com_line_truth_mm=2.0,
    grade=100.0,
)


def test_truth_agreement_by_hand():
    t = FIRM_TRIAL
    trials = [
        t,
        dict(t, com_line_truth_mm=12.0),  # firm, but the line far from the centre of mass
        dict(t, tilt_truth_deg=9.0),  # held, but it swung about the grasp line
        dict(t, held_truth=False, tilt_truth_deg=float('nan'), grade=0.0),
        dict(t, grade=40.0),  # firm, graded under success (a part of two heights)
        dict(t, stable=False, moved_truth_mm=7.0),  # set back 7 mm away: not firm
        dict(t, kind='final'),
        dict(t, local=False, turned_truth_deg=8.0),  # stable, turned, and the camera saw it
    ]
    assert figures.truly_firm(t) and not figures.truly_firm(trials[2])
    assert figures.truth_agreement(trials)['box'] == dict(
        trials=7,
        valued_stable=6,
        stable_truly_firm=3,
        stable_firm_on_line=2,
        valued_unmoved=5,
        unmoved_truly_firm=3,
        graded_success=5,
        graded_truly_firm=2,
        firm_graded_below=1,
    )


def test_final_truth_by_hand_and_from_a_trials_file(tmp_path):
    t = dict(FIRM_TRIAL, kind='final')
    trials = [
        t,
        dict(t, iteration=2, com_line_truth_mm=12.0),
        dict(t, iteration=2, tilt_truth_deg=20.0),
        dict(t, kind='position'),  # not a final
        dict(t, strategy='centroid', held_truth=False),
    ]
    expected = {
        'zhang': dict(
            finals=3, truly_firm=2, on_the_line=1, truly_firm_by_presentation={'1': 1.0, '2': 0.5}
        ),
        'centroid': dict(
            finals=1, truly_firm=0, on_the_line=0, truly_firm_by_presentation={'1': 0.0}
        ),
    }
    assert figures.final_truth(trials, ['zhang', 'centroid']) == expected
    fields = [*t, 'torque', 'hang', 'local', 'object', 'seed', 'trial', 'aborted']
    report.write_csv(str(tmp_path / 'trials.csv'), fields, trials)
    again = figures.read_trials(str(tmp_path / 'trials.csv'))
    assert figures.final_truth(again, ['zhang', 'centroid']) == expected


def test_a_short_evaluation_writes_its_report(tmp_path):
    code = evaluation.main(
        [
            '--objects',
            'ledge_5',
            '--strategies',
            'zhang',
            'centroid',
            '--iterations',
            '2',
            '--budget',
            '3',
            '--orientation',
            '{"initial_q": -2.0}',
            '--jobs',
            '1',
            '--out',
            str(tmp_path),
        ]
    )
    assert code == 0
    with open(tmp_path / 'presentations.csv') as f:
        rows = list(csv.DictReader(f))
    assert sorted((r['strategy'], r['iteration']) for r in rows) == [
        ('centroid', '1'),
        ('centroid', '2'),
        ('zhang', '1'),
        ('zhang', '2'),
    ]
    for r in rows:
        assert 1 <= int(r['trials']) <= (3 if r['strategy'] == 'zhang' else 1)
        assert 0 <= float(r['final_grade']) <= 100
    with open(tmp_path / 'trials.csv') as f:
        trials = list(csv.DictReader(f))
    # every trial, the final re-executions included, one row each
    assert len(trials) == sum(int(r['trials']) for r in rows) + len(rows)
    # the ground truth of each trial: the tilt in the hold, the line to the centre of mass
    for t in trials:
        if t['held_truth'] == 'True':
            assert 0.0 <= float(t['tilt_truth_deg']) < 90.0
        assert 0.0 <= float(t['com_line_truth_mm']) < 100.0
    summary = json.loads((tmp_path / 'summary.json').read_text())
    assert set(summary['strategies']) == {'zhang', 'centroid'}
    assert summary['strategies']['zhang']['presentations'] == 2
    assert summary['orientation_learner']['initial_q'] == -2.0
    assert '--orientation \'{"initial_q": -2.0}\'' in summary['command']
    assert summary['wilcoxon_final_grade'][0]['a'] == 'zhang'
    assert set(summary['first_trial_success_by_presentation']['zhang']) == {'1', '2'}
    assert summary['learning_first_to_last']['zhang']['first_trial']['pairs'] == 1
    assert summary['truth_agreement']['catalog']['trials'] == len(trials) - len(rows)
    text = (tmp_path / 'report.md').read_text()
    assert (
        '| zhang |' in text
        and '| centroid |' in text
        and (tmp_path / 'success.png').stat().st_size > 0
    )


def test_bad_arguments_are_refused(tmp_path, capsys):
    with pytest.raises(SystemExit):
        evaluation.main(['--objects', str(tmp_path / 'missing.urdf')])
    assert 'no URDF file' in capsys.readouterr().err
    with pytest.raises(SystemExit):
        evaluation.main(['--iterations', '0'])
    for option in ('--orientation', '--position'):
        for value, message in [('[1]', 'a JSON object'), ('{"no_such": 1}', 'no_such')]:
            with pytest.raises(SystemExit):
                evaluation.main([option, value])
            assert message in capsys.readouterr().err


def test_algorithm_settings_are_typed_and_checked():
    assert evaluation.algorithm_settings(
        ['lever_threshold=0.005', 'reorient_local=true', 'steps_max=9']
    ) == {'lever_threshold': 0.005, 'reorient_local': True, 'steps_max': 9}
    for pairs, message in [
        (['no_such=1'], 'NAME one of'),
        (['steps_max=1.5'], "'1.5' is not a int"),
        (['reorient_local=yes'], "'yes' is not a bool"),
        (['torque_threshold=nan'], 'not finite'),
        (['hand_on=best'], '--hand-on'),
        (['torque_threshold'], 'need NAME=VALUE'),
    ]:
        with pytest.raises(ValueError, match=message):
            evaluation.algorithm_settings(pairs)


BOX_URDF = """<?xml version="1.0"?>
<robot name="user_bar">
  <link name="base">
    <inertial><origin xyz="0 0 0.0075"/><mass value="0.12"/>
      <inertia ixx="0.0000045" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.0075"/><geometry><box size="0.10 0.02 0.015"/></geometry></visual>
    <collision><origin xyz="0 0 0.0075"/>
      <geometry><box size="0.10 0.02 0.015"/></geometry></collision>
  </link>
</robot>
"""


def test_any_urdf_can_be_evaluated(tmp_path):
    urdf = tmp_path / 'objects' / 'user_bar.urdf'
    urdf.parent.mkdir()
    urdf.write_text(BOX_URDF)
    code = evaluation.main(
        [
            '--objects',
            str(urdf),
            '--strategies',
            'centroid',
            '--iterations',
            '1',
            '--jobs',
            '1',
            '--out',
            str(tmp_path / 'out'),
        ]
    )
    assert code == 0
    with open(tmp_path / 'out' / 'trials.csv') as f:
        r, final = list(csv.DictReader(f))
    assert final['kind'] == 'final'
    assert r['object'] == 'user_bar' and r['trial'] == '1' and final['trial'] == '2', r
    with open(tmp_path / 'out' / 'presentations.csv') as f:
        (p,) = list(csv.DictReader(f))
    assert p['family'] == 'catalog' and p['final_held'] in ('True', 'False')


def test_similarity_decisions_per_family_by_hand():
    rows = [
        dict(row('zhang', 1, 'a', 100), similarity='A', similar_family='straight'),
        dict(row('zhang', 1, 'b', 0), similarity='A', similar_family='box'),
        dict(row('zhang', 1, 'c', 100), similarity='B', similar_family='box'),
        dict(row('zhang', 1, 'd', 100), similarity='', similar_family=''),
        dict(
            row('zhang', 2, 'a', 100),
            similarity='A',
            similar_family='straight',
            note='known; similarity A',
        ),
        dict(row('kamon', 1, 'a', 100), similarity='A', similar_family='box'),
    ]
    e = figures.similarity_decisions(rows)['straight']
    assert (e['A_same'], e['A_other'], e['B_same'], e['B_other'], e['C']) == (1, 1, 0, 1, 1)
    assert e['final_success_same'] == 1.0 and e['final_success_other'] == 0.5


def test_centre_of_mass_to_line_by_family_by_hand():
    rows = [
        row('zhang', 1, 'a', 100, com=2.0),
        row('zhang', 2, 'a', 100, com=4.0, family='box'),
        row('zhang', 1, 'b', 100, com=6.0),
        row('zhang', 2, 'b', 0, com=float('nan')),
    ]
    assert figures.com_line_by_family(rows, ['zhang']) == {'zhang': {'box': 4.0, 'straight': 4.0}}
