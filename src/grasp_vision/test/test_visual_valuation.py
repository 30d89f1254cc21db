"""Theta_diff and D_diff of the visual valuation."""

import math

import pytest

from grasp_vision.visual_valuation import d_diff, theta_diff


@pytest.mark.parametrize(
    'before, after, expected',
    [
        (0.1, 0.3, 0.2),
        (1.5, -1.5, math.pi - 3.0),
        (-0.2, 0.2, 0.4),
        (0.0, math.pi, 0.0),
    ],
)
def test_theta_diff_is_an_axis_difference(before, after, expected):
    assert theta_diff(before, after) == pytest.approx(expected)


def test_d_diff_is_the_displacement():
    assert d_diff((0.5, 0.0), (0.503, 0.004)) == pytest.approx(0.005)
