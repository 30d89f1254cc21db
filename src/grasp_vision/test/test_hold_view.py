"""The hand camera's hold view: the lowest point of what hangs from the hand, on depth
images built by hand (a camera looking straight down, the table and a held part)."""

import numpy as np
import pytest

from grasp_vision import hold_view
from grasp_vision.camera_model import PinholeCamera

H = 0.205  # m: the camera above the table in the hold


def camera():
    # looking straight down: optical z = -table z, x = table x, y = -table y
    rotation = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])
    return PinholeCamera(400.0, 400.0, 80.0, 60.0, 160, 120, np.array([0.0, 0.0, H]), rotation)


def depth_of(heights):
    return (H - np.asarray(heights, dtype=np.float32)).astype(np.float32)


def test_a_firm_grip_hangs_where_the_table_was():
    heights = np.zeros((120, 160), np.float32)
    heights[:, 100:] = 0.088  # the part's underside, lifted 88 mm with the hand
    heights[40:80, 100:] = 0.098  # and its top
    visible, low = hold_view.held_part_min_height(depth_of(heights), camera())
    assert visible and low == pytest.approx(0.088, abs=1e-4)
    assert hold_view.hang(low, 0.088) == pytest.approx(0.0, abs=1e-4)


def test_a_part_that_turned_in_the_fingers_hangs_lower():
    heights = np.zeros((120, 160), np.float32)
    heights[:, 80:] = np.linspace(0.088, 0.040, 80)[None, :]  # tilted away from the fingers
    visible, low = hold_view.held_part_min_height(depth_of(heights), camera())
    assert visible and low == pytest.approx(0.041, abs=2e-3)
    assert hold_view.hang(low, 0.088) == pytest.approx(0.047, abs=2e-3)


def test_only_the_table_is_not_visible_and_bad_pixels_are_ignored():
    heights = np.zeros((120, 160), np.float32)
    depth = depth_of(heights)
    depth[:10] = np.nan
    depth[10:20] = 0.0
    assert hold_view.held_part_min_height(depth, camera()) == (False, 0.0)
    heights[:, 150:] = 0.06  # 1,200 part pixels, some of them bad
    depth = depth_of(heights)
    depth[:50, 150:] = np.nan
    visible, low = hold_view.held_part_min_height(depth, camera())
    assert visible and low == pytest.approx(0.06, abs=1e-4)


def test_a_depth_image_of_the_wrong_size_or_heights_not_finite_are_refused():
    with pytest.raises(ValueError, match='does not match'):
        hold_view.held_part_min_height(np.zeros((10, 10), np.float32), camera())
    with pytest.raises(ValueError, match='finite'):
        hold_view.hang(float('nan'), 0.088)
