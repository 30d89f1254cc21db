"""Is a generated object graspable at all? A scripted check in pybullet, with ground truth.

Used when the object world is generated (``./cell objects generate``): an object that no
simple grasp lifts is redrawn, so that a strategy's failure on the test split says
something about the strategy, not about an object no parallel gripper can hold. The
check knows the object's true centre of mass and footprint (it is not a learner): it
tries lines through points of the footprint nearest the centre of mass, at the yaws
where the fingers span the part, and runs the same trial as the cell (``InProcessTrial``).
"""

import math
import os
import tempfile

import numpy as np

from grasp_sim import catalog
from grasp_sim.object_world import occupancy

FINGER_HALF_WIDTH = 0.009  # m: a Panda finger pad, across the closing direction
OPENING = 0.08  # m


def top_heights(obj, mask, x0, y0, resolution=0.001):
    """Height (m) of the object's top over every occupied cell of its footprint grid."""
    heights = np.zeros(mask.shape)
    ys, xs = np.nonzero(mask)
    px, py = x0 + xs * resolution, y0 + ys * resolution
    for p in obj.primitives:
        dx, dy = px - p.xyz[0], py - p.xyz[1]
        if p.kind == 'box':
            c, s = p.rotation[0, 0], p.rotation[1, 0]
            inside = (np.abs(c * dx + s * dy) <= p.size[0] / 2) & (
                np.abs(-s * dx + c * dy) <= p.size[1] / 2
            )
            top = p.xyz[2] + p.size[2] / 2
        else:
            inside = dx * dx + dy * dy <= p.size[0] ** 2
            top = p.xyz[2] + p.size[1] / 2
        heights[ys[inside], xs[inside]] = np.maximum(heights[ys[inside], xs[inside]], top)
    return heights


def candidate_grasps(obj, count=4, step=0.004, resolution=0.001):
    """Up to ``count`` grasps ``(x, y, yaw)`` in the object's frame whose closing line the
    open fingers clear: points of the footprint by distance from the true centre of mass,
    each at the yaw with the shortest chord."""
    mask, x0, y0 = occupancy(obj, resolution)
    _, com, _ = obj.mass_properties()
    ys, xs = np.nonzero(mask)
    points = np.stack([x0 + xs * resolution, y0 + ys * resolution], axis=1)
    points = points[np.argsort(np.hypot(points[:, 0] - com[0], points[:, 1] - com[1]))]
    s = np.arange(-OPENING / 2 - 0.004, OPENING / 2 + 0.004, resolution)
    w = np.arange(-FINGER_HALF_WIDTH, FINGER_HALF_WIDTH + resolution, 2 * resolution)
    grasps = []
    for point in points[:: max(1, int(step / resolution))]:
        if any(math.hypot(point[0] - g[0], point[1] - g[1]) < 0.01 for g in grasps):
            continue
        best = None
        for yaw in np.radians(np.arange(0, 180, 15)):
            c, sn = math.cos(yaw), math.sin(yaw)  # closing along (c, sn)
            gx = point[0] - sn * w[:, None] + c * s[None, :]  # rows: across the pad
            gy = point[1] + c * w[:, None] + sn * s[None, :]  # columns: along the line
            j = np.round((gx - x0) / resolution).astype(int)
            i = np.round((gy - y0) / resolution).astype(int)
            inside = (i >= 0) & (i < mask.shape[0]) & (j >= 0) & (j < mask.shape[1])
            filled = np.zeros_like(inside)
            filled[inside] = mask[i[inside], j[inside]]
            along = filled.any(axis=0)
            if along[0] or along[-1]:
                continue  # a finger would land on the part
            chord = float(np.count_nonzero(along)) * resolution
            if best is None or chord < best[0]:
                best = (chord, yaw)
        if best is not None:
            grasps.append((float(point[0]), float(point[1]), float(best[1])))
        if len(grasps) >= count:
            break
    return grasps


def grasp_height(obj, offset=0.007):
    """The cell's grasp height rule (supervisor: half the seen top plane plus an offset)."""
    mask, x0, y0 = occupancy(obj)
    median_top = float(np.median(top_heights(obj, mask, x0, y0)[mask]))
    return max(0.006, 0.5 * median_top + offset)


def lifts(sim, driver, world_object, directory, gripper_force=20.0, pose=(0.52, 0.0, 0.0)):
    """'' when one of the candidate grasps lifts and holds the object, else why not."""
    path = os.path.join(directory, f'{world_object.name}.urdf')
    with open(path, 'w') as out:
        out.write(catalog.object_urdf(world_object.entry))
    grasps = candidate_grasps(world_object.entry)
    if not grasps:
        return 'no line the open fingers clear'
    height = grasp_height(world_object.entry)
    object_id = sim.spawn(path, pose)
    driver.object_id = object_id
    try:
        for gx, gy, gyaw in grasps:
            sim.place(object_id, pose)
            for _ in range(50):
                sim.step()
            c, s = math.cos(pose[2]), math.sin(pose[2])
            record = driver.run(
                pose[0] + c * gx - s * gy,
                pose[1] + s * gx + c * gy,
                pose[2] + gyaw,
                grasp_height=height,
                gripper_force=gripper_force,
                hold_time=0.5,
            )
            held = record.held_state
            if held and held['touching_gripper'] and not held['touching_table']:
                return ''
        return f'none of {len(grasps)} scripted grasps lifted it'
    finally:
        sim.remove(object_id)
        driver.object_id = None


class Checker:
    """A pybullet cell kept for checking many objects: ``checker(world_object)`` -> ''."""

    def __init__(self, gripper_force=20.0):
        from grasp_executor.arm_kinematics import ArmKinematics
        from grasp_sim.cell_sim import PANDA_URDF, CellSim, SimConfig
        from grasp_sim.in_process_trial import InProcessTrial

        self.directory = tempfile.mkdtemp(prefix='graspability-')
        self.sim = CellSim(SimConfig(object_dirs=(self.directory,)))
        self.driver = InProcessTrial(
            self.sim, ArmKinematics(PANDA_URDF, 'panda_link0', 'panda_grasptarget')
        )
        self.gripper_force = gripper_force

    def __call__(self, world_object):
        return lifts(self.sim, self.driver, world_object, self.directory, self.gripper_force)

    def close(self):
        self.sim.close()
