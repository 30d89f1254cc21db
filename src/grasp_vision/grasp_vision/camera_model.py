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
    position: np.ndarray  # optical centre in the table frame, m
    rotation: np.ndarray  # optical frame axes (columns) in the table frame

    @classmethod
    def from_k(cls, k, width, height, position, rotation):
        k = np.asarray(k, dtype=float).reshape(3, 3)
        return cls(
            k[0, 0],
            k[1, 1],
            k[0, 2],
            k[1, 2],
            int(width),
            int(height),
            np.asarray(position, dtype=float),
            np.asarray(rotation, dtype=float),
        )

    def valid(self):
        return (
            self.fx > 0
            and self.fy > 0
            and self.width > 0
            and self.height > 0
            and np.all(np.isfinite(self.position))
            and np.all(np.isfinite(self.rotation))
        )

    def rays(self, u, v):
        """Unit-depth ray directions (optical z = 1) of pixels, in the table frame."""
        local = np.stack(
            [
                (np.asarray(u, dtype=float) - self.cx) / self.fx,
                (np.asarray(v, dtype=float) - self.cy) / self.fy,
                np.ones(np.broadcast(u, v).shape),
            ],
            axis=-1,
        )
        return local @ self.rotation.T

    def to_plane(self, u, v, z):
        """Where the rays of pixels (u, v) meet the horizontal plane at height z."""
        rays = self.rays(u, v)
        scale = (z - self.position[2]) / rays[..., 2]
        return self.position + rays * scale[..., None]

    def points_from_depth(self, depth):
        """3D points (table frame) of every pixel of a depth image (m along optical z)."""
        v, u = np.mgrid[0 : self.height, 0 : self.width]
        return self.position + self.rays(u, v) * depth[..., None]

    def valid_heights(self, depth):
        """``(depth, valid, heights)`` of a depth image from this camera (m along optical z):
        the image as float32, where it is usable (finite and positive), and the table-frame
        height of every pixel (those not valid as if at depth 0). ValueError on an image
        of another size than the camera's."""
        depth = np.asarray(depth, dtype=np.float32)
        if depth.shape != (self.height, self.width):
            raise ValueError(
                f'depth image {depth.shape} does not match the camera '
                f'({self.height}, {self.width})'
            )
        valid = np.isfinite(depth) & (depth > 0)
        return depth, valid, self.heights_from_depth(np.where(valid, depth, 0.0))

    def heights_from_depth(self, depth):
        """The table-frame height z of every pixel of a depth image (m along optical z):
        the z of :meth:`points_from_depth`, without building the 3D points."""
        u = (np.arange(self.width) - self.cx) / self.fx
        v = (np.arange(self.height) - self.cy) / self.fy
        r = self.rotation[2]  # the table z of the optical axes
        # in place: one image-sized array instead of four, the same operations in the same
        # order (the same values to the bit)
        height = r[0] * u[None, :] + r[1] * v[:, None]
        height += r[2]
        height *= depth
        height += self.position[2]
        return height

    def plane_homography(self, x0, y0, step, z):
        """The 3x3 homography from a metric grid on the plane at height ``z`` (column j,
        row i: the table point ``(x0 + j step, y0 + i step, z)``) to pixel coordinates:
        ``H @ (j, i, 1)`` is ``(u, v, 1)`` up to scale, as :meth:`project` gives them.
        OpenCV's ``warpPerspective`` with ``WARP_INVERSE_MAP`` samples an image on such a
        grid in one pass."""
        k = np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])
        grid = np.array(
            [
                [step, 0.0, x0 - self.position[0]],
                [0.0, step, y0 - self.position[1]],
                [0.0, 0.0, z - self.position[2]],
            ]
        )
        return k @ self.rotation.T @ grid

    def project(self, points):
        """Pixel coordinates (u, v) of table-frame points."""
        local = (np.asarray(points, dtype=float) - self.position) @ self.rotation
        return (
            self.cx + self.fx * local[..., 0] / local[..., 2],
            self.cy + self.fy * local[..., 1] / local[..., 2],
        )
