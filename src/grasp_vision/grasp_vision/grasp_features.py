"""Features of a grasp line on a silhouette contour, for both papers. No rclpy.

The grasp line passes through ``centre`` along the closing direction ``yaw``. The
fingers start at +-max_opening/2 and close towards the centre; the contacts P1, P2 are
the outermost crossings of the line with the contour.

- Zhang & Roessler: L = |P1 P2|; Theta1, Theta2 (at P1) and Theta3, Theta4 (at P2): the
  angles between the grasp line and the contour segments flanking the contact, i.e. the
  chords from the contact to the contour points ``flank`` metres before and after it
  along the contour, measured counter-clockwise from the line, modulo pi, in [0, pi)
  (pi/2: the contour runs perpendicular to the line). Directed, so that a line turned by
  +phi and by -phi from the normal are different states (pi/2 - phi and pi/2 + phi): the
  orientation learner has to know which way to turn back. D: distance of
  the grasp-line centre (midpoint of P1 P2) from the centre of area.
- Kamon, Flash & Edelman: a1, a2: angles between the grasp line and the contour normals
  at P1, P2 (0: the line is along the normal, the ideal); d: distance from the centre of
  mass (the centre of area: vision assumes uniform density) to the grasp line, divided
  by the main-axis length.

And whether the open fingers come down clear of the part (``fingers_clear``): each
fingertip's footprint on the table, a rectangle just outside +-opening/2 on the line
(:class:`FingerFootprint`), must not overlap the silhouette; a finger that lands on the
part stops the descent (or tilts the part) and the trial holds nothing.
"""

import dataclasses
import math

import numpy as np

from grasp_vision.contour_search import Contour, inside


@dataclasses.dataclass(frozen=True)
class FingerFootprint:
    """An open fingertip's outline on the table plane, relative to the grasp line: from
    ``opening/2 - inset`` to ``opening/2 - inset + depth`` along the line (each side) and
    ``half_width`` across it. The defaults are the simulated Franka Hand's fingertip (the
    lowest 18 mm of its collision mesh: 17.5 mm wide, 14.3 mm deep; fully open, 77.8 mm
    between the fingers' collision shapes, i.e. inner faces 1.1 mm inside opening/2), with
    2 mm across the line and 3 mm outwards for the silhouette's error; none inwards: the
    train split's grips 15 deg off ledge_3's axis, its ends 0.4 mm inside the open fingers,
    held, and a margin there would veto them (docs/results/finger_veto)."""

    inset: float = 0.001  # m
    depth: float = 0.0173  # m
    half_width: float = 0.011  # m


@dataclasses.dataclass
class Features:
    length: float = 0.0
    theta: tuple = (0.0, 0.0, 0.0, 0.0)
    distance: float = 0.0
    a1: float = 0.0
    a2: float = 0.0
    d: float = 0.0
    fingers_cover: bool = False
    fingers_clear: bool = True
    contact1: tuple = (0.0, 0.0)
    contact2: tuple = (0.0, 0.0)


def _crossings(contour, centre, direction):
    """(t along the line, edge index, edge parameter) of every crossing of the line."""
    normal = np.array([-direction[1], direction[0]])
    a = contour
    b = np.roll(contour, -1, axis=0)
    sa, sb = (a - centre) @ normal, (b - centre) @ normal
    result = []
    for k in np.nonzero((sa <= 0) != (sb <= 0))[0]:
        s = sa[k] / (sa[k] - sb[k])
        point = a[k] + s * (b[k] - a[k])
        result.append((float((point - centre) @ direction), int(k), float(s)))
    return result


def _acute(u, v):
    """Acute angle between two lines with directions u and v, in [0, pi/2]."""
    nu, nv = np.linalg.norm(u), np.linalg.norm(v)
    if nu == 0 or nv == 0:
        return 0.0
    return math.acos(min(1.0, abs(float(u @ v)) / (nu * nv)))


