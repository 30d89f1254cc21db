"""Grasp features against hand-worked cases on a 60 x 20 mm rectangle along x."""

import math

import pytest

from grasp_vision.grasp_features import compute, fingers_clear

RECT = [(-0.03, -0.01), (0.03, -0.01), (0.03, 0.01), (-0.03, 0.01)]
HALF_PI = math.pi / 2


def features(x, y, yaw, opening=0.08):
    return compute(RECT, (0.0, 0.0), 0.06, (x, y), yaw, opening)


def test_across_the_middle():
    f = features(0.0, 0.0, HALF_PI)
    assert f.length == pytest.approx(0.02)
    assert f.theta == pytest.approx((HALF_PI,) * 4)
    assert f.a1 == pytest.approx(0.0) and f.a2 == pytest.approx(0.0)
    assert f.distance == pytest.approx(0.0, abs=1e-12) and f.d == pytest.approx(0.0, abs=1e-12)
    assert f.fingers_cover
    assert sorted([f.contact1[1], f.contact2[1]]) == pytest.approx([-0.01, 0.01])


def test_off_centre_grasp_gives_d_and_kamon_d():
    f = features(0.01, 0.0, HALF_PI)
    assert f.distance == pytest.approx(0.01)
    assert f.d == pytest.approx(0.01 / 0.06)


def test_slanted_line_angles():
    yaw = HALF_PI - math.radians(20)
    f = features(0.0, 0.0, yaw)
    assert f.length == pytest.approx(0.02 / math.cos(math.radians(20)))
    assert f.a1 == pytest.approx(math.radians(20)) and f.a2 == pytest.approx(math.radians(20))
    # contour edges along x, seen counter-clockwise from a line at 70 deg: 110 deg
    assert f.theta == pytest.approx((math.radians(110),) * 4)


def test_turning_the_line_either_way_gives_different_states():
    plus, minus = (
        features(0.0, 0.0, HALF_PI + math.radians(20)),
        features(0.0, 0.0, HALF_PI - math.radians(20)),
    )
    assert plus.length == pytest.approx(minus.length)
    assert plus.theta == pytest.approx((math.radians(70),) * 4)
    assert minus.theta == pytest.approx((math.radians(110),) * 4)


def test_near_a_corner_one_flank_turns_the_corner():
    f = features(0.028, 0.0, HALF_PI)  # 2 mm from the end; flanks reach 5 mm
    off_normal = sorted(abs(t - HALF_PI) for t in f.theta)
    assert off_normal[-1] > math.radians(30) and off_normal[0] == pytest.approx(0.0, abs=1e-9)


def test_opening_decides_whether_the_fingers_cover():
    assert features(0.0, 0.0, 0.0, opening=0.08).fingers_cover
    assert features(0.0, 0.0, 0.0, opening=0.08).length == pytest.approx(0.06)
    assert not features(0.0, 0.0, 0.0, opening=0.05).fingers_cover


def test_open_fingers_clear_the_part_outside_the_opening():
    assert features(0.0, 0.0, HALF_PI).fingers_clear  # fingertips 39..56 mm off a 20 mm width
    assert features(0.0, 0.0, 0.0, opening=0.08).fingers_clear  # beyond the 60 mm length
    # opened to 60 mm along the 60 mm length: the fingertips (29..46 mm) land on its ends
    assert not features(0.0, 0.0, 0.0, opening=0.06).fingers_clear


# an L: a 100 x 20 mm arm along x and a 20 x 100 mm arm along y at its left end
L_SHAPE = [
    (-0.05, -0.01),
    (0.05, -0.01),
    (0.05, 0.01),
    (-0.03, 0.01),
    (-0.03, 0.09),
    (-0.05, 0.09),
]


def test_a_finger_beside_the_other_arm_of_an_l_lands_on_it():
    # across the long arm 5 mm from the other arm's edge: the +y fingertip (11 mm either
    # side of the line) comes down on the other arm
    assert not fingers_clear(L_SHAPE, (-0.025, 0.0), HALF_PI, 0.08)
    # 40 mm from that edge it comes down beside it
    assert fingers_clear(L_SHAPE, (0.01, 0.0), HALF_PI, 0.08)


def test_a_footprint_inside_a_large_part_is_not_clear():
    plate = [(-0.1, -0.1), (0.1, -0.1), (0.1, 0.1), (-0.1, 0.1)]  # no vertex near the fingers
    assert not fingers_clear(plate, (0.0, 0.0), 0.0, 0.08)


def test_a_line_that_misses():
    f = features(0.0, 0.05, 0.0)
    assert f.length == 0.0 and not f.fingers_cover


def test_bad_input_is_rejected():
    with pytest.raises(ValueError):
        compute(RECT[:2], (0, 0), 0.06, (0, 0), 0.0, 0.08)
    with pytest.raises(ValueError):
        compute(RECT, (0, 0), 0.06, (0, 0), math.nan, 0.08)
    with pytest.raises(ValueError, match='centre of area'):  # answered NaN features before
        compute(RECT, (math.nan, 0.0), 0.06, (0, 0), 0.0, 0.08)
    with pytest.raises(ValueError, match='centre of area'):
        compute(RECT, (0, 0), 0.0, (0, 0), 0.0, 0.08)
