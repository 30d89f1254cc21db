"""Time per image of the vision pipeline at 320x240 and 640x480.
Run: ./cell bench vision [--images N] [--repeats K] [--cells-per-pixel C] [--against DIR]

Renders catalog objects in the plain simulated cell (rendering is not timed), then times
the observation (segmentation, metric silhouette, contour) and the medial-axis tree.
``--against DIR`` times another version's grasp_vision package (DIR holds its
``grasp_vision/``, e.g. ``git archive REV src/grasp_vision | tar -x -C /tmp/old`` gives
/tmp/old/src/grasp_vision) on the same images, the two alternated in this one process:
run-to-run noise on a shared machine is larger than most changes.
"""

import argparse
import importlib
import os
import sys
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


def load_vision(directory):
    """grasp_vision's silhouette and medial_axis_tree modules from ``directory``."""
    saved = {k: sys.modules.pop(k) for k in list(sys.modules) if k.startswith('grasp_vision')}
    sys.path.insert(0, directory)
    try:
        modules = (
            importlib.import_module('grasp_vision.silhouette'),
            importlib.import_module('grasp_vision.medial_axis_tree'),
        )
    finally:
        sys.path.pop(0)
        for k in [k for k in sys.modules if k.startswith('grasp_vision')]:
            del sys.modules[k]
        sys.modules.update(saved)
    if not modules[0].__file__.startswith(os.path.abspath(directory)):
        raise SystemExit(f'{directory} holds no grasp_vision package')
    return modules


def against(other, rendered, repeats):
    """This version and the other on each image in turn (the order flipped every turn):
    median ms of observation + tree of each, and the median of their ratio per image."""
    versions = {'this': (silhouette, medial_axis_tree), 'other': other}
    times = {'this': [], 'other': []}
    for k in range(repeats):
        for n, (rgb, depth, camera) in enumerate(rendered):
            for name in ('this', 'other') if (k + n) % 2 == 0 else ('other', 'this'):
                s, m = versions[name]
                start = time.perf_counter()
                m.medial_axis_tree(s.extract(rgb, depth, camera, s.SilhouetteParameters()))
                times[name].append(time.perf_counter() - start)
    this, other = np.array(times['this']), np.array(times['other'])
    return np.median(this) * 1000, np.median(other) * 1000, float(np.median(this / other))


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
    parser.add_argument(
        '--against', metavar='DIR', help="another version's grasp_vision (DIR/grasp_vision)"
    )
    args = parser.parse_args()
    other = load_vision(args.against) if args.against else None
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
        if other is not None:
            this_ms, other_ms, ratio = against(other, rendered, max(args.repeats, 2))
            print(
                f'  {width}x{height} both, alternated : this {this_ms:6.1f} ms, '
                f'{args.against} {other_ms:6.1f} ms, ratio {ratio:.2f} (default parameters, '
                'medians)'
            )
        print(f'  {width}x{height} grid cell        : {result.resolution * 1000:.2f} mm')
        for name, times in (('observation', observe), ('medial-axis tree', tree), ('both', both)):
            t = np.array(times) * 1000
            print(
                f'  {width}x{height} {name:17s}: median {np.median(t):6.1f} ms, max '
                f'{t.max():6.1f} ms'
            )


if __name__ == '__main__':
    main()
