"""The hand camera's view of the grip: did the part move in the fingers during the lift?
No rclpy.

The hand camera is fixed to the hand. A part held rigidly therefore looks the same to it
with the fingers just closed on the table and in the hold: the same pixels at the same
depth along the optical axis. A part that turns about the grasp line while it is lifted,
or slides, changes depth on both sides of the line, so the camera sees it whichever way
it turns. :mod:`hold_view`'s lowest point only sees a part that turns down on the
camera's side, and neither it nor the wrist sees a rounded part that rolls about the
line (docs/results/random_urdfs).

``part_depth`` keeps, on a grid of every ``step``-th pixel, the depth of what is higher
than ``min_height`` above the table (the part and the fingers; the fingers do not move
between the two images), NaN elsewhere. ``grip_shift`` compares two such grids: the
``percentile`` of the depth change over the pixels that are part in both. A part that
left more than ``max_lost`` of the pixels it covered has moved without doubt (inf).
"""

import dataclasses

import numpy as np


@dataclasses.dataclass
class GripViewParameters:
    table_height: float = 0.0  # m, in the table frame
    min_height: float = 0.003  # m above the table: lower pixels are the table
    step: int = 4  # px: the grid keeps every step-th pixel of each row and column
    percentile: float = 90.0  # of the depth changes: the grip's shift
    min_pixels: int = 30  # grid pixels of the part in both images, or no comparison
    max_lost: float = 0.5  # share of the closed view's part pixels gone in the hold: moved


def part_depth(depth, camera, params=None):
    """The grid (float32, rows by columns) of a depth image (m along the optical axis)
    from ``camera`` (:class:`camera_model.PinholeCamera` at the image's pose): the depth of
    every ``step``-th pixel higher than ``min_height`` above the table, NaN elsewhere."""
    p = params or GripViewParameters()
    if p.step < 1:
        raise ValueError(f'grid step must be at least 1, not {p.step}')
    depth, valid, heights = camera.valid_heights(depth)
    part = valid & (heights > p.table_height + p.min_height)
    grid = np.where(part, depth, np.nan).astype(np.float32)
    return grid[:: p.step, :: p.step]


def grip_shift(closed, held, params=None):
    """How far (m) the part moved in the fingers between the grid ``closed`` (the
    fingers closed, the part still on the table) and ``held`` (in the hold), both from
    :func:`part_depth` of the same camera: the ``percentile`` of the depth change over the
    pixels that are part in both; inf when more than ``max_lost`` of the closed view's
    part pixels are no longer part; None when fewer than ``min_pixels`` can be compared."""
    p = params or GripViewParameters()
    closed, held = np.asarray(closed, dtype=np.float32), np.asarray(held, dtype=np.float32)
    if closed.shape != held.shape:
        raise ValueError(f'grip views of different sizes: {closed.shape} and {held.shape}')
    before, after = np.isfinite(closed), np.isfinite(held)
    both = before & after
    if before.sum() < p.min_pixels:
        return None
    if 1.0 - both.sum() / before.sum() > p.max_lost:
        return float('inf')
    if both.sum() < p.min_pixels:
        return None
    return float(np.percentile(np.abs(held[both] - closed[both]), p.percentile))
