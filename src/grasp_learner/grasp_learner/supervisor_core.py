"""Grasp geometry of the supervisor, in the object's own frame. No rclpy.

A grasp is kept relative to the object as the hand camera sees it: ``u`` along the
least-inertia axis and ``v`` across it from the centre of area, and the line's yaw
relative to the axis. The object moves a little with every trial; the grasp moves
with it.
"""

import dataclasses
import math

from grasp_learner.sarsa import wrap_rotation


@dataclasses.dataclass
class ObjectGrasp:
    u: float = 0.0                  # m along the axis from the centre of area
    v: float = 0.0                  # m across it
    yaw: float = math.pi / 2        # rad, grasp line relative to the axis

    def in_table(self, centre, axis):
        """``(x, y, yaw)`` in the table frame for the object at ``centre`` with ``axis``."""
        c, s = math.cos(axis), math.sin(axis)
        return (centre[0] + c * self.u - s * self.v, centre[1] + s * self.u + c * self.v,
                axis + self.yaw)

    def rotated(self, phi):
        """The orientation learner's action: rotate the line, wrapped into +-90 deg of the
        axis normal (a parallel gripper's line has a period of 180 deg)."""
        return ObjectGrasp(self.u, self.v, math.pi / 2 + wrap_rotation(self.yaw - math.pi / 2 + phi))

    def translated(self, dx, dy, limit):
        """The position learner's action: move the grasp point by (dx, dy) in the object's
        frame (dx along the least-inertia axis, dy across it), within +-limit."""
        return ObjectGrasp(max(-limit, min(limit, self.u + dx)), max(-limit, min(limit, self.v + dy)),
                           self.yaw)


def to_object_frame(centre, axis, point):
    """``(u, v)`` of a table point in the object's frame (inverse of in_table's offset)."""
    dx, dy = point[0] - centre[0], point[1] - centre[1]
    c, s = math.cos(axis), math.sin(axis)
    return c * dx + s * dy, -s * dx + c * dy
