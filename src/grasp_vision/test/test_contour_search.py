"""Kamon's S3 search on a silhouette contour, against hand-worked cases on a rectangle."""

import math

import numpy as np
import pytest

from grasp_vision import contour_search as cs

# 100 x 40 mm, centred at the origin, counter-clockwise
RECT = [(-0.05, -0.02), (0.05, -0.02), (0.05, 0.02), (-0.05, 0.02)]


@pytest.fixture
def rect():
    return cs.Contour(RECT)


def test_straight_across_the_centre(rect):
    pts = cs.locate_s3(rect, (0, 0), 0.0, 0.1, 0.0, 0.0)
    assert pts.p1 == pytest.approx([0.0, 0.02]) and pts.p2 == pytest.approx([0.0, -0.02])
    assert pts.n1 == pytest.approx([0.0, -1.0]) and pts.n2 == pytest.approx([0.0, 1.0])
    q = cs.quality(pts, (0, 0), 0.1)
    assert (q.a1, q.a2, q.d) == pytest.approx((0.0, 0.0, 0.0), abs=1e-9)


def test_f1_moves_along_the_axis_and_the_direction_flips_it(rect):
    pts = cs.locate_s3(rect, (0, 0), 0.0, 0.1, 0.25, 0.0)
    assert pts.p1 == pytest.approx([0.025, 0.02])
    assert cs.quality(pts, (0, 0), 0.1).d == pytest.approx(0.25)
    back = cs.locate_s3(rect, (0, 0), 0.0, 0.1, 0.25, 0.0, direction=-1)
    assert back.p1 == pytest.approx([-0.025, -0.02])  # left of -x is -y


def test_f2_turns_towards_the_centre_of_mass(rect):
    pts = cs.locate_s3(rect, (0, 0), 0.0, 0.1, 0.25, math.radians(10))
    # from (25, 20) mm down 40 mm and 40 tan(10 deg) = 7.05 mm towards the centre (-x)
    assert pts.p2 == pytest.approx([0.025 - 0.04 * math.tan(math.radians(10)), -0.02])
    q = cs.quality(pts, (0, 0), 0.1)
    assert q.a1 == pytest.approx(math.radians(10)) and q.a2 == pytest.approx(math.radians(10))
    # the centre's distance from the line through (25, 20) and (17.95, -20) mm, per 100 mm
    p1, p2 = pts.p1, pts.p2
    line = (p2 - p1) / np.linalg.norm(p2 - p1)
    assert q.d == pytest.approx(abs(p1[0] * line[1] - p1[1] * line[0]) / 0.1)


def test_corners_and_outside_starts_are_invalid(rect):
    assert cs.locate_s3(rect, (0, 0), 0.0, 0.1, 0.49, 0.0) is None  # P1 1 mm from a corner
    assert cs.locate_s3(rect, (0, 0), 0.0, 0.1, 0.6, 0.0) is None  # starts outside the object
    # a clockwise polygon gives the same internal normals
    pts = cs.locate_s3(cs.Contour(RECT[::-1]), (0, 0), 0.0, 0.1, 0.0, 0.0)
    assert pts.n1 == pytest.approx([0.0, -1.0])


def test_s0_points_lie_on_the_boundary(rect):
    rng = np.random.default_rng(0)
    found = [p for p in (cs.locate_s0(rect, rng) for _ in range(50)) if p is not None]
    assert len(found) > 30
    for p in found:
        for point in (p.p1, p.p2):
            assert min(abs(abs(point[0]) - 0.05), abs(abs(point[1]) - 0.02)) < 1e-12


@pytest.mark.parametrize(
    'points', [[(0, 0), (1, 1)], [(0, 0), (1, 0), (math.nan, 1)], np.zeros((3, 3))]
)
def test_bad_contours_are_rejected(points):
    with pytest.raises(ValueError, match='contour'):
        cs.Contour(points)


def test_inside_an_l_by_the_even_odd_rule():
    # an L: 60 x 60 mm with the upper right 40 x 40 mm cut away; a grid off the edges
    ell = np.array([(0, 0), (0.06, 0), (0.06, 0.02), (0.02, 0.02), (0.02, 0.06), (0, 0.06)])
    xs, ys = np.meshgrid(np.linspace(-0.0025, 0.0625, 14), np.linspace(-0.0025, 0.0625, 14))
    points = np.column_stack([xs.ravel(), ys.ravel()])
    inner = (points > 0).all(axis=1) & (points < 0.06).all(axis=1)
    expected = inner & ~((points[:, 0] > 0.02) & (points[:, 1] > 0.02))
    assert np.array_equal(cs.inside(ell, points), expected)
    contour = cs.Contour(ell)
    assert [contour.contains(p) for p in points] == list(expected)
