"""experiments/grasp_sweep.py on ledge_bolt: the parallel gripper's closing fingers turn a
ledge gripped off its perpendicular into the jaws, and the cell's own valuation sees it."""

import importlib.util
import os

import numpy as np

from grasp_evaluation.in_process_cell import InProcessCell

_spec = importlib.util.spec_from_file_location(
    'grasp_sweep',
    os.path.join(os.path.dirname(os.path.dirname(__file__)), 'experiments', 'grasp_sweep.py'),
)
grasp_sweep = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(grasp_sweep)


def test_a_grip_off_the_perpendicular_turns_the_ledge_and_is_not_locally_optimal(tmp_path):
    cell = InProcessCell(str(tmp_path / 'cell.db'), seed=3)
    try:
        cell.present('ledge_bolt')
        rows = list(grasp_sweep.sweep(cell, np.random.default_rng(3), 1, [0.0, 30.0], [0.0]))
    finally:
        cell.close()
    across, off = rows
    assert across['stable'] and off['stable']
    # across the ledge: it stays where it lay (the local criterion's tolerance is 0.3)
    assert across['theta_diff_deg'] < 3.0
    assert across['orientation_penalty'] > -0.3
    # 30 deg off: the ledge turns into the jaws by about that much
    assert 20.0 < off['theta_diff_deg'] < 40.0
    assert off['orientation_penalty'] < -0.3
