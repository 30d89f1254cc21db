"""Kamon, Flash & Edelman's search for grasping points on a silhouette contour. No rclpy.

Strategy S3 (their Fig. 3): from the centre of mass walk ``f1`` along the main axis (in
units of the main-axis length, so that the same parameters apply to any object), then
perpendicular to the axis (to the left of the axis direction) until the boundary: P1.
From P1 go at the angle ``f2`` from the internal normal -- positive towards the centre
of mass -- until the boundary: P2. ``(f1, f2)`` and the axis direction are the location
parameters of a grasp configuration. Strategy S0: two random boundary points.

The quality parameters ``(a1, a2, d)``: the angles (rad, in [0, pi]) between the grasping
line and the internal normals at P1 and P2 (0: along the normal, the ideal), and the
distance of the centre of mass from the grasping line divided by the main-axis length.

A point whose boundary bends by more than ``max_bend`` within ``flank`` on either side has
no defined orientation: a configuration touching it is invalid (the paper's low-curvature
condition).
"""

import dataclasses
import math

import numpy as np

MAX_BEND = math.radians(30)  # rad; see the module docstring


def inside(polygon, points):
    """Which of ``points`` (N x 2) lie inside the closed ``polygon`` (M x 2), by the
    even-odd rule: a boolean array of N."""
    x, y = points[:, :1], points[:, 1:]
    a, b = polygon[None], np.roll(polygon, -1, axis=0)[None]
    crossing = (a[..., 1] > y) != (b[..., 1] > y)
    with np.errstate(divide='ignore', invalid='ignore'):
        xs = a[..., 0] + (y - a[..., 1]) * (b[..., 0] - a[..., 0]) / (b[..., 1] - a[..., 1])
    return np.count_nonzero(crossing & (xs > x), axis=1) % 2 == 1


@dataclasses.dataclass
class GraspPoints:
    p1: np.ndarray
    p2: np.ndarray
    n1: np.ndarray  # internal unit normals
    n2: np.ndarray


@dataclasses.dataclass
class Quality:
    a1: float
    a2: float
    d: float

    def vector(self):
        return np.array([self.a1, self.a2, self.d])


class Contour:
    """A closed polygon (n, 2), last vertex != first, with arc-length lookup."""

    def __init__(self, points, flank=0.004, max_bend=MAX_BEND):
        points = np.asarray(points, dtype=float)
        if (
            points.ndim != 2
            or points.shape[1] != 2
            or len(points) < 3
            or not np.all(np.isfinite(points))
        ):
            raise ValueError('a contour needs at least 3 finite (x, y) vertices')
        self.points = points
        self.edges = np.roll(points, -1, axis=0) - points
        self.lengths = np.linalg.norm(self.edges, axis=1)
        self.cumulative = np.concatenate([[0.0], np.cumsum(self.lengths)])
        self.perimeter = float(self.cumulative[-1])
        if self.perimeter <= 0:
            raise ValueError('a contour needs a positive perimeter')
        x, y = points[:, 0], points[:, 1]
        self.orientation = (
            1.0 if float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)) > 0 else -1.0
        )
        self.flank, self.max_bend = flank, max_bend

    def point_at(self, arc):
        arc = arc % self.perimeter
        k = int(
            np.clip(
                np.searchsorted(self.cumulative, arc, side='right') - 1, 0, len(self.points) - 1
            )
        )
        s = 0.0 if self.lengths[k] == 0 else (arc - self.cumulative[k]) / self.lengths[k]
        return self.points[k] + s * self.edges[k]

    def contains(self, point):
        """Even-odd rule."""
        return bool(inside(self.points, np.asarray(point, float)[None])[0])

    def ray(self, origin, direction, t_min=1e-9):
        """``(point, arc)`` of the first boundary crossing along the ray beyond ``t_min``,
        or None."""
        origin, direction = np.asarray(origin, float), np.asarray(direction, float)
        a, e = self.points, self.edges
        cross = e[:, 0] * direction[1] - e[:, 1] * direction[0]
        w = a - origin
        with np.errstate(divide='ignore', invalid='ignore'):
            t = (w[:, 0] * e[:, 1] - w[:, 1] * e[:, 0]) / (-cross)  # along the ray
            s = (w[:, 0] * direction[1] - w[:, 1] * direction[0]) / (-cross)  # along the edge
        ok = (np.abs(cross) > 1e-15) & (s >= 0) & (s < 1) & (t > t_min)
        if not np.any(ok):
            return None
        k = int(np.argmin(np.where(ok, t, np.inf)))
        return origin + t[k] * direction, float(self.cumulative[k] + s[k] * self.lengths[k])

    def internal_normal(self, arc):
        """The internal unit normal at ``arc`` from the chord over +-flank, or None where
        the boundary bends by more than max_bend (no defined orientation)."""
        here = self.point_at(arc)
        before, after = self.point_at(arc - self.flank), self.point_at(arc + self.flank)
        u, v = here - before, after - here
        if np.linalg.norm(u) == 0 or np.linalg.norm(v) == 0:
            return None
        bend = math.atan2(u[0] * v[1] - u[1] * v[0], float(u @ v))
        if abs(bend) > self.max_bend:
            return None
        tangent = (after - before) / np.linalg.norm(after - before)
        # counter-clockwise polygon: the interior is to the left of the tangent
        return self.orientation * np.array([-tangent[1], tangent[0]])


