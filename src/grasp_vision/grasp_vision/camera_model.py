"""A pinhole camera with its pose in the table frame. No rclpy.

The optical frame follows ROS: z along the view, x right, y down in the image.
"""

import dataclasses

import numpy as np


@dataclasses.dataclass
class PinholeCamera:
    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int
    position: np.ndarray          # optical centre in the table frame, m
    rotation: np.ndarray          # optical frame axes (columns) in the table frame

    @classmethod
    def from_k(cls, k, width, height, position, rotation):
        k = np.asarray(k, dtype=float).reshape(3, 3)
        return cls(k[0, 0], k[1, 1], k[0, 2], k[1, 2], int(width), int(height),
                   np.asarray(position, dtype=float), np.asarray(rotation, dtype=float))

    def valid(self):
        return (self.fx > 0 and self.fy > 0 and self.width > 0 and self.height > 0
                and np.all(np.isfinite(self.position)) and np.all(np.isfinite(self.rotation)))

    def rays(self, u, v):
        """Unit-depth ray directions (optical z = 1) of pixels, in the table frame."""
        local = np.stack([(np.asarray(u, dtype=float) - self.cx) / self.fx,
                          (np.asarray(v, dtype=float) - self.cy) / self.fy,
                          np.ones(np.broadcast(u, v).shape)], axis=-1)
        return local @ self.rotation.T

    def to_plane(self, u, v, z):
        """Where the rays of pixels (u, v) meet the horizontal plane at height z."""
        rays = self.rays(u, v)
        scale = (z - self.position[2]) / rays[..., 2]
        return self.position + rays * scale[..., None]

    def points_from_depth(self, depth):
        """3D points (table frame) of every pixel of a depth image (m along optical z)."""
        v, u = np.mgrid[0:self.height, 0:self.width]
        return self.position + self.rays(u, v) * depth[..., None]

    def project(self, points):
        """Pixel coordinates (u, v) of table-frame points."""
        local = (np.asarray(points, dtype=float) - self.position) @ self.rotation
        return (self.cx + self.fx * local[..., 0] / local[..., 2],
                self.cy + self.fy * local[..., 1] / local[..., 2])
