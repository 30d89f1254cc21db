"""Vision accuracy against ground truth, on images the simulated hand camera renders of
catalog objects at random poses (ground truth only checks the result here)."""

import math
import os

import numpy as np
import pybullet as pb
import pytest
from ament_index_python.packages import get_package_share_directory

from grasp_common.angles import wrap_half_turn
from grasp_executor.arm_kinematics import ArmKinematics
from grasp_executor.grasp_plan import CameraMount, solve_view
from grasp_sim.cell_sim import PANDA_URDF, CellSim, SimConfig
from grasp_sim.footprint import TrueSilhouette
from grasp_sim.in_process_trial import InProcessTrial
from grasp_vision import medial_axis_tree, silhouette, visual_valuation
from grasp_vision.camera_model import PinholeCamera
from grasp_vision.grasp_features import compute

CATALOG = os.path.join(get_package_share_directory('grasp_sim'), 'objects', 'catalog.yaml')
FLAT = ['ledge_3', 'ledge_5', 'ledge_7', 'l_shape', 'l_shape_short', 't_shape', 'cube', 'nut']
ELONGATED = {'ledge_3', 'ledge_5', 'ledge_7', 'l_shape', 'l_shape_short', 't_shape', 'ledge_bolt'}


class Viewer:
    """A plain simulated cell whose hand camera looks down at an object."""

    def __init__(self, seed, noise_std=2.0):
        self.sim = CellSim(SimConfig(catalog_file=CATALOG, seed=seed))
        self.sim.config.hand_camera.noise_std = noise_std
        self.kinematics = ArmKinematics(PANDA_URDF, 'panda_link0', 'panda_grasptarget')
        self.driver = InProcessTrial(self.sim, self.kinematics)
        self.mount = CameraMount(self.sim.config.hand_camera_xyz, self.sim.config.hand_camera_rpy)

    def look(self, x, y, yaw=0.0, height=0.40):
        # as the executor's move_hand_camera: the view turned by pi if yaw is out of reach
        self.driver.move(
            solve_view(self.kinematics, self.mount, x, y, height, yaw, self.sim.arm_positions())
        )
        image = self.sim.render_hand_camera()
        fx, fy, cx, cy = self.sim.config.hand_camera.intrinsics()
        c = self.sim.config.hand_camera
        camera = PinholeCamera(
            fx, fy, cx, cy, c.width, c.height, image.camera_position, image.camera_rotation
        )
        return silhouette.extract(image.rgb, image.depth, camera)

    def observe(self, x, y, yaw=0.0, second_view_area=3.0e-5):
        """The supervisor's procedure: look, and look again from over the tall parts when
        the vision reports the object hidden behind them, the image turned along the
        object's axis so that it fits. Returns (first, final) views."""
        first = self.look(x, y, yaw)
        if first.view_point is not None and first.occluded_area > second_view_area:
            return first, self.look(*first.view_point, first.axis_angle)
        return first, first

    def truth(self, object_id):
        state = self.sim.object_state(object_id)
        yaw = pb.getEulerFromQuaternion(state['orientation'])[2]
        name = self.sim.objects[object_id].name
        return TrueSilhouette(
            self.sim.catalog[name], state['position'][0], state['position'][1], yaw
        )


