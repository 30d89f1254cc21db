"""Kamon, Flash & Edelman's Appendix A: the grade of a grasp on the cross-section of a
generalized cone, and random generalized cones to grade. No rclpy.

This is the paper's *simulated* grader, used to reproduce its statistics of S0/S3, the
ranges filter, NN and RBF (experiments/kamon_reproduction.py). The cell's own trials are
graded from the side camera, never by this model.

A generalized cone here: a main axis along x from 0 to ``length`` and a radius profile
r(x) (a few random harmonics and a taper, closed smoothly at both ends); its image is the
cross-section through the axis, {|y| <= r(x)}, its body the solid of revolution
(circular cross-section), constant density. The grade of grasping points P1, P2:

- 0 when either angle between the grasping line and the internal normal exceeds the
  friction threshold (30 deg);
- else ``Diff = Resistance - Torque`` with Resistance = sum over both contacts of
  ``mu k F cos(a_i)`` (soft-finger torque from the normal force) and Torque = M g times
  the distance of the centre of mass from the grasping line (the gravity torque about the
  line with the main axis horizontal); grade 100 when ``Diff >= Best``, else
  ``100 exp(-(Best - Diff) / c)`` (NOTES.md's reconstruction; ``Best`` and ``c`` are
  parameters: the paper set c "experimentally").
"""

import dataclasses
import math

import numpy as np

from grasp_vision.contour_search import quality


@dataclasses.dataclass
class ModelParameters:
    friction_threshold: float = math.radians(30)
    friction: float = 0.577  # mu = tan(30 deg), the threshold's coefficient
    contact_size: float = 0.01  # m, k: the contact area's geometry
    force: float = 10.0  # N per finger
    density: float = 2700.0  # kg/m^3 (aluminium: the paper's metal cones)
    gravity: float = 9.81
    best: float = 0.06  # N m: the net torque that earns 100
    c: float = 0.02  # N m: the exponential's scale


@dataclasses.dataclass
class GeneralizedCone:
    x: np.ndarray  # m, samples along the axis
    r: np.ndarray  # m, radius at each

    @property
    def length(self):
        return float(self.x[-1] - self.x[0])

    def contour(self):
        """The cross-section's boundary, counter-clockwise (lower edge left to right,
        upper edge back; an end of radius 0 is one vertex)."""
        lower = np.column_stack([self.x, -self.r])
        upper = np.column_stack([self.x[::-1], self.r[::-1]])
        if self.r[-1] == 0:
            upper = upper[1:]
        if self.r[0] == 0:
            upper = upper[:-1]
        return np.vstack([lower, upper])

    def mass(self, density):
        return float(density * math.pi * _trapezoid(self.r**2, self.x))

    def center_of_mass(self):
        w = self.r**2
        return np.array([float(_trapezoid(self.x * w, self.x) / _trapezoid(w, self.x)), 0.0])


def _trapezoid(y, x):
    """The trapezoidal rule as numpy 2's ``trapezoid`` computes it (numpy 1.x, which a
    ROS install ships, has it only as ``trapz``)."""
    return (np.diff(x) * (y[1:] + y[:-1]) / 2.0).sum()


def random_cone(rng, samples=241):
    """A random generalized cone, 8-20 cm long, radii about 0.6-3 cm."""
    length = rng.uniform(0.08, 0.20)
    x = np.linspace(0.0, length, samples)
    t = x / length
    base = rng.uniform(0.010, 0.022)
    profile = 1.0 + rng.uniform(-0.6, 0.6) * (t - 0.5)
    for k in range(1, 4):
        profile += (
            rng.uniform(-0.25, 0.25) / k * np.sin(k * math.pi * t + rng.uniform(0, 2 * math.pi))
        )
    ends = np.sqrt(np.clip(1.0 - (2.0 * t - 1.0) ** 8, 0.0, 1.0))
    r = base * np.clip(profile, 0.3, None) * ends
    return GeneralizedCone(x, r)


def grade(points, cone, params=None):
    """Appendix A's grade (0..100) of grasping points on ``cone``."""
    p = params or ModelParameters()
    com = cone.center_of_mass()
    q = quality(points, com, cone.length)
    if q.a1 > p.friction_threshold or q.a2 > p.friction_threshold:
        return 0.0
    resistance = p.friction * p.contact_size * p.force * (math.cos(q.a1) + math.cos(q.a2))
    torque = cone.mass(p.density) * p.gravity * q.d * cone.length
    diff = resistance - torque
    if diff >= p.best:
        return 100.0
    return 100.0 * math.exp(-(p.best - diff) / p.c)
