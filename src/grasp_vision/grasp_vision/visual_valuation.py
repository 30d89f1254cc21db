"""Visual self-valuation of a grip (Zhang & Roessler): how much the grip moved the object.

Theta_diff: angle between the least-inertia axes before and after (axes, so modulo pi);
D_diff: displacement of the centre of area. No rclpy.
"""

import math

import numpy as np


def theta_diff(axis_before, axis_after):
    """Absolute change of an axis angle (rad), in [0, pi/2]."""
    delta = math.fmod(axis_after - axis_before, math.pi)
    if delta < 0:
        delta += math.pi
    return min(delta, math.pi - delta)


def d_diff(centre_before, centre_after):
    """Displacement of the centre of area (m)."""
    return float(
        np.linalg.norm(np.asarray(centre_after, float) - np.asarray(centre_before, float))
    )
