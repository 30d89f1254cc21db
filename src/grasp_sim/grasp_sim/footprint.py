"""Ground truth of a catalog object's top-view silhouette, for tests and evaluation only
(never the learning loop).

Rasterizes the primitives' footprints (boxes turned about z, upright cylinders) at
0.1 mm in the object frame, fills holes, and places the result at the object's pose.
"""

import math

import numpy as np
from scipy import ndimage

RESOLUTION = 0.0001


def footprint(obj, resolution=RESOLUTION):
    """Filled footprint of a CatalogObject: (mask, xs, ys) in the object frame."""
    extents = []
    for p in obj.primitives:
        reach = math.hypot(p.size[0], p.size[1]) / 2 if p.kind == 'box' else p.size[0]
        extents.append((p.xyz[0] - reach, p.xyz[0] + reach, p.xyz[1] - reach, p.xyz[1] + reach))
    e = np.array(extents)
    xs = np.arange(e[:, 0].min() - 0.001, e[:, 1].max() + 0.001, resolution)
    ys = np.arange(e[:, 2].min() - 0.001, e[:, 3].max() + 0.001, resolution)
    gx, gy = np.meshgrid(xs, ys)
    mask = np.zeros(gx.shape, bool)
    for p in obj.primitives:
        dx, dy = gx - p.xyz[0], gy - p.xyz[1]
        if p.kind == 'box':
            local_x = p.rotation[0, 0] * dx + p.rotation[1, 0] * dy
            local_y = p.rotation[0, 1] * dx + p.rotation[1, 1] * dy
            mask |= (np.abs(local_x) <= p.size[0] / 2) & (np.abs(local_y) <= p.size[1] / 2)
        else:
            mask |= dx**2 + dy**2 <= p.size[0] ** 2
    return ndimage.binary_fill_holes(mask), xs, ys


class TrueSilhouette:
    """Centre of area, least-inertia axis and chord lengths of the true footprint at a pose."""

    def __init__(self, obj, x, y, yaw):
        mask, xs, ys = footprint(obj)
        rows, cols = np.nonzero(mask)
        local = np.column_stack([xs[cols], ys[rows]])
        c, s = math.cos(yaw), math.sin(yaw)
        self.rotation = np.array([[c, -s], [s, c]])
        self.offset = np.array([x, y])
        self._mask, self._xs, self._ys = mask, xs, ys
        world = local @ self.rotation.T + self.offset
        self.centroid = world.mean(axis=0)
        centred = world - self.centroid
        mu20, mu02 = np.mean(centred[:, 0] ** 2), np.mean(centred[:, 1] ** 2)
        mu11 = np.mean(centred[:, 0] * centred[:, 1])
        self.axis_angle = 0.5 * math.atan2(2 * mu11, mu20 - mu02)
        self.area = len(world) * RESOLUTION**2

    def contains(self, points):
        local = (np.asarray(points) - self.offset) @ self.rotation
        col = np.round((local[:, 0] - self._xs[0]) / RESOLUTION).astype(int)
        row = np.round((local[:, 1] - self._ys[0]) / RESOLUTION).astype(int)
        ok = (col >= 0) & (col < len(self._xs)) & (row >= 0) & (row < len(self._ys))
        inside = np.zeros(len(points), bool)
        inside[ok] = self._mask[row[ok], col[ok]]
        return inside

    def chord(self, centre, yaw, reach=0.1):
        """Length between the outermost footprint points on a line (the grasp line's L)."""
        t = np.arange(-reach, reach, RESOLUTION / 2)
        points = np.asarray(centre) + np.outer(t, [math.cos(yaw), math.sin(yaw)])
        inside = self.contains(points)
        if not inside.any():
            return 0.0
        return float(t[inside].max() - t[inside].min())
