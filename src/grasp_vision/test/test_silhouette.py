"""Silhouettes of synthetic images: metric centre of area, axis, area; bad input."""

import math

import numpy as np
import pytest
from synthetic import camera, rectangle, render

from grasp_common.angles import wrap_half_turn
from grasp_vision import silhouette


@pytest.mark.parametrize('method', ['depth', 'colour'])
@pytest.mark.parametrize('yaw, angle', [(0.0, 0.3), (0.7, -1.2), (2.0, 1.5)])
def test_centre_axis_and_area_of_a_rectangle(method, yaw, angle):
    cam = camera(yaw=yaw, x=0.01, y=-0.02)
    rgb, depth = render(cam, [rectangle(0.012, -0.015, 0.075, 0.022, angle)], noise=2.0)
    s = silhouette.extract(
        rgb,
        depth if method == 'depth' else None,
        cam,
        silhouette.SilhouetteParameters(method=method),
    )
    assert s.status == silhouette.STATUS_OK
    assert np.linalg.norm(s.centroid - [0.012, -0.015]) < 0.0005
    assert abs(wrap_half_turn(s.axis_angle - angle)) < math.radians(0.5)
    assert s.area == pytest.approx(0.075 * 0.022, rel=0.03)
    assert s.major_length == pytest.approx(0.075, abs=0.002)
    assert s.top_height == pytest.approx(0.01, abs=0.001)
    assert len(s.contour) <= 16  # four sides, rounded corners, not hundreds


@pytest.mark.parametrize(
    'colour', [(220, 160, 100), (30, 60, 200), (200, 200, 40), (250, 250, 250)]
)
@pytest.mark.parametrize('gain', [0.5, 1.0, 1.5])
def test_colour_segmentation_holds_for_any_colour_and_lighting(colour, gain):
    cam = camera()
    table = tuple(min(255, int(c * gain)) for c in (90, 95, 100))
    lit = tuple(min(255, int(c * gain)) for c in colour)
    rgb, _ = render(
        cam, [rectangle(0.0, 0.0, 0.05, 0.03, 0.4)], colour=lit, table=table, noise=3.0
    )
    s = silhouette.extract(rgb, None, cam, silhouette.SilhouetteParameters(method='colour'))
    assert s.status == silhouette.STATUS_OK
    assert np.linalg.norm(s.centroid) < 0.0007
    assert s.area == pytest.approx(0.05 * 0.03, rel=0.05)


def test_holes_are_filled_and_noise_specks_ignored():
    cam = camera()
    outer = rectangle(0.0, 0.0, 0.075, 0.022, 0.0)
    rgb, depth = render(cam, [outer], noise=8.0)
    hole = render(cam, [rectangle(0.0, 0.0, 0.012, 0.012, 0.0)], colour=(90, 95, 100))[0]
    u, v = cam.project(np.array([[0.0, 0.0, 0.01]]))
    rgb[int(v[0]) - 3 : int(v[0]) + 4, int(u[0]) - 3 : int(u[0]) + 4] = hole[
        int(v[0]) - 3 : int(v[0]) + 4, int(u[0]) - 3 : int(u[0]) + 4
    ]
    s = silhouette.extract(rgb, None, cam, silhouette.SilhouetteParameters(method='colour'))
    assert s.area == pytest.approx(0.075 * 0.022, rel=0.04)


def test_statuses_for_bad_empty_and_cut_images():
    cam = camera()
    rgb, depth = render(cam, [rectangle(0.0, 0.0, 0.05, 0.02, 0.0)])
    assert (
        silhouette.extract(np.zeros((0, 0, 3), np.uint8), None, cam).status
        == silhouette.STATUS_BAD_IMAGE
    )
    assert silhouette.extract(np.zeros_like(rgb), None, cam).status == silhouette.STATUS_BAD_IMAGE
    wrong = silhouette.extract(rgb[:100], None, cam)
    assert wrong.status == silhouette.STATUS_BAD_IMAGE and 'camera_info' in wrong.message
    assert silhouette.extract(rgb[..., 0], None, cam).status == silhouette.STATUS_BAD_IMAGE
    table_only, table_depth = render(cam, [], noise=2.0)
    assert silhouette.extract(table_only, table_depth, cam).status == silhouette.STATUS_NO_OBJECT
    cut_rgb, cut_depth = render(cam, [rectangle(0.2, 0.0, 0.1, 0.02, 0.0)])
    cut = silhouette.extract(cut_rgb, cut_depth, cam)
    assert cut.status == silhouette.STATUS_CUT_BY_BORDER and cut.centroid is not None


