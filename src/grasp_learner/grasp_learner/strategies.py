"""The supervisor's one-trial grasp strategies on a hand-camera observation. No rclpy.

- ``kamon``: Kamon, Flash & Edelman's scheme (grasp_learner.kamon) on the silhouette;
- ``heuristic``: their S3 search alone (no estimator, no learning);
- ``centroid``: close across the centre of area, perpendicular to the least-inertia
  axis (what a user would try first).

``zhang`` (the two learners, Algorithm 1) is supervisor_core.learn_grasp; ``hybrid`` is
Algorithm 1 started from Kamon's proposal (``kamon`` here), tried as it is first.
"""

import dataclasses
import math

import numpy as np

from grasp_learner import kamon
from grasp_learner.supervisor_core import ObjectGrasp, to_object_frame
from grasp_vision import contour_search

STRATEGIES = ('zhang', 'hybrid', 'kamon', 'heuristic', 'centroid')
SUCCESS_GRADE = 80.0


class ImageSearch:
    """Kamon's search on one observed silhouette: ``contour`` (n, 2) in the table frame,
    the centre of area (the centre of mass as vision assumes it), the least-inertia
    axis (rad) and the extent along it (m)."""

    def __init__(self, contour, centre, axis, major_length, max_opening):
        self.contour = contour_search.Contour(contour)
        self.com, self.axis, self.length = (
            np.asarray(centre, float),
            float(axis),
            float(major_length),
        )
        if not (math.isfinite(self.axis) and self.length > 0 and np.all(np.isfinite(self.com))):
            raise ValueError(
                'the observation needs a finite centre and axis and a positive axis length'
            )
        self.max_opening = max_opening

    def locate(self, f1, f2, direction):
        points = contour_search.locate_s3(
            self.contour, self.com, self.axis, self.length, f1, f2, direction
        )
        if points is None or np.linalg.norm(points.p2 - points.p1) > 0.9 * self.max_opening:
            return None  # the fingers would not span it
        return points

    def quality(self, points):
        return contour_search.quality(points, self.com, self.length)

    def grasp(self, points):
        """A candidate as a grasp in the object's frame: closing along P1 P2 at its middle."""
        middle = (points.p1 + points.p2) / 2
        line = points.p2 - points.p1
        u, v = to_object_frame(self.com, self.axis, middle)
        return ObjectGrasp(u, v, math.atan2(line[1], line[0]) - self.axis)


def scheme_for(strategy, stored=None, params=None, rng=None):
    """The Kamon scheme a strategy runs: the stored knowledge base (a dict) for ``kamon``,
    an empty one with no estimator for ``heuristic``."""
    if strategy not in ('kamon', 'heuristic'):
        raise ValueError(f"strategy '{strategy}' runs no Kamon scheme")
    base = params or kamon.SchemeParameters()
    if strategy == 'heuristic':
        base = dataclasses.replace(base, estimator='none')
        stored = None
    knowledge = (
        kamon.KnowledgeBase.from_dict(stored, base) if stored else kamon.KnowledgeBase(base)
    )
    return kamon.Scheme(knowledge, base, rng)


def choose_grasp(strategy, search, scheme=None):
    """``(grasp, candidate)`` of a one-trial strategy; ``(None, None)`` when the scheme
    finds nothing to try (not graspable). ``candidate`` is None for ``centroid``."""
    if strategy == 'centroid':
        return ObjectGrasp(), None
    if strategy not in ('kamon', 'heuristic'):
        raise ValueError(f"unknown one-trial strategy '{strategy}' (kamon, heuristic, centroid)")
    candidate = scheme.choose(search.locate, search.quality)
    if candidate is None:
        return None, None
    return search.grasp(candidate.points), candidate
