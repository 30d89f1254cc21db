"""What a camera image costs the simulator: the hand camera (640×480, the default) at the
view pose over a part and in the lifted hold, the side camera (320×240) in the hold and
with the arm out of its view, each with and without leaving out the arm's links the
camera cannot see (``SimConfig.cull_unseen_links``), alternated in one process.
Run: ./cell bench renders [--repeats K]

Prints the median wall time of a whole image as the simulator node makes it (pybullet's
TinyRenderer, depth, sensor noise) and whether the two images were identical; then what
TinyRenderer's pixels cost alone: a frame of nothing, of the table, of one quad.
"""

import argparse
import math
import os
import statistics
import time

import numpy as np
from ament_index_python.packages import get_package_share_directory

from grasp_executor import grasp_plan
from grasp_executor.arm_kinematics import ArmKinematics
from grasp_sim.cell_sim import PANDA_URDF, CellSim, SimConfig
from grasp_sim.in_process_trial import InProcessTrial


def measure(label, world, render, repeats):
    """One line: the median time of ``render()`` with the unseen links left out and with all
    drawn, alternated, the same noise for both, and whether their images were identical."""
    times = {True: [], False: []}
    same = True
    for k in range(repeats):
        images = {}
        for cull in (True, False) if k % 2 == 0 else (False, True):
            world.config.cull_unseen_links = cull
            noise = world._rng.bit_generator.state
            start = time.perf_counter()
            images[cull] = render()
            times[cull].append(time.perf_counter() - start)
            world._rng.bit_generator.state = noise
        same &= np.array_equal(images[True].rgb, images[False].rgb)
        same &= np.array_equal(images[True].depth, images[False].depth)
    world.config.cull_unseen_links = True
    culled, whole = (1e3 * statistics.median(times[c]) for c in (True, False))
    print(
        f'  {label:38s} links left out {culled:6.1f}, all drawn {whole:6.1f} '
        f'({culled / whole:.2f}); images identical: {same}'
    )


def pixel_cost(repeats):
    """What TinyRenderer's pixels cost, without the cell: one 640x480 frame looking down
    from 0.5 m at nothing, at the cell's table box alone, and at a single quad of the
    table's top covering the whole view (median ms)."""
    import pybullet as pb

    client = pb.connect(pb.DIRECT)
    kw = dict(physicsClientId=client)
    view = pb.computeViewMatrix([0.5, 0, 0.5], [0.5, 0, 0], [1, 0, 0], **kw)
    projection = pb.computeProjectionMatrixFOV(45, 640 / 480, 0.02, 2.0, **kw)
    top = [[-0.6, -0.5, 0.025], [0.6, -0.5, 0.025], [0.6, 0.5, 0.025], [-0.6, 0.5, 0.025]]
    scenes = {
        'nothing': None,
        'the table box': dict(shapeType=pb.GEOM_BOX, halfExtents=[0.6, 0.5, 0.025]),
        "the table's top, one quad": dict(
            shapeType=pb.GEOM_MESH, vertices=top, indices=[0, 1, 2, 0, 2, 3]
        ),
    }
    print('TinyRenderer, one 640x480 frame from 0.5 m above (median ms):')
    for label, shape in scenes.items():
        pb.resetSimulation(**kw)
        if shape is not None:
            visual = pb.createVisualShape(**shape, **kw)
            pb.createMultiBody(0, -1, visual, [0.45, 0, -0.025], **kw)
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            pb.getCameraImage(
                640,
                480,
                view,
                projection,
                renderer=pb.ER_TINY_RENDERER,
                flags=pb.ER_NO_SEGMENTATION_MASK,
                shadow=0,
                **kw,
            )
            times.append(time.perf_counter() - start)
        print(f'  {label:38s} {1e3 * statistics.median(times):6.1f}')
    pb.disconnect(**kw)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('--repeats', type=int, default=10)
    args = parser.parse_args()
    catalog = os.path.join(get_package_share_directory('grasp_sim'), 'objects', 'catalog.yaml')
    kinematics = ArmKinematics(PANDA_URDF, 'panda_link0', 'panda_grasptarget')
    print(f'one image as the simulator makes it, median of {args.repeats} (ms):')
    sim = CellSim(SimConfig(catalog_file=catalog, seed=3))
    measure('side camera 320x240, arm out of view', sim, sim.render_side_camera, args.repeats)
    driver = InProcessTrial(sim, kinematics, sim.spawn('ledge_3', (0.5, 0.0, 0.0)))
    mount = grasp_plan.CameraMount(sim.config.hand_camera_xyz, sim.config.hand_camera_rpy)
    pose = mount.tool_pose_for_view(0.5, 0.0, 0.40, 0.0)
    driver.move(kinematics.inverse(*pose, sim.arm_positions()))
    measure('hand camera 640x480, view pose', sim, sim.render_hand_camera, args.repeats)

    def in_the_hold(world):
        measure('hand camera 640x480, part held', world, world.render_hand_camera, args.repeats)
        measure('side camera 320x240, part held', world, world.render_side_camera, args.repeats)

    driver.run(0.5, 0.0, math.pi / 2, on_hold=in_the_hold)
    sim.close()
    pixel_cost(args.repeats)


if __name__ == '__main__':
    main()
