"""What one pybullet step costs in the cell's world, with and without a part on the table.

Run (the cell's environment): python docs/results/profile/at_ed3fc44/step_cost_probe.py
"""

import os
import time

import pybullet as pb
from ament_index_python.packages import get_package_share_directory

from grasp_sim import cell_sim

CATALOG = os.path.join(get_package_share_directory('grasp_sim'), 'objects', 'catalog.yaml')


def cost(sim, steps=2000):
    """Microseconds a call of pybullet's stepSimulation alone."""
    start = time.perf_counter()
    for _ in range(steps):
        pb.stepSimulation(**sim._pb)
    return (time.perf_counter() - start) / steps * 1e6


for iterations in (100, 50):
    config = cell_sim.SimConfig(catalog_file=CATALOG, seed=3, solver_iterations=iterations)
    sim = cell_sim.CellSim(config)
    print(f'iters {iterations} arm only, rest: {cost(sim):.0f} us')
    part = sim.spawn('ledge_bolt', (0.5, 0.02, 0.3))
    for _ in range(500):
        sim.step()
    print(f'  + ledge_bolt on table: {cost(sim):.0f} us')
    print('  contacts', len(pb.getContactPoints(**sim._pb)))
    for link in range(-1, pb.getNumJoints(sim.arm, **sim._pb)):
        pb.setCollisionFilterPair(sim.arm, sim.table, link, -1, 0, **sim._pb)
    print(f'  arm-table filtered: {cost(sim):.0f} us')
    sim.remove(part)
    print(f'  part removed: {cost(sim):.0f} us')
    pb.setGravity(0, 0, 0, **sim._pb)
    print(f'  no gravity: {cost(sim):.0f} us')
    sim.close()
