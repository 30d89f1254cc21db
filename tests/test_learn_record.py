"""./cell learn --record: the session's topics in an MCAP file, one valuation per trial."""

import csv

import pytest
from mcap.reader import make_reader
from rclpy.serialization import deserialize_message

from grasp_bringup import learn_job
from grasp_bringup.testing import run_cell_command
from grasp_common.store import Store
from grasp_msgs.msg import GraspValuation, TrialPhase


def _learn_recorded(out, options):
    job = run_cell_command('learn', '--out', str(out), *options.split(), '--record', timeout=600)
    assert job.returncode == 0, (job.stdout + job.stderr)[-3000:]
    return job


@pytest.mark.slow
def test_a_recorded_session_holds_one_valuation_per_stored_trial(tmp_path):
    job = _learn_recorded(tmp_path, '--objects ledge_3 --presentations 1 --steps 3')
    assert 'kB a trial' in job.stdout
    # the report's 'optimal' is the cell's word checked against the true centre of mass:
    # the grasp line within TRULY_OPTIMAL_MM of it
    with open(tmp_path / 'learn.csv', newline='') as f:
        rows = list(csv.DictReader(f))
    for row in rows:
        near = float(row['centre_of_mass_to_line_mm']) <= learn_job.TRULY_OPTIMAL_MM
        assert row['truly_optimal'] == str(row['success'] == 'True' and near)
    trials = Store(str(tmp_path / 'cell.db')).trials()
    with open(tmp_path / 'session.mcap', 'rb') as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        topics = {c.topic for c in summary.channels.values()}
        assert {'/joint_states', '/grasp_executor/phase', '/self_valuation/valuation'} <= topics
        valuations = [
            deserialize_message(m.data, GraspValuation)
            for _, _, m in reader.iter_messages(topics=['/self_valuation/valuation'])
        ]
        phases = [
            deserialize_message(m.data, TrialPhase)
            for _, _, m in reader.iter_messages(topics=['/grasp_executor/phase'])
        ]
    assert len(trials) >= 1 and len(valuations) == len(trials)
    assert [v.trial_id for v in valuations] == [t['trial_id'] for t in trials]
    # each stored trial names its span on the recording's clock: its valuation ends it, and
    # every phase of that trial lies within it
    for trial, valuation in zip(trials, valuations, strict=True):
        start, end = trial['stamps']['start'], trial['stamps']['end']
        assert end == seconds(valuation.header.stamp) and start < end
        mine = [seconds(p.header.stamp) for p in phases if p.trial_id == trial['trial_id']]
        assert mine and all(start <= t <= end for t in mine)
        # and the start of each of its phases by name
        named = trial['stamps']['phases']
        assert sorted(named.values()) == pytest.approx(sorted(mine), abs=1e-9)
        for name, t in named.items():
            assert any(
                p.phase == getattr(TrialPhase, name.upper()) and seconds(p.header.stamp) == t
                for p in phases
                if p.trial_id == trial['trial_id']
            )


def seconds(stamp):
    return stamp.sec + stamp.nanosec * 1e-9


@pytest.mark.slow
def test_a_recorded_fleet_session_holds_each_cells_trials_in_its_own_file(tmp_path):
    _learn_recorded(tmp_path, '--cells 2 --objects ledge_3 ledge_5 --presentations 1 --steps 2')
    trials = Store(str(tmp_path / 'cell.db')).trials()
    for k, name in enumerate(['ledge_3', 'ledge_5']):  # object i in cell i mod 2
        with open(tmp_path / f'session_cell_{k}.mcap', 'rb') as f:
            reader = make_reader(f)
            topics = {c.topic for c in reader.get_summary().channels.values()}
            assert f'/cell_{k}/self_valuation/valuation' in topics
            assert not any(t.startswith(f'/cell_{1 - k}/') for t in topics)
            valuations = [
                deserialize_message(m.data, GraspValuation).trial_id
                for _, _, m in reader.iter_messages(topics=[f'/cell_{k}/self_valuation/valuation'])
            ]
        mine = [t['trial_id'] for t in trials if t['object_name'] == name]
        assert mine and valuations == mine
