"""One in-process grasp of ledge_bolt, and how far the wrist wrench moves from the free
hand's in the descent's first 40 steps.

Run: python substep_probe.py [DIR]; DIR holds another grasp_sim/ (the sub-step variant:
src/grasp_sim with SimConfig.time_step 1/240 and numSubSteps=2 in setPhysicsEngineParameter).
"""

import math
import os
import sys

if len(sys.argv) > 1:
    sys.path.insert(0, sys.argv[1])

import numpy as np  # noqa: E402
from ament_index_python.packages import get_package_share_directory  # noqa: E402

from grasp_executor.arm_kinematics import ArmKinematics  # noqa: E402
from grasp_sim import cell_sim  # noqa: E402
from grasp_sim.in_process_trial import InProcessTrial  # noqa: E402

print(cell_sim.__file__)
catalog = os.path.join(get_package_share_directory('grasp_sim'), 'objects', 'catalog.yaml')
sim = cell_sim.CellSim(cell_sim.SimConfig(catalog_file=catalog, seed=3))
kinematics = ArmKinematics(cell_sim.PANDA_URDF, 'panda_link0', 'panda_grasptarget')
part = sim.spawn('ledge_bolt', (0.5, 0.02, 0.3))
driver = InProcessTrial(sim, kinematics, part)
for _ in range(100):
    sim.step()
record = driver.run(0.5, 0.02, 0.3 + math.pi / 2)
print(record.aborted, record.phase_start, record.held_state.get('touching_gripper'))
t, force = record.times, record.force
descent = record.phase_start['descend']
free = force[(t >= descent - 0.1) & (t < descent)].mean(axis=0)
deviation = np.linalg.norm(force - free, axis=1)
print('dev around descend', np.round(deviation[t > descent][:40], 2))
early = (t > descent) & (t <= descent + 0.135)
print(f'largest in the first 0.135 s of the descent: {deviation[early].max():.2f} N')
