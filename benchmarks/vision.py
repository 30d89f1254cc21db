"""Time per image of the vision pipeline at 320x240 and 640x480.
Run: ./cell bench vision [--images N] [--repeats K] [--cells-per-pixel C]

Renders catalog objects in the plain simulated cell (rendering is not timed), then times
the observation (segmentation, metric silhouette, contour) and the medial-axis tree.
"""

import argparse
import os
import time

import numpy as np
from ament_index_python.packages import get_package_share_directory
from grasp_executor.arm_kinematics import ArmKinematics
from grasp_executor.grasp_plan import CameraMount

from grasp_sim.cell_sim import PANDA_URDF, CameraConfig, CellSim, SimConfig
from grasp_sim.in_process_trial import InProcessTrial
from grasp_vision import medial_axis_tree, silhouette
from grasp_vision.camera_model import PinholeCamera

CATALOG = os.path.join(get_package_share_directory('grasp_sim'), 'objects', 'catalog.yaml')
OBJECTS = ['ledge_3', 'ledge_7', 'l_shape', 't_shape', 'ledge_bolt']


def images(width, height, count):
    sim = CellSim(
        SimConfig(
            catalog_file=CATALOG, seed=1, hand_camera=CameraConfig(width=width, height=height)
        )
    )
    kinematics = ArmKinematics(PANDA_URDF, 'panda_link0', 'panda_grasptarget')
    driver = InProcessTrial(sim, kinematics)
    mount = CameraMount(sim.config.hand_camera_xyz, sim.config.hand_camera_rpy)
    fx, fy, cx, cy = sim.config.hand_camera.intrinsics()
    out = []
    for k in range(count):
        object_id = sim.spawn(OBJECTS[k % len(OBJECTS)])
        x, y, _ = sim.place(object_id)
        driver.move(
            kinematics.inverse(*mount.tool_pose_for_view(x, y, 0.40, 0.0), sim.arm_positions())
        )
        image = sim.render_hand_camera()
        out.append(
            (
                image.rgb,
                image.depth,
                PinholeCamera(
                    fx, fy, cx, cy, width, height, image.camera_position, image.camera_rotation
                ),
            )
        )
        sim.remove(object_id)
    sim.close()
    return out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('--images', type=int, default=10)
    parser.add_argument('--repeats', type=int, default=3, help='times each image is analysed')
    parser.add_argument(
        '--cells-per-pixel',
        type=float,
        default=silhouette.SilhouetteParameters.cells_per_pixel,
        help="the top-view grid's cells across a pixel's footprint at most (0: no limit)",
    )
    args = parser.parse_args()
    params = silhouette.SilhouetteParameters(cells_per_pixel=args.cells_per_pixel)
    print(
        f'vision time per image ({args.images} images of {", ".join(OBJECTS)}; one core; '
        f'cells_per_pixel {args.cells_per_pixel:g}):'
    )
    for width, height in ((320, 240), (640, 480)):
        observe, tree = [], []
        rendered = images(width, height, args.images)
        for _ in range(args.repeats):
            for rgb, depth, camera in rendered:
                start = time.perf_counter()
                result = silhouette.extract(rgb, depth, camera, params)
                middle = time.perf_counter()
                medial_axis_tree.medial_axis_tree(result)
                observe.append(middle - start)
                tree.append(time.perf_counter() - middle)
        both = np.add(observe, tree)
        print(f'  {width}x{height} grid cell        : {result.resolution * 1000:.2f} mm')
        for name, times in (('observation', observe), ('medial-axis tree', tree), ('both', both)):
            t = np.array(times) * 1000
            print(
                f'  {width}x{height} {name:17s}: median {np.median(t):6.1f} ms, max '
                f'{t.max():6.1f} ms'
            )


if __name__ == '__main__':
    main()