def _angle(u, v):
    nu, nv = np.linalg.norm(u), np.linalg.norm(v)
    return math.acos(float(np.clip(u @ v / (nu * nv), -1.0, 1.0)))


def locate_s3(contour, com, axis_angle, axis_length, f1, f2, direction=1):
    """Grasping points of location parameters ``(f1, f2)`` with the main axis taken in
    ``direction`` (+1 or -1), or None when the search leaves the object or meets a
    boundary without a defined orientation."""
    com = np.asarray(com, float)
    u = direction * np.array([math.cos(axis_angle), math.sin(axis_angle)])
    start = com + f1 * axis_length * u
    if not contour.contains(start):
        return None
    hit = contour.ray(start, np.array([-u[1], u[0]]))
    if hit is None:
        return None
    p1, arc1 = hit
    n1 = contour.internal_normal(arc1)
    if n1 is None:
        return None
    # f2 > 0 turns the search towards the centre of mass's side of the normal
    side = 1.0 if (n1[0] * (com - p1)[1] - n1[1] * (com - p1)[0]) >= 0 else -1.0
    c, s = math.cos(side * f2), math.sin(side * f2)
    d2 = np.array([c * n1[0] - s * n1[1], s * n1[0] + c * n1[1]])
    hit = contour.ray(p1, d2, t_min=1e-7)  # past P1 itself
    if hit is None:
        return None
    p2, arc2 = hit
    n2 = contour.internal_normal(arc2)
    if n2 is None or np.linalg.norm(p2 - p1) < 1e-6:
        return None
    return GraspPoints(p1, p2, n1, n2)


def locate_s0(contour, rng):
    """Two random boundary points (uniform in arc length), or None where either has no
    defined orientation."""
    arcs = rng.uniform(0.0, contour.perimeter, 2)
    p1, p2 = contour.point_at(arcs[0]), contour.point_at(arcs[1])
    n1, n2 = contour.internal_normal(arcs[0]), contour.internal_normal(arcs[1])
    if n1 is None or n2 is None or np.linalg.norm(p2 - p1) < 1e-6:
        return None
    return GraspPoints(p1, p2, n1, n2)


def quality(points, com, axis_length):
    """Kamon's quality parameters of a pair of grasping points."""
    line = points.p2 - points.p1
    a1, a2 = _angle(line, points.n1), _angle(-line, points.n2)
    normal = np.array([-line[1], line[0]]) / np.linalg.norm(line)
    d = abs(float((np.asarray(com, float) - points.p1) @ normal)) / axis_length
    return Quality(a1, a2, d)
