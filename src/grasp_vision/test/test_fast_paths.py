"""The vision's fast paths (camera model, hole filling) equal their reference computations."""

import math

import numpy as np
from scipy.spatial.transform import Rotation

from grasp_vision.camera_model import PinholeCamera


def tilted_camera():
    # looking down, tilted and turned: every term of the rotation counts (synthetic.camera
    # looks straight down)
    rotation = Rotation.from_euler('xyz', [math.pi + 0.1, -0.15, 0.7]).as_matrix()
    return PinholeCamera(
        290.0, 291.0, 161.5, 118.0, 320, 240, np.array([0.5, -0.1, 0.42]), rotation
    )


def test_heights_from_depth_are_the_z_of_the_depth_points():
    camera = tilted_camera()
    depth = np.random.default_rng(3).uniform(0.2, 0.5, (240, 320))
    assert np.allclose(
        camera.heights_from_depth(depth), camera.points_from_depth(depth)[..., 2], atol=1e-12
    )


def test_the_plane_projector_projects_as_project_does_at_every_height():
    camera = tilted_camera()
    gx, gy = np.meshgrid(np.linspace(0.4, 0.6, 37), np.linspace(-0.2, 0.0, 29))
    at = camera.plane_projector(gx, gy)
    for z in (0.0, 0.013, 0.05):
        u, v = camera.project(np.stack([gx, gy, np.full_like(gx, z)], axis=-1))
        fu, fv = at(z)
        assert np.allclose(fu, u, atol=1e-9) and np.allclose(fv, v, atol=1e-9)


def test_fill_holes_fills_as_scipy_does():
    from scipy import ndimage

    from grasp_vision.silhouette import fill_holes

    rng = np.random.default_rng(5)
    for density in (0.3, 0.5, 0.7):
        mask = rng.random((60, 80)) < density
        assert np.array_equal(fill_holes(mask), ndimage.binary_fill_holes(mask))
    ring = np.zeros((9, 9), bool)
    ring[2:7, 2:7] = True
    ring[4, 4] = False
    assert fill_holes(ring)[4, 4] and not fill_holes(ring)[0, 0]
