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


def test_the_plane_homography_projects_as_project_does_at_every_height():
    camera = tilted_camera()
    x0, y0, step = 0.4, -0.2, 0.005
    cols, rows = np.meshgrid(np.arange(37), np.arange(29))
    gx, gy = x0 + cols * step, y0 + rows * step
    for z in (0.0, 0.013, 0.05):
        u, v = camera.project(np.stack([gx, gy, np.full_like(gx, z)], axis=-1))
        h = camera.plane_homography(x0, y0, step, z)
        w = h[2, 0] * cols + h[2, 1] * rows + h[2, 2]
        hu = (h[0, 0] * cols + h[0, 1] * rows + h[0, 2]) / w
        hv = (h[1, 0] * cols + h[1, 1] * rows + h[1, 2]) / w
        assert np.allclose(hu, u, atol=1e-9) and np.allclose(hv, v, atol=1e-9)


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


def test_gaussian_filter_smooths_as_scipy_does():
    from scipy import ndimage

    from grasp_vision.silhouette import gaussian_filter

    image = np.random.default_rng(7).random((50, 70))
    for sigma in (0.7, 2.0, 2.7):
        reference = ndimage.gaussian_filter(image, sigma)
        assert np.allclose(gaussian_filter(image, sigma), reference, atol=1e-12)
        assert np.allclose(gaussian_filter(image, sigma, np.float32), reference, atol=1e-6)
    assert np.array_equal(gaussian_filter(image, 0.0), image)


def test_the_distance_map_is_scipy_s_exact_euclidean_one():
    import cv2
    from scipy import ndimage

    mask = np.random.default_rng(9).random((60, 80)) < 0.8
    mask[[0, -1]] = mask[:, [0, -1]] = False
    opencv = cv2.distanceTransform(mask.astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    assert np.allclose(opencv, ndimage.distance_transform_edt(mask), atol=1e-5)


def test_a_depth_image_without_gaps_scores_as_one_with_its_gaps_marked():
    # the score's fast path for a depth image with every reading finite (the simulator's)
    # gives what the path for missing readings (NaN, inf) gives: no reading, no height
    from synthetic import camera, rectangle, render

    from grasp_vision import silhouette

    cam = camera()
    params = silhouette.SilhouetteParameters()
    _, depth = render(cam, [rectangle(0.01, -0.005, 0.06, 0.02, 0.4)])
    gaps = np.zeros(depth.shape, bool)
    gaps[::7, ::5] = True  # on the part and on the table
    zeroed, marked = depth.copy(), depth.copy()
    zeroed[gaps] = 0.0
    marked[gaps] = np.where(np.arange(gaps.sum()) % 2, np.nan, np.inf)
    fast, threshold, from_depth = silhouette.score_image(None, zeroed, cam, params)
    slow, _, _ = silhouette.score_image(None, marked, cam, params)
    assert from_depth and fast.dtype == np.float32
    assert np.array_equal(fast, slow)
    assert np.all(fast[gaps] == 0.0) and fast.max() > threshold  # the part stands out
