"""The simulator's physics steps in one plain process: wall time, steps per second, the
share that is pybullet's own stepping, and a fingerprint of every state they produced.
Run: ./cell bench sim_steps [--repeats K] [--against DIR]

Nine grasp trials (ledge_bolt, l_shape, ledge_5; three grasp angles each) by the
in-process trial driver, seed 3, then each part's contact points at rest on the table
(a step's cost grows with them). The fingerprint hashes each step's sim time, wrench,
arm joints and object pose: a change meant to make the stepping cheaper without changing
the physics must leave it equal. ``--against DIR`` runs another version's grasp_sim (DIR
holds its ``grasp_sim/``, e.g. ``git archive REV src/grasp_sim | tar -x -C /tmp/old``
gives /tmp/old/src/grasp_sim), each version in a process of its own, the two alternated.
"""

import argparse
import hashlib
import math
import os
import subprocess
import sys
import time
import types

TRIALS = [('ledge_bolt', 0.3), ('l_shape', 1.0), ('ledge_5', 0.0)]
TURNS = (math.pi / 2, math.pi / 2 + 0.26, math.pi / 2 - 0.5)  # rad, grasp yaw to the part


def run(version):
    """One pass in this process: a line of figures."""
    import numpy as np
    import pybullet as pb
    from ament_index_python.packages import get_package_share_directory

    from grasp_executor.arm_kinematics import ArmKinematics
    from grasp_sim import cell_sim
    from grasp_sim.in_process_trial import InProcessTrial

    if version and not cell_sim.__file__.startswith(os.path.abspath(version)):
        raise SystemExit(f'grasp_sim came from {cell_sim.__file__}, not {version}')

    catalog = os.path.join(get_package_share_directory('grasp_sim'), 'objects', 'catalog.yaml')
    stepping = [0.0]
    step = cell_sim.pb.stepSimulation

    def timed(**kwargs):
        start = time.perf_counter()
        step(**kwargs)
        stepping[0] += time.perf_counter() - start

    cell_sim.pb = types.ModuleType('timed_pybullet')  # the module's pybullet, its step timed
    cell_sim.pb.__dict__.update({k: getattr(pb, k) for k in dir(pb)}, stepSimulation=timed)
    sim = cell_sim.CellSim(cell_sim.SimConfig(catalog_file=catalog, seed=3))
    kinematics = ArmKinematics(cell_sim.PANDA_URDF, 'panda_link0', 'panda_grasptarget')
    digest = hashlib.sha256()
    start, steps = time.perf_counter(), sim._steps
    for name, yaw in TRIALS:
        object_id = sim.spawn(name, (0.5, 0.02, yaw))
        driver = InProcessTrial(sim, kinematics, object_id)
        for k, turn in enumerate(TURNS):
            sim.place(object_id, (0.5, 0.02, yaw))
            driver.run(0.5 + 0.01 * k, 0.02, yaw + turn)
            for row in driver._rows:
                for value in row:
                    digest.update(np.asarray(value, float).tobytes())
        sim.remove(object_id)
    wall, steps, stepped = time.perf_counter() - start, sim._steps - steps, stepping[0]
    # what a step's cost grows with: the contact points of each part at rest on the table
    resting = []
    for name, yaw in TRIALS:
        object_id = sim.spawn(name, (0.5, 0.02, yaw))
        for _ in range(240):
            sim.step()
        body = sim.objects[object_id].body
        resting.append(f'{name} {len(pb.getContactPoints(bodyA=body, **sim._pb))}')
        sim.remove(object_id)
    sim.close()
    return (
        f'{steps} steps in {wall:6.2f} s: {steps / wall:6.0f} steps/s, pybullet stepping '
        f'{100 * stepped / wall:4.1f} % of it; fingerprint {digest.hexdigest()[:16]}; '
        f'contact points at rest: {", ".join(resting)} ({os.path.dirname(cell_sim.__file__)})'
    )


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('--repeats', type=int, default=2)
    parser.add_argument('--against', metavar='DIR', help="another version's grasp_sim")
    parser.add_argument('--only', metavar='DIR', help=argparse.SUPPRESS)  # one pass, here
    args = parser.parse_args()
    if args.only is not None:
        if args.only:
            sys.path.insert(0, os.path.abspath(args.only))
        print(run(args.only))
        return
    if args.against and not os.path.isfile(os.path.join(args.against, 'grasp_sim', 'cell_sim.py')):
        raise SystemExit(f'{args.against} holds no grasp_sim package')
    versions = [''] + ([args.against] if args.against else [])
    print(f'physics steps of {len(TRIALS) * len(TURNS)} in-process grasp trials:')
    for k in range(args.repeats):
        for version in versions if k % 2 == 0 else versions[::-1]:
            out = subprocess.run(
                [sys.executable, __file__, '--only', version],
                capture_output=True,
                text=True,
                check=True,
            ).stdout
            print(f'  {version or "this":>10s}: {out.strip().splitlines()[-1]}')


if __name__ == '__main__':
    main()
