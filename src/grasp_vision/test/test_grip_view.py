"""The hand camera's grip view: depth images built by hand of a part on the table with the
fingers closed, and of the same part in the hold, rigidly lifted or turned in the fingers."""

import math

import numpy as np
import pytest

from grasp_vision import grip_view
from grasp_vision.camera_model import PinholeCamera

DOWN = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])  # optical z = -table z
LIFT = 0.09  # m


def camera(height):
    return PinholeCamera(400.0, 400.0, 80.0, 60.0, 160, 120, np.array([0.0, 0.0, height]), DOWN)


def part_heights(tilt=0.0):
    """A 40 mm box top 20 mm high under the camera's middle (column 80 is the grasp line),
    turned by ``tilt`` (rad) about the line; pixels are 0.25 mm at this depth."""
    heights = np.zeros((120, 160), np.float32)
    x = (np.arange(160) - 80) * 0.00025  # m across the line, roughly
    heights[20:100, 20:140] = 0.020 + np.tan(tilt) * x[None, 20:140]
    return heights


def view(heights, camera_height, lift=0.0):
    """The grid of a camera at ``camera_height`` over the table seeing ``heights`` raised
    by ``lift``; the table stays where it is."""
    raised = np.where(heights > 0, heights + lift, 0.0)
    depth = (camera_height - raised).astype(np.float32)
    return grip_view.part_depth(depth, camera(camera_height))


def test_a_rigid_grip_does_not_shift():
    closed = view(part_heights(), 0.10)
    held = view(part_heights(), 0.10 + LIFT, LIFT)
    assert grip_view.grip_shift(closed, held) == pytest.approx(0.0, abs=1e-6)


def test_a_part_that_turns_about_the_grasp_line_shifts_on_both_sides():
    closed = view(part_heights(), 0.10)
    for tilt in (math.radians(5.0), math.radians(-5.0)):
        held = view(part_heights(tilt), 0.10 + LIFT, LIFT)
        shift = grip_view.grip_shift(closed, held)
        # the box's edge 15 mm from the line moves 15 mm * tan 5 degrees = 1.3 mm
        assert 0.001 < shift < 0.0016


def test_a_part_gone_from_view_has_moved_and_too_little_part_is_no_comparison():
    closed = view(part_heights(), 0.10)
    gone = view(np.zeros((120, 160), np.float32), 0.10 + LIFT)
    assert grip_view.grip_shift(closed, gone) == math.inf
    nothing = view(np.zeros((120, 160), np.float32), 0.10)
    assert grip_view.grip_shift(nothing, gone) is None


def test_bad_pixels_are_not_part_and_bad_input_is_refused():
    depth = (0.10 - part_heights()).astype(np.float32)
    depth[:60] = np.nan
    depth[60:70] = 0.0
    grid = grip_view.part_depth(depth, camera(0.10))
    assert np.isfinite(grid[:15]).sum() == 0 and np.isfinite(grid[18:]).sum() > 100
    with pytest.raises(ValueError, match='does not match'):
        grip_view.part_depth(np.zeros((10, 10), np.float32), camera(0.10))
    with pytest.raises(ValueError, match='different sizes'):
        grip_view.grip_shift(np.zeros((3, 4)), np.zeros((4, 3)))
    with pytest.raises(ValueError, match='step'):
        grip_view.part_depth(depth, camera(0.10), grip_view.GripViewParameters(step=0))
