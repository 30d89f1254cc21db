"""Synthetic hand-camera images of polygons on a table, for the vision unit tests."""

import math

import cv2
import numpy as np

from grasp_vision.camera_model import PinholeCamera


def camera(height=0.4, yaw=0.0, x=0.0, y=0.0, width=320, rows=240):
    f = (rows / 2) / math.tan(math.radians(22.5))
    x_axis = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    z_axis = np.array([0.0, 0.0, -1.0])
    rotation = np.column_stack([x_axis, np.cross(z_axis, x_axis), z_axis])
    return PinholeCamera(
        f, f, width / 2, rows / 2, width, rows, np.array([x, y, height]), rotation
    )


def rectangle(cx, cy, length, width, angle):
    c, s = math.cos(angle), math.sin(angle)
    corners = np.array(
        [
            [-length / 2, -width / 2],
            [length / 2, -width / 2],
            [length / 2, width / 2],
            [-length / 2, width / 2],
        ]
    )
    return corners @ np.array([[c, s], [-s, c]]) + [cx, cy]


def render(
    cam,
    polygons,
    top=0.01,
    colour=(220, 160, 100),
    table=(90, 95, 100),
    noise=0.0,
    seed=0,
    scale=8,
):
    """RGB and depth of polygons (table xy, m) lying at height ``top`` (supersampled)."""
    big = np.zeros((cam.height * scale, cam.width * scale), np.uint8)
    for polygon in polygons:
        pts = np.column_stack([polygon, np.full(len(polygon), top)])
        u, v = cam.project(pts)
        poly = np.column_stack([(u + 0.5) * scale - 0.5, (v + 0.5) * scale - 0.5])
        cv2.fillPoly(big, [np.round(poly * 16).astype(np.int32)], 255, shift=4)
    coverage = cv2.resize(
        big.astype(np.float32) / 255.0, (cam.width, cam.height), interpolation=cv2.INTER_AREA
    )
    rgb = coverage[..., None] * np.array(colour, float) + (1 - coverage[..., None]) * np.array(
        table, float
    )
    if noise:
        rgb += np.random.default_rng(seed).normal(0, noise, rgb.shape)
    rgb = np.clip(np.rint(rgb), 0, 255).astype(np.uint8)
    depth = np.where(coverage > 0.5, cam.position[2] - top, cam.position[2]).astype(np.float32)
    return rgb, depth
