"""The side camera sees how far a held object hangs below the fingers (Kamon's grade
input), and the hand camera sees it from the hand (the hold view): a firm grip against one
that let the object swing."""

import math
import os

import pytest
from ament_index_python.packages import get_package_share_directory

from grasp_executor.arm_kinematics import ArmKinematics
from grasp_learner.supervisor_core import AlgorithmParameters
from grasp_sim.cell_sim import PANDA_URDF, CellSim, SimConfig
from grasp_sim.in_process_trial import InProcessTrial
from grasp_vision.camera_model import PinholeCamera
from grasp_vision.grip_view import grip_shift, part_depth
from grasp_vision.hold_view import hang, held_part_min_height
from grasp_vision.side_view import held_object_min_height

CATALOG = os.path.join(get_package_share_directory('grasp_sim'), 'objects', 'catalog.yaml')


def hold_and_look(dx, force, hand_camera=False):
    """Grip ledge_bolt ``dx`` off x = 0.5 m with ``force`` and, at the end of the hold,
    look with the side camera (the lowest point relative to the tool frame) or the hand
    camera (its lowest point above the table); with the true lowest corner alike."""
    sim = CellSim(SimConfig(catalog_file=CATALOG))
    kinematics = ArmKinematics(PANDA_URDF, 'panda_link0', 'panda_grasptarget')
    object_id = sim.spawn('ledge_bolt', (0.5, 0.0, 0.0))
    seen = {}

    def look(s):
        image = s.render_hand_camera() if hand_camera else s.render_side_camera()
        c = s.config.hand_camera if hand_camera else s.config.side_camera
        camera = PinholeCamera(
            *c.intrinsics(), c.width, c.height, image.camera_position, image.camera_rotation
        )
        if hand_camera:
            seen['view'] = held_part_min_height(image.depth, camera)
            seen['truth'] = pb_lowest(s, object_id)
            return
        tool = kinematics.forward(s.arm_positions())[0]  # the executor's FK, not sim state
        seen['view'] = held_object_min_height(image.depth, camera, tool)
        seen['truth'] = pb_lowest(s, object_id) - tool[2]

    InProcessTrial(sim, kinematics, object_id).run(
        0.5 + dx, 0.0, math.pi / 2, gripper_force=force, lift_height=0.2, on_hold=look
    )
    sim.close()
    return seen


def pb_lowest(sim, object_id):
    """Lowest corner of the object's boxes at its true pose (ground truth, test only)."""
    import itertools

    import numpy as np

    from grasp_sim.cell_sim import rotation_matrix

    state = sim.object_state(object_id)
    rotation = rotation_matrix(state['orientation'])
    lowest = math.inf
    for part in sim.catalog[sim.objects[object_id].name].primitives:
        if part.kind != 'box':
            continue
        for signs in itertools.product((-0.5, 0.5), repeat=3):
            corner = part.xyz + part.rotation @ (np.array(signs) * part.size)
            lowest = min(lowest, float((state['position'] + rotation @ corner)[2]))
    return lowest


def test_a_firm_grip_and_a_swinging_one():
    com_dx = 0.0232
    firm = hold_and_look(com_dx, 20.0)
    swung = hold_and_look(-0.06, 5.0)
    firm_visible, firm_height = firm['view']
    swung_visible, swung_height = swung['view']
    print(
        f'\nside view: firm grip {firm_height * 1000:.1f} mm (true lowest '
        f'{firm["truth"] * 1000:.1f}), '
        f'swung {swung_height * 1000:.1f} mm (true {swung["truth"] * 1000:.1f})'
    )
    assert firm_height == pytest.approx(firm['truth'], abs=0.004)
    # hanging steeply, its very lowest corner faces away from the camera: 10 mm
    assert swung_visible and swung_height == pytest.approx(swung['truth'], abs=0.010)
    assert swung_height < firm_height - 0.02


def test_the_hand_camera_sees_a_part_hang():
    firm = hold_and_look(0.0232, 20.0, hand_camera=True)
    swung = hold_and_look(-0.06, 5.0, hand_camera=True)
    print(
        f'\nhand camera: firm {firm["view"]} (true lowest {firm["truth"] * 1000:.1f} mm), '
        f'swung {swung["view"]} (true {swung["truth"] * 1000:.1f} mm)'
    )
    visible, low = firm['view']
    # lifted to 0.2 m from a grasp 12 mm up: the part's underside 188 mm above the table
    assert visible and low == pytest.approx(firm['truth'], abs=0.004)
    assert hang(low, 0.2 - 0.012) < 0.004
    visible, low = swung['view']
    # it sees the part's side towards the camera: never lower than the truth, and no higher
    # than one cross-section of the ledge (22 x 10 mm: its diagonal) above it, where the
    # lowest corner is on the side turned away (the tilt decides how much is hidden)
    assert visible and swung['truth'] - 0.002 < low < swung['truth'] + math.hypot(0.022, 0.010)
    # hanging far lower than the valuation's hang_tolerance (8 mm) takes for a firm grip:
    # the view's 95.5 mm in the CI container, 113 mm by the truth
    assert hang(low, 0.2 - 0.012) > 10 * AlgorithmParameters().hang_tolerance


def grip_views(dx, force):
    """Grip ledge_bolt ``dx`` off x = 0.5 m with ``force``: the hand camera's grip-view
    grids with the fingers closed on the table and at the end of the hold, and the part's
    true tilt in the hold (deg)."""
    sim = CellSim(SimConfig(catalog_file=CATALOG))
    kinematics = ArmKinematics(PANDA_URDF, 'panda_link0', 'panda_grasptarget')
    object_id = sim.spawn('ledge_bolt', (0.5, 0.0, 0.0))
    seen = {}

    def grid(s):
        image = s.render_hand_camera()
        c = s.config.hand_camera
        camera = PinholeCamera(
            *c.intrinsics(), c.width, c.height, image.camera_position, image.camera_rotation
        )
        return part_depth(image.depth, camera)

    def closed(s):
        seen['closed'] = grid(s)
        seen['up'] = rotation_up(s, object_id)

    def held(s):
        seen['held'] = grid(s)
        seen['tilt'] = math.degrees(math.acos(min(1.0, seen['up'] @ rotation_up(s, object_id))))

    InProcessTrial(sim, kinematics, object_id).run(
        0.5 + dx, 0.0, math.pi / 2, gripper_force=force, on_closed=closed, on_hold=held
    )
    sim.close()
    return grip_shift(seen['closed'], seen['held']), seen['tilt']


def rotation_up(sim, object_id):
    """The part's up axis in the table frame (ground truth, test only)."""
    from grasp_sim.cell_sim import rotation_matrix

    return rotation_matrix(sim.object_state(object_id)['orientation'])[:, 2]


def test_the_hand_camera_sees_a_part_turn_in_the_fingers():
    firm_shift, firm_tilt = grip_views(0.0232, 20.0)
    swung_shift, swung_tilt = grip_views(-0.06, 5.0)
    print(
        f'\ngrip view: firm {firm_shift * 1000:.2f} mm ({firm_tilt:.2f} deg), '
        f'swung {swung_shift * 1000:.2f} mm ({swung_tilt:.1f} deg)'
    )
    assert firm_tilt < 1.0 and firm_shift < 0.001
    assert swung_tilt > 10.0 and swung_shift > 0.005