@pytest.mark.slow
def test_centre_axis_and_grasp_length_against_ground_truth():
    viewer = Viewer(seed=11)
    rows, first_errors = [], []
    for name in FLAT + ['ledge_bolt']:
        object_id = viewer.sim.spawn(name)
        for _ in range(6):
            viewer.sim.place(object_id)
            for _ in range(60):
                viewer.sim.step()
            truth = viewer.truth(object_id)
            first, seen = viewer.observe(
                *truth.centroid, yaw=float(np.random.default_rng(len(rows)).uniform(-1, 1))
            )
            assert seen.status == silhouette.STATUS_OK, (name, seen.message)
            # only the bolt standing 38 mm above the ledge hides part of the object
            assert (first is not seen) == (name == 'ledge_bolt'), (name, first.occluded_area)
            first_errors.append(float(np.linalg.norm(first.centroid - truth.centroid)))
            centre_error = float(np.linalg.norm(seen.centroid - truth.centroid))
            axis_error = abs(wrap_half_turn(seen.axis_angle - truth.axis_angle))
            across = truth.axis_angle + math.pi / 2
            true_length = truth.chord(truth.centroid, across)
            length = compute(
                seen.contour, seen.centroid, seen.major_length, truth.centroid, across, 0.3
            ).length
            rows.append(
                (
                    name,
                    centre_error,
                    axis_error,
                    abs(length - true_length) if true_length else None,
                )
            )
        viewer.sim.remove(object_id)
    viewer.sim.close()
    centre = np.array([r[1] for r in rows]) * 1000
    axis = np.degrees([r[2] for r in rows if r[0] in ELONGATED])
    lengths = np.array([r[3] for r in rows if r[3] is not None and r[0] in ELONGATED]) * 1000
    bolt = np.array([r[1] for r in rows if r[0] == 'ledge_bolt']) * 1000
    print(f'\n{len(rows)} images (640x480, 0.40 m above the object, noise 2 grey levels):')
    first_bolt = (
        np.array([e for e, r in zip(first_errors, rows, strict=True) if r[0] == 'ledge_bolt'])
        * 1000
    )
    print(
        f'  centre of area, all parts   : mean {centre.mean():.2f} mm, worst {centre.max():.2f} mm'
    )
    print(
        f'  centre of area, ledge_bolt  : mean {bolt.mean():.2f} mm, worst {bolt.max():.2f} mm '
        'from over the '
        f'bolt; {first_bolt.mean():.2f} / {first_bolt.max():.2f} mm from over the centre (bolt '
        'hides the ledge end)'
    )
    print(
        f'  least-inertia axis          : mean {axis.mean():.3f} deg, worst {axis.max():.3f} deg'
    )
    print(
        f'  L across the centre of area : mean {lengths.mean():.2f} mm, worst '
        f'{lengths.max():.2f} mm'
    )
    assert len(rows) >= 50
    assert centre.max() <= 1.0 and axis.max() <= 1.0 and lengths.max() <= 2.0


def test_trees_of_one_object_are_far_closer_than_trees_of_different_objects():
    viewer = Viewer(seed=5, noise_std=4.0)
    names = ['ledge_3', 'ledge_7', 'l_shape', 't_shape']
    trees = []
    for name in names:
        object_id = viewer.sim.spawn(name)
        for _ in range(10):
            x, y, _ = viewer.sim.place(object_id)
            for _ in range(60):
                viewer.sim.step()
            seen = viewer.look(x, y)
            trees.append((name, medial_axis_tree.medial_axis_tree(seen)))
        viewer.sim.remove(object_id)
    viewer.sim.close()
    d = (
        np.array([[medial_axis_tree.edit_distance(a, b) for _, b in trees] for _, a in trees])
        * 1000
    )
    labels = np.array([n for n, _ in trees])
    same = labels[:, None] == labels[None, :]
    print('\nmean tree edit distance (mm) between the 10 poses of each object:')
    print('            ' + ' '.join(f'{n:>9s}' for n in names))
    for a in names:
        cells = [d[np.ix_(labels == a, labels == b)].mean() for b in names]
        print(f'  {a:9s} ' + ' '.join(f'{c:9.1f}' for c in cells))
    blocks = np.array([[d[np.ix_(labels == a, labels == b)].mean() for b in names] for a in names])
    print(
        f'  same object: worst pair {d[same].max():.1f} mm; different objects: nearest pair '
        f'{d[~same].min():.1f} mm'
    )
    assert d[same].max() < d[~same].min()
    assert np.diag(blocks).max() < 0.25 * blocks[~np.eye(len(names), dtype=bool)].min()


