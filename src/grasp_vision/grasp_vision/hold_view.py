"""The hand camera's view of a held part: how far it hangs below a firm grip. No rclpy.

The wrist cannot tell a part held firmly from one that turned in the fingers during the
lift and now hangs at rest: once gravity's torque about the grasp line has fallen to what
the fingers' friction resists, the hold torque is small and steady, and the part's weight
is the same. The hand camera, looking down past the fingers during the hold, sees it: a
part held firmly is lifted rigidly, so its lowest point is where the table was, the lift
(the tool's height in the hold minus its height at the grasp) above the table; a part
that turned hangs lower (Kamon's measure of a grade, :mod:`side_view`, from the hand).

From the hold's depth image every pixel higher than ``min_height_above_table`` above the
table is the held part; its lowest point (a robust ``low_percentile``) is the measure. The
camera sees the side of the grasp line it is mounted on: a part that turns down on the
other side (and up on this one) is not seen to hang.
"""

import dataclasses

import numpy as np

from grasp_vision.side_view import robust_lowest


@dataclasses.dataclass
class HoldViewParameters:
    table_height: float = 0.0  # m, in the table frame
    min_height_above_table: float = 0.03  # m: lower pixels are the table and what lies on it
    low_percentile: float = 0.5  # of the part's heights: its lowest point, robust to a stray pixel
    min_pixels: int = 30  # fewer part pixels: nothing is held in view


def held_part_min_height(depth, camera, params=None):
    """``(visible, min_height)``: the lowest point (m, table frame) of what is higher than
    ``min_height_above_table`` above the table in a depth image (m along the optical axis)
    from ``camera`` (:class:`camera_model.PinholeCamera` at the image's pose); ``visible``
    is false (and ``min_height`` 0) when fewer than ``min_pixels`` pixels are."""
    p = params or HoldViewParameters()
    depth, valid, heights = camera.valid_heights(depth)
    part = valid & (heights > p.table_height + p.min_height_above_table)
    lowest = robust_lowest(heights, part, p.low_percentile, p.min_pixels)
    if lowest is None:
        return False, 0.0
    return True, lowest


def hang(min_height, lift):
    """How far (m) the held part hangs below a firm grip, which keeps its lowest point
    ``lift`` above the table (the tool's rise from the grasp to the hold); never negative."""
    if not (np.isfinite(min_height) and np.isfinite(lift)):
        raise ValueError('hang needs finite heights')
    return max(0.0, float(lift) - float(min_height))