def _directed(u, v):
    """Angle from line direction u to direction v, counter-clockwise, modulo pi, in [0, pi)."""
    if np.linalg.norm(u) == 0 or np.linalg.norm(v) == 0:
        return 0.0
    angle = math.atan2(v[1], v[0]) - math.atan2(u[1], u[0])
    return angle % math.pi


def fingers_clear(contour, centre, yaw, opening, finger=FingerFootprint()):
    """Whether both open fingers' footprints (:class:`FingerFootprint`) around the grasp
    line through ``centre`` at ``yaw`` miss the closed polygon ``contour``: no contour
    vertex inside a footprint, and no point of a 5 x 5 grid over it inside the polygon."""
    contour = np.asarray(contour, dtype=float)
    centre = np.asarray(centre, dtype=float)
    direction = np.array([math.cos(yaw), math.sin(yaw)])
    normal = np.array([-direction[1], direction[0]])
    along, across = (contour - centre) @ direction, (contour - centre) @ normal
    near, far = opening / 2 - finger.inset, opening / 2 - finger.inset + finger.depth
    grid_t, grid_s = np.meshgrid(
        np.linspace(near, far, 5), np.linspace(-finger.half_width, finger.half_width, 5)
    )
    for side in (1.0, -1.0):
        t = side * along
        if np.any((t > near) & (t < far) & (np.abs(across) < finger.half_width)):
            return False
        grid = (
            centre + np.outer(side * grid_t.ravel(), direction) + np.outer(grid_s.ravel(), normal)
        )
        if np.any(inside(contour, grid)):
            return False
    return True


def compute(
    contour,
    centroid,
    major_length,
    centre,
    yaw,
    max_opening,
    flank=0.005,
    finger=FingerFootprint(),
):
    """Features of the grasp line through ``centre`` at ``yaw`` on a closed polygon, the
    fingers open to ``max_opening``."""
    contour = np.asarray(contour, dtype=float)
    centre = np.asarray(centre, dtype=float)
    centroid = np.asarray(centroid, dtype=float)
    if len(contour) < 3 or not np.all(np.isfinite(contour)):
        raise ValueError('contour needs at least 3 finite vertices')
    if not (math.isfinite(yaw) and np.all(np.isfinite(centre)) and max_opening > 0):
        raise ValueError('grasp needs a finite centre and yaw and a positive opening')
    if not (np.all(np.isfinite(centroid)) and math.isfinite(major_length) and major_length > 0):
        raise ValueError('the object needs a finite centre of area and a positive length')
    direction = np.array([math.cos(yaw), math.sin(yaw)])
    normal_to_line = np.array([-direction[1], direction[0]])
    crossings = _crossings(contour, centre, direction)
    features = Features()
    features.d = abs(float((centroid - centre) @ normal_to_line)) / max(major_length, 1e-9)
    features.fingers_clear = fingers_clear(contour, centre, yaw, max_opening, finger)
    if not crossings:
        return features  # the line misses the object
    t_max = max(crossings, key=lambda c: c[0])
    t_min = min(crossings, key=lambda c: c[0])
    features.fingers_cover = t_max[0] <= max_opening / 2 and t_min[0] >= -max_opening / 2
    p1, p2 = centre + t_max[0] * direction, centre + t_min[0] * direction
    features.contact1, features.contact2 = tuple(p1), tuple(p2)
    features.length = float(t_max[0] - t_min[0])
    features.distance = float(np.linalg.norm((p1 + p2) / 2 - centroid))
    boundary = Contour(contour)
    thetas, normal_angles = [], []
    for _, k, s in (t_max, t_min):
        arc = boundary.cumulative[k] + s * boundary.lengths[k]
        contact = boundary.point_at(arc)
        before, after = boundary.point_at(arc - flank), boundary.point_at(arc + flank)
        thetas += [_directed(direction, before - contact), _directed(direction, after - contact)]
        tangent = after - before
        normal_angles.append(_acute(direction, np.array([-tangent[1], tangent[0]])))
    features.theta = tuple(thetas)
    features.a1, features.a2 = normal_angles
    return features
