"""The side camera's view of a held object: how far it hangs below the fingers. No rclpy.

Kamon, Flash & Edelman grade a grasp by the held object's minimal height against that
of a firm grip: an object that slipped or swung in the fingers hangs lower. From the
fixed side camera's depth image, every point within ``radius`` of the tool's vertical
axis and above the table by ``min_height_above_table`` belongs to the gripper or to what
it holds; the lowest of them, relative to the tool frame's height, is the measure (the
fingers themselves reach ``finger_reach`` below the tool frame).
"""

import dataclasses

import numpy as np


@dataclasses.dataclass
class SideViewParameters:
    radius: float = 0.20  # m around the tool's vertical axis
    table_height: float = 0.0  # m
    min_height_above_table: float = 0.03  # m: lower points are the table and what lies on it
    finger_reach: float = 0.012  # m: the fingertips end this far below the tool frame


def held_object_min_height(depth, camera, tool_position, params=None):
    """``(visible, min_height)``: lowest point near the tool minus the tool's height (m);
    ``visible`` is false when nothing hangs below the fingertips."""
    p = params or SideViewParameters()
    depth = np.asarray(depth, dtype=np.float32)
    valid = np.isfinite(depth) & (depth > 0)
    points = camera.points_from_depth(np.where(valid, depth, 0.0))[valid]
    tool = np.asarray(tool_position, dtype=float)
    near = np.hypot(points[:, 0] - tool[0], points[:, 1] - tool[1]) < p.radius
    above = points[:, 2] > p.table_height + p.min_height_above_table
    lowest = robust_lowest(points[:, 2], near & above)
    if lowest is None:
        return False, 0.0
    lowest -= tool[2]
    return bool(lowest < -p.finger_reach), lowest


def robust_lowest(heights, keep, percentile=0.5, min_pixels=1):
    """The lowest of `heights` (m) where `keep` holds, as their `percentile` (robust to a
    stray pixel); None when fewer than `min_pixels` are kept. The side view and the hold
    view both measure a held part by it."""
    kept = heights[keep]
    if kept.size < max(1, min_pixels):
        return None
    return float(np.percentile(kept, percentile))


@dataclasses.dataclass
class GradeParameters:
    tolerance: float = 0.003  # m: a firm grip hangs within this of its reference
    zero_drop: float = 0.030  # m: hanging this much lower than a firm grip grades 0


def side_view_grade(min_height, grasp_height, held, finger_reach=0.012, params=None):
    """Kamon's grade (0..100) of a held object from its minimal height in the side view.

    A firm grip lifts the object rigidly: its lowest point stays where the table was,
    ``grasp_height`` below the tool frame (or the fingertips, when they reach lower). An
    object that slipped or swung hangs lower: the grade falls linearly from 100 at
    ``tolerance`` below that reference to 0 at ``zero_drop``. ``held`` comes from the wrist
    wrench (the load stepped up and stayed): a thin object held flat does not reach below
    the fingertips, so the side view alone cannot tell it from empty fingers; an object not
    held grades 0."""
    p = params or GradeParameters()
    if not held:
        return 0.0
    values = (min_height, grasp_height, finger_reach, p.tolerance, p.zero_drop)
    if not all(np.isfinite(v) for v in values) or not 0 <= p.tolerance < p.zero_drop:
        raise ValueError('side_view_grade needs finite heights and 0 <= tolerance < zero_drop')
    firm = -max(grasp_height, finger_reach)
    drop = firm - min_height
    return float(
        100.0 * np.clip(1.0 - (drop - p.tolerance) / (p.zero_drop - p.tolerance), 0.0, 1.0)
    )