def test_a_camera_that_sees_the_horizon_is_refused_not_gridded():
    from types import SimpleNamespace

    from grasp_vision.camera_model import PinholeCamera
    from grasp_vision.image_messages import rotation_from_quaternion

    cam = camera()
    rgb, depth = render(cam, [rectangle(0.0, 0.0, 0.075, 0.022, 0.3)], noise=2.0)
    # the same image, as if taken by a camera tilted to look along the table
    tilted = PinholeCamera(
        cam.fx, cam.fy, cam.cx, cam.cy, cam.width, cam.height,
        np.array([0.0, 0.0, 0.4]),
        rotation_from_quaternion(SimpleNamespace(x=0.6915, y=0.0, z=0.0, w=0.7223)),
    )  # fmt: skip
    with pytest.raises(ValueError, match='does not look down'):
        silhouette.extract(rgb, None, tilted, silhouette.SilhouetteParameters(method='colour'))


@pytest.mark.parametrize('q', [(0.0, 0.0, 0.0, 0.0), (1.0, 1.0, 0.0, 0.0), (math.nan, 0, 0, 1)])
def test_a_camera_orientation_that_is_no_unit_quaternion_is_refused(q):
    from types import SimpleNamespace

    from grasp_vision.image_messages import rotation_from_quaternion

    with pytest.raises(ValueError, match='unit quaternion'):
        rotation_from_quaternion(SimpleNamespace(x=q[0], y=q[1], z=q[2], w=q[3]))


def test_the_grid_is_no_finer_than_half_a_pixel_on_the_object():
    params = silhouette.SilhouetteParameters()
    box = (150, 110, 20, 20)
    # 640x480 at 0.40 m: a pixel spans 0.69 mm of the table, the grid keeps its 0.5 mm
    assert silhouette.grid_cell(box, 0.01, camera(width=640, rows=480), params) == 0.0005
    # 320x240: 1.36 mm a pixel at the object's top (0.39 m away), two cells across it
    fine = silhouette.grid_cell(box, 0.01, camera(), params)
    assert fine == pytest.approx(0.39 * math.tan(math.radians(22.5)) / 240, rel=0.01)
    off = silhouette.SilhouetteParameters(cells_per_pixel=0.0)
    assert silhouette.grid_cell(box, 0.01, camera(), off) == 0.0005
    rgb, depth = render(camera(), [rectangle(0.0, 0.0, 0.075, 0.022, 0.3)])
    seen = silhouette.extract(rgb, depth, camera())
    assert seen.resolution == pytest.approx(fine)


def test_an_outline_is_simplified_to_its_corners_within_the_tolerance():
    # a 40 x 20 mm rectangle traced in 0.1 mm steps, its points jittered by 0.1 mm, from a
    # start in the middle of a side; closed (the first point repeated last)
    corners = np.array([[0.0, 0.0], [0.04, 0.0], [0.04, 0.02], [0.0, 0.02], [0.0, 0.0]])
    trace = np.vstack(
        [
            np.linspace(a, b, int(np.linalg.norm(b - a) / 1e-4), endpoint=False)
            for a, b in zip(corners[:-1], corners[1:], strict=True)
        ]
    )
    trace = np.roll(trace, 100, axis=0) + 0.3  # the table's metres, not the origin's
    trace += np.random.default_rng(4).uniform(-1e-4, 1e-4, trace.shape)
    trace = np.vstack([trace, trace[:1]])
    simplified = silhouette.simplify_outline(trace, 0.0005)
    assert len(simplified) == 5  # the corners and the start, which Douglas-Peucker keeps
    # each corner kept to the jitter, in the order of the trace
    nearest = [np.min(np.linalg.norm(simplified - (c + 0.3), axis=1)) for c in corners[:-1]]
    assert max(nearest) < 2e-4
    assert np.allclose(simplified[0], trace[0]) and not np.allclose(simplified[-1], trace[0])
