"""Algorithm 1's first grasp on an L, from pixels, in the pybullet cell (in-process).

The L's centre of area lies off the part; the first grasp goes to the nearest point of
the medial axis, its line across the leg there. The test reads the simulator's ground
truth (the learning loop never does): the L must lift without turning or shifting in
the fingers, and the line must pass near the true centre of mass, where the hold torque
vanishes. Measured: turned 0.0-0.2 deg, shifted 0.1-0.4 mm, 1.5-1.7 mm from the centre of
mass. Before, the line crossed the L's least-inertia axis, 45 deg to both legs, and the L
turned 45 deg as the fingers closed (this test then fails); with the point on the
tree's straight branch, not centred between the leg's edges, it shifted 4-6 mm.
"""

import math

import pytest

from grasp_evaluation.in_process_cell import InProcessCell
from grasp_sim.cell_sim import rotation_matrix


def yaw_of(quaternion):
    r = rotation_matrix(quaternion)
    return math.atan2(r[1, 0], r[0, 0])


@pytest.mark.parametrize('pose', [(0.52, 0.05, 0.4), (0.50, -0.05, -2.2), (0.56, 0.0, 1.9)])
def test_the_first_grasp_on_an_l_lifts_it_unturned(tmp_path, pose):
    cell = InProcessCell(str(tmp_path / 'cell.db'), seed=3)
    try:
        cell.present('l_shape', pose)
        obs = cell.first_look()
        grasp = cell.initial_grasp(obs)
        before = cell.truth()
        valuation, after, torque = cell.trial(grasp, obs, 'orientation', 1, 0)
        moved = cell.truth()
        x, y, yaw = grasp.in_table((obs.centroid.x, obs.centroid.y), obs.axis_angle)
        com = before['center_of_mass']
        com_to_line = abs(-(com[0] - x) * math.sin(yaw) + (com[1] - y) * math.cos(yaw))
        turned = math.degrees(
            abs(
                math.remainder(
                    yaw_of(moved['orientation']) - yaw_of(before['orientation']), 2 * math.pi
                )
            )
        )
        shifted = math.hypot(
            moved['position'][0] - before['position'][0],
            moved['position'][1] - before['position'][1],
        )
        assert valuation.stable, valuation.message
        assert turned < 2.0, f'the L turned {turned:.1f} deg'
        assert shifted < 0.002, f'the L moved {shifted * 1000:.1f} mm'
        assert com_to_line < 0.004, (
            f'the true centre of mass is {com_to_line * 1000:.1f} mm from the line'
        )
        # the self-valuation saw it too: locally optimal (the pose after, from pixels) and
        # globally (the hold torque under Algorithm 1's 2 mN m)
        assert valuation.orientation_penalty > -0.3
        assert abs(torque) < 0.002
    finally:
        cell.close()