def test_theta_diff_and_d_diff_recover_a_known_rotation_and_shift():
    viewer = Viewer(seed=2)
    object_id = viewer.sim.spawn('ledge_5', (0.52, 0.01, 0.3))
    before = viewer.look(0.52, 0.01)
    truth_before = viewer.truth(object_id)
    viewer.sim.place(object_id, (0.527, 0.006, 0.3 + math.radians(12)))
    for _ in range(60):
        viewer.sim.step()
    after = viewer.look(0.52, 0.01)
    truth_after = viewer.truth(object_id)
    viewer.sim.close()
    true_rotation = visual_valuation.theta_diff(truth_before.axis_angle, truth_after.axis_angle)
    true_shift = visual_valuation.d_diff(truth_before.centroid, truth_after.centroid)
    measured_rotation = visual_valuation.theta_diff(before.axis_angle, after.axis_angle)
    measured_shift = visual_valuation.d_diff(before.centroid, after.centroid)
    print(
        f'\nTheta_diff {math.degrees(measured_rotation):.3f} deg (true '
        f'{math.degrees(true_rotation):.3f}), '
        f'D_diff {measured_shift * 1000:.3f} mm (true {true_shift * 1000:.3f})'
    )
    assert true_rotation == pytest.approx(math.radians(12), abs=math.radians(0.2))
    assert abs(measured_rotation - true_rotation) < math.radians(1.0)
    assert abs(measured_shift - true_shift) < 0.001


def test_the_axis_points_to_the_same_end_of_the_object_whatever_its_pose():
    """A canonical direction of the axis: the learners' object frame must not flip with
    the pose (ledge_bolt: towards the bolt, seen in depth; l_shape: from the bounding-box
    centre to the centre of area, as in Zhang & Roessler's cell)."""
    viewer = Viewer(seed=4)
    for name in ('ledge_bolt', 'l_shape'):
        object_id = viewer.sim.spawn(name)
        directions = []
        for yaw in (0.3, 0.3 + math.pi, -1.2, -1.2 + math.pi):
            viewer.sim.place(object_id, (0.5, 0.0, yaw))
            for _ in range(60):
                viewer.sim.step()
            truth = viewer.truth(object_id)
            _, seen = viewer.observe(*truth.centroid, yaw=0.0)
            # the seen direction in the object's own frame: the same for every pose
            directions.append(math.remainder(seen.axis_angle - yaw, 2 * math.pi))
        viewer.sim.remove(object_id)
        spread = max(abs(math.remainder(d - directions[0], 2 * math.pi)) for d in directions)
        print(f'{name}: axis direction in the object frame {np.degrees(directions).round(2)} deg')
        assert spread < math.radians(2.0), (name, directions)
        if name == 'ledge_bolt':  # the bolt stands at +x of the object's frame
            assert abs(directions[0]) < math.radians(2.0)
    viewer.sim.close()


def test_a_ledge_under_tall_parts_is_seen_whole(tmp_path):
    """Two cubes standing on a 4-hole ledge cover most of the view: the silhouette is the
    whole part, not one cube or the other from one look to the next."""
    from grasp_sim import catalog

    data = {
        'materials': {
            'plastic': {'density': 1050.0, 'lateral_friction': 0.4, 'spinning_friction': 0.001}
        },
        'ledge': {'pitch': 0.025, 'width': 0.022, 'thickness': 0.010, 'hole': 0.012},
        'objects': {
            'ledge_cubes': {
                'parts': [
                    {'type': 'ledge', 'holes': 4, 'material': 'plastic'},
                    *(
                        {
                            'type': 'box',
                            'size': [0.025, 0.025, 0.025],
                            'xyz': [x, 0, 0.0225],
                            'material': 'plastic',
                        }
                        for x in (-0.0125, 0.0375)
                    ),
                ]
            }
        },
    }
    obj = catalog.parse(data)['ledge_cubes']
    path = tmp_path / 'ledge_cubes.urdf'
    path.write_text(catalog.object_urdf(obj))
    viewer = Viewer(seed=3)
    viewer.sim.object_dirs.append(str(tmp_path))
    try:
        viewer.sim.spawn(str(path), (0.52, 0.02, 0.4))
        for _ in range(100):
            viewer.sim.step()
        # centred over the part as the supervisor looks, at three yaws
        views = [
            viewer.look(0.52, 0.02),
            viewer.look(0.522, 0.021, 0.5),
            viewer.look(0.52, 0.02, -1.0),
        ]
        for seen in views:
            assert seen.status == silhouette.STATUS_OK
            # the ledge's footprint, 100 x 22 mm (its holes filled), not a 25 mm cube
            assert seen.major_length == pytest.approx(0.100, abs=0.003)
            assert seen.area == pytest.approx(0.100 * 0.022, rel=0.1)
        centres = np.array([s.centroid for s in views])
        assert np.ptp(centres, axis=0).max() < 0.001
    finally:
        viewer.sim.close()
