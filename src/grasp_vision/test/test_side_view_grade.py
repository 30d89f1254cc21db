"""Kamon's grade from the side view's minimal height, by hand."""

import math

import pytest

from grasp_vision.side_view import side_view_grade


def test_side_view_grade_by_hand():
    # held at 11 mm above the table, fingertips 12 mm below the tool: reference -12 mm
    assert side_view_grade(-0.0125, 0.011, True) == 100.0  # within 3 mm
    assert side_view_grade(-0.0285, 0.011, True) == pytest.approx(100 * (1 - 0.0135 / 0.027))
    assert side_view_grade(-0.060, 0.011, True) == 0.0  # hangs 48 mm lower
    assert side_view_grade(-0.0125, 0.011, False) == 0.0  # the wrench says not held
    # a tall object held 20 mm up: its bottom is the reference
    assert side_view_grade(-0.035, 0.020, True) == pytest.approx(100 * (1 - 0.012 / 0.027))
    with pytest.raises(ValueError, match='finite'):
        side_view_grade(math.nan, 0.011, True)
