"""experiments/trial_table.py: a store's trials as rows, in degrees and millimetres."""

import importlib.util
import math
import os

import pytest

from grasp_common.store import Store

_spec = importlib.util.spec_from_file_location(
    'trial_table',
    os.path.join(os.path.dirname(os.path.dirname(__file__)), 'experiments', 'trial_table.py'),
)
trial_table = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(trial_table)


def record(yaw, u, theta, d, stable=True):
    return dict(
        object_grasp=dict(u=u, v=0.0, yaw=yaw, direction=0.0),
        stable=stable,
        theta_diff=theta,
        d_diff=d,
        hold_torque=0.0012,
        orientation_penalty=-(theta + 100 * d),
        position_penalty=-0.12,
    )


def test_the_rows_say_where_each_grip_was_made_and_what_it_did(tmp_path):
    store = Store(str(tmp_path / 'cell.db'))
    store.add_trial(
        'ledge_bolt-100-1', 'ledge_bolt', 'orientation', record(1.309, 0.01, 0.26, 0.003)
    )
    store.add_trial('ledge_5-101-2', 'ledge_5', 'orientation', record(math.pi / 2, 0.0, 0.0, 0.0))
    store.add_trial(
        'ledge_bolt-102-3', 'ledge_bolt', 'position', record(0.0, 0.0, 0.0, 0.0, False)
    )
    rows = trial_table.rows(store, ['ledge_bolt'])
    assert [r['trial'] for r in rows] == ['1', '3']
    first = rows[0]
    assert first['grasp_yaw_deg'] == pytest.approx(75.0, abs=0.01)
    assert first['theta_diff_deg'] == pytest.approx(14.9, abs=0.01)
    assert first['d_diff_mm'] == pytest.approx(3.0) and first['u_mm'] == pytest.approx(10.0)
    assert first['hold_torque_mNm'] == pytest.approx(1.2) and first['stable']
    assert not rows[1]['stable']
    assert len(trial_table.rows(store)) == 3


def test_an_empty_store_is_said_so(tmp_path, capsys):
    out = tmp_path / 'trials.csv'
    assert trial_table.main(['--store', str(tmp_path / 'empty.db'), '--out', str(out)]) == 1
    assert 'no trials in' in capsys.readouterr().out and not out.exists()
