"""The simulated cell's physics, driven directly (no DDS): grasps succeed or fail for
the papers' reasons, the wrist sensor measures them, and a seed fixes everything.
Ground truth is used here to check the sensors; the learning loop never sees it."""

import contextlib
import copy
import math
import os

import numpy as np
import pybullet as pb
import pytest

from grasp_executor import grasp_plan
from grasp_executor.arm_kinematics import ArmKinematics, KinematicsError
from grasp_sim.cell_sim import PANDA_URDF, CellSim, SimConfig, SimError, sensor_noise
from grasp_sim.in_process_trial import InProcessTrial

CATALOG = os.path.join(os.path.dirname(__file__), '..', 'objects', 'catalog.yaml')
ACROSS_X = math.pi / 2  # fingers close along y: across a part lying along x


@pytest.fixture(scope='module')
def kinematics():
    return ArmKinematics(PANDA_URDF, 'panda_link0', 'panda_grasptarget')


def make_sim(**overrides):
    return CellSim(SimConfig(catalog_file=CATALOG, **overrides))


def trial(kinematics, name, dx=0.0, dy=0.0, yaw=ACROSS_X, seed=0, **grasp):
    sim = make_sim(seed=seed)
    object_id = sim.spawn(name, (0.5, 0.0, 0.0))
    record = InProcessTrial(sim, kinematics, object_id).run(0.5 + dx, dy, yaw, **grasp)
    truth = sim.object_state(object_id)
    sim.close()
    return record, truth


def lift_step(record):
    """Force and torque change, sensor frame: held (end of hold) minus free (above)."""
    s = record.phase_start
    free_f, free_t = record.mean_wrench(s['descend'] - 0.15, s['descend'])
    held_f, held_t = record.mean_wrench(s['hold'] + 0.3, s['lower'])
    return held_f - free_f, held_t - free_t


def test_grasp_at_the_centre_of_mass_lifts_a_ledge_and_the_force_steps_by_its_weight(kinematics):
    record, _ = trial(kinematics, 'ledge_3')
    held = record.held_state
    assert held['position'][2] > 0.05 and not held['touching_table'] and held['touching_gripper']
    force, _ = lift_step(record)
    weight = held['mass'] * 9.81
    assert force[2] == pytest.approx(weight, rel=0.10)  # z: the approach axis
    assert abs(force[0]) < 0.1 * weight and abs(force[1]) < 0.1 * weight


def gravity_torque_about_grasp_line(held, grasp_x):
    return held['mass'] * 9.81 * abs(held['center_of_mass'][0] - grasp_x)


def test_hold_torque_at_the_centre_of_area_matches_the_offset_of_the_centre_of_mass(kinematics):
    at_area, _ = trial(kinematics, 'ledge_bolt')
    _, torque = lift_step(at_area)
    expected = gravity_torque_about_grasp_line(at_area.held_state, 0.5)
    assert expected > 0.004  # N m: the offset is real
    assert abs(torque[1]) == pytest.approx(expected, rel=0.20)  # y: the gripper normal
    com_x = at_area.held_state['center_of_mass'][0]
    at_mass, _ = trial(kinematics, 'ledge_bolt', dx=com_x - 0.5)
    _, torque_at_mass = lift_step(at_mass)
    assert abs(torque_at_mass[1]) < 0.2 * expected
    assert not at_mass.held_state['touching_table']


def test_far_off_the_centre_of_mass_the_object_pivots_in_the_fingers(kinematics):
    record, _ = trial(kinematics, 'ledge_bolt', dx=-0.06, gripper_force=5.0)
    held = record.held_state
    pitch = pb.getEulerFromQuaternion(held['orientation'])[1]
    assert abs(pitch) > 0.3  # rad: it swung about the grasp line
    assert held['touching_gripper']


def test_a_grasp_line_that_misses_the_object_closes_on_nothing(kinematics):
    record, truth = trial(kinematics, 'ledge_3', dy=0.08)
    assert record.closed_gap < 0.005
    assert record.held_state['touching_table'] and record.held_state['position'][2] < 0.005
    force, _ = lift_step(record)
    assert abs(force[2]) < 0.01  # N: nothing was lifted
    assert np.linalg.norm(truth['position'][:2] - [0.5, 0.0]) < 0.002


def test_a_descent_onto_an_object_wider_than_the_opening_stops_and_backs_off(kinematics):
    record, truth = trial(kinematics, 'ledge_7', yaw=0.0)  # closing along its 175 mm
    assert 'contact' in record.aborted
    assert 'close' not in record.phase_start and 'done' in record.phase_start
    s = record.phase_start
    free_f, _ = record.mean_wrench(s['descend'] - 0.15, s['descend'])
    pushed = np.linalg.norm(record.force[record.times >= s['descend']] - free_f, axis=1)
    assert pushed.max() > 10.0  # N: the fingers met the ledge
    assert np.linalg.norm(truth['position'][:2] - [0.5, 0.0]) < 0.005  # not pushed away
    assert truth['position'][2] < 0.005
    assert record.joints[-1] == pytest.approx(
        record.joints[record.times < s['descend']][-1], abs=0.02
    )


def test_the_arm_reflex_stops_a_descent_nothing_else_guards(kinematics):
    sim = make_sim()
    object_id = sim.spawn('ledge_7', (0.5, 0.0, 0.0))
    record = InProcessTrial(sim, kinematics, object_id, contact_force=0.0).run(0.5, 0.0, 0.0)
    s = record.phase_start
    assert not record.aborted
    assert sim.reflexes and s['descend'] < sim.reflexes[0][0] < s['close']
    assert sim.reflexes[0][1] > sim.config.reflex_force
    sim.close()
    # out of the contact it stopped in (the hand still pressing): the way up is not stopped
    sim = make_sim()
    sim.spawn('ledge_7', (0.5, 0.0, 0.0))
    driver = InProcessTrial(sim, kinematics, contact_force=0.0)
    _, above, at, _ = grasp_plan.plan_grasp(
        kinematics, 0.5, 0.0, 0.0, 0.10, 0.002, 0.10, sim.arm_positions()
    )
    driver.move(above)
    driver.move(at)
    assert (
        len(sim.reflexes) == 1 and np.linalg.norm(sim.hand_contact_force()) > 1.0
    )  # stopped, pressing
    # a reflex is a fault: a simulator that pauses when idle steps on until the next motion
    assert sim.motion_planned()
    assert driver.move(above)
    assert not sim.motion_planned()
    assert len(sim.reflexes) == 1
    assert sim.arm_positions() == pytest.approx(above, abs=0.01)
    sim.close()
    quiet = make_sim()
    object_id = quiet.spawn('ledge_3', (0.5, 0.0, 0.0))
    InProcessTrial(quiet, kinematics, object_id).run(0.5, 0.0, ACROSS_X)  # a normal grasp and lift
    assert quiet.reflexes == []
    quiet.close()


def test_same_seed_same_commands_same_trajectories(kinematics):
    runs = [trial(kinematics, 'ledge_bolt', dx=0.01, seed=7, hold_time=0.3)[0] for _ in range(2)]
    assert np.array_equal(runs[0].joints, runs[1].joints)
    assert np.array_equal(runs[0].object_position, runs[1].object_position)
    assert np.array_equal(runs[0].force, runs[1].force)


def test_wrench_noise_and_bias_are_as_configured():
    sim = make_sim(
        ft_noise_force=0.01, ft_bias_force=(1.0, 0.0, 0.0), ft_bias_torque=(0.0, 0.0, 0.05)
    )
    samples = []
    for _ in range(960):
        sim.step()
        samples.append(np.concatenate(sim.wrench()))
    samples = np.array(samples[480:])
    sim.close()
    hand_weight = 9.81 * 1.01  # kg: Panda hand and fingers
    assert samples[:, 0].mean() == pytest.approx(1.0, abs=0.005)
    assert samples[:, 2].mean() == pytest.approx(hand_weight, rel=0.01)
    assert samples[:, 5].mean() == pytest.approx(0.05, abs=0.001)
    assert samples[:, 1].std() == pytest.approx(0.01, rel=0.15)


def test_wrench_in_floats_is_the_array_formula_to_the_bit():
    # the wrench is computed in Python floats (cheaper at every step); it must stay the
    # array formula's numbers exactly, or every trial's valuation would drift
    sim = make_sim(
        seed=11,
        ft_noise_force=0.02,
        ft_noise_torque=0.003,
        ft_bias_force=(0.3, -1.25, 2.0),
        ft_bias_torque=(0.01, 0.0, -0.07),
    )
    c = sim.config
    try:
        for _ in range(200):
            sim.step()
            draws = copy.deepcopy(sim._rng)
            reaction = np.array(pb.getJointState(sim.arm, sim._ft_joint, **sim._pb)[2])
            force, torque = sim.wrench()
            noise = draws.standard_normal(6)
            expected_force = (
                -reaction[:3] + np.array(c.ft_bias_force) + c.ft_noise_force * noise[:3]
            )
            expected_torque = (
                -reaction[3:] + np.array(c.ft_bias_torque) + c.ft_noise_torque * noise[3:]
            )
            assert force.tobytes() == expected_force.tobytes()
            assert torque.tobytes() == expected_torque.tobytes()
    finally:
        sim.close()


def test_sensor_noise_in_place_is_the_array_formula_to_the_bit():
    image = np.random.default_rng(2).integers(0, 256, (48, 64, 4), dtype=np.uint8)
    rgb = image[:, :, :3]  # a view, as the rendered RGBA's first three channels are
    for std in (2.0, 40.0):  # 40: many values clipped at 0 and 255
        got = sensor_noise(rgb, np.random.default_rng(5), std)
        noisy = rgb.astype(np.float32) + np.random.default_rng(5).normal(0, std, rgb.shape)
        assert got.dtype == np.uint8
        assert np.array_equal(got, np.clip(np.rint(noisy), 0, 255).astype(np.uint8))


def test_hand_camera_intrinsics_match_the_rendering(kinematics):
    sim = make_sim(
        hand_camera=__import__('grasp_sim.cell_sim', fromlist=['CameraConfig']).CameraConfig(
            noise_std=0
        )
    )
    object_id = sim.spawn('cube', (0.5, 0.02, 0.0))
    trial = InProcessTrial(sim, kinematics)
    from grasp_executor.grasp_plan import CameraMount

    position, rotation = CameraMount(
        sim.config.hand_camera_xyz, sim.config.hand_camera_rpy
    ).tool_pose_for_view(0.5, 0.0, 0.40, 0.0)
    trial.move(kinematics.inverse(position, rotation, sim.arm_positions()))
    image = sim.render_hand_camera()
    top = sim.object_state(object_id)['position'] + [0, 0, 0.025]
    camera = sim.config.hand_camera
    fx, fy, cx, cy = camera.intrinsics()
    local = image.camera_rotation.T @ (top - image.camera_position)
    u, v = cx + fx * local[0] / local[2], cy + fy * local[1] / local[2]
    table = np.array(sim.config.table_rgba[:3]) * 255
    mask = np.linalg.norm(image.rgb.astype(float) - table, axis=2) > 60
    rows, cols = np.nonzero(mask)
    sim.close()
    assert abs(cols.mean() - u) < 1.5 and abs(rows.mean() - v) < 1.5  # px
    assert image.depth[int(round(v)), int(round(u))] == pytest.approx(local[2], abs=0.003)


def test_cameras_leave_out_only_the_links_they_cannot_see(kinematics):
    """cull_unseen_links changes no pixel and no depth, at the view pose and in 20 random
    arm configurations, of the hand and the side camera; at the view pose the hand camera
    leaves out the links above the wrist."""
    from grasp_sim.cell_sim import CameraConfig

    sim = make_sim(
        hand_camera=CameraConfig(width=640, height=480, noise_std=0),
        side_camera=CameraConfig(noise_std=0),
    )
    sim.spawn('l_shape', (0.5, 0.02, 1.0))
    position, rotation = grasp_plan.CameraMount(
        sim.config.hand_camera_xyz, sim.config.hand_camera_rpy
    ).tool_pose_for_view(0.5, 0.02, 0.40, 0.0)
    InProcessTrial(sim, kinematics).move(
        kinematics.inverse(position, rotation, sim.arm_positions())
    )
    hand = sim.config.hand_camera
    assert {0, 1, 2} <= set(sim._unseen_arm_links(hand, *sim.hand_camera_pose()))
    rng = np.random.default_rng(4)
    limits = [sim.joint_limits[n][:2] for n in sim.config.arm_joints]
    left_out = 0
    for k in range(21):
        if k:
            for joint, (low, high) in zip(sim.arm_joints, limits, strict=True):
                pb.resetJointState(sim.arm, joint, rng.uniform(low, high), **sim._pb)
        for camera, pose in (
            (hand, sim.hand_camera_pose),
            (sim.config.side_camera, sim.side_camera_pose),
        ):
            left_out += len(sim._unseen_arm_links(camera, *pose()))
            images = []
            for cull in (True, False):
                sim.config.cull_unseen_links = cull
                images.append(sim._camera_image(camera, *pose()))
            culled, whole = images
            assert np.array_equal(culled.rgb, whole.rgb), (k, camera.width)
            assert np.array_equal(culled.depth, whole.depth), (k, camera.width)
    sim.close()
    assert left_out > 100  # of 42 renders, 11 links each


def test_bad_objects_get_clear_errors_and_the_sim_goes_on(tmp_path):
    sim = make_sim(object_dirs=(str(tmp_path),))
    broken = tmp_path / 'broken.urdf'
    broken.write_text(
        '<robot name="x"><link name="a"><visual><geometry><mesh filename="none.obj"/>'
        '</geometry></visual>'
    )
    outside = os.path.join(os.path.dirname(PANDA_URDF), 'panda.urdf')
    for name, message in (
        ('no_such_part', 'unknown object'),
        (outside, 'outside the allowed object directories'),
        (str(tmp_path / 'missing.urdf'), 'not found'),
        (str(broken), 'could not load'),
    ):
        with pytest.raises(SimError, match=message):
            sim.spawn(name)
    with pytest.raises(SimError, match="no object with id 'x_1'"):
        sim.remove('x_1')
    with pytest.raises(SimError, match='NaN'):
        sim.place(sim.spawn('cube'), (math.nan, 0.0, 0.0))
    before = sim.time
    sim.step()
    assert sim.time > before
    sim.close()


def test_unreachable_grasps_are_reported(kinematics):
    from grasp_executor.grasp_plan import plan_grasp

    with pytest.raises(KinematicsError, match='unreachable'):
        plan_grasp(kinematics, 1.5, 0.0, 0.0, 0.10, 0.012, 0.10, np.zeros(7))


def test_a_folded_arm_still_finds_a_reachable_pose(kinematics):
    # from this configuration (an arm left folded) ikpy's search alone ends 100+ mm away;
    # the restart from the middle of the joint ranges reaches the pose
    from grasp_executor.grasp_plan import tool_rotation

    folded = [0.81, -0.84, -2.72, -3.09, 1.86, 3.48, 0.63]
    target = ([0.5, 0.0, 0.1], tool_rotation(0.3))
    restarts, kinematics.restart_seeds = kinematics.restart_seeds, []
    try:
        with pytest.raises(KinematicsError, match='unreachable'):
            kinematics.inverse(*target, folded)
    finally:
        kinematics.restart_seeds = restarts
    reached = kinematics.forward(kinematics.inverse(*target, folded))[0]
    assert np.linalg.norm(reached - target[0]) < 0.002


def test_a_camera_view_takes_the_turn_nearer_the_arm(kinematics):
    # the view and the view turned by pi are the same image turned: the one the arm reaches
    # with less turning is taken (the other swept the hand through the table, measured: a
    # 9 s motion the arm's reflex stopped half-way)
    mount = grasp_plan.CameraMount((0.07, 0.0, -0.105), (0.0, 0.0, 0.0))
    seed = np.array(SimConfig().home_positions)
    q = grasp_plan.solve_view(kinematics, mount, 0.5, 0.05, 0.40, 0.3, seed)
    turned = grasp_plan.solve_view(kinematics, mount, 0.5, 0.05, 0.40, 0.3 + math.pi, seed)
    assert np.max(np.abs(q - turned)) < 1e-9  # the same choice either way round
    both = []
    for view_yaw in (0.3, 0.3 + math.pi):
        with contextlib.suppress(KinematicsError):
            both.append(
                kinematics.inverse(*mount.tool_pose_for_view(0.5, 0.05, 0.40, view_yaw), seed)
            )
    assert np.max(np.abs(q - seed)) == pytest.approx(min(np.max(np.abs(b - seed)) for b in both))


@pytest.mark.parametrize(
    'positions, velocities, reason',
    [
        ([[]], None, 'needs 7 positions'),  # killed the simulator's service thread before
        ([[0.0] * 6], None, 'needs 7 positions'),
        ([[math.nan] * 7], None, 'finite'),
        ([[0.0, -0.5, 0.0, -2.2, 0.0, 1.7, 0.785]], [[0.0] * 3], 'velocities'),
    ],
)
def test_malformed_trajectories_are_refused_and_the_arm_keeps_its_target(
    positions, velocities, reason
):
    sim = make_sim()
    try:
        before = sim.arm_positions()
        with pytest.raises(SimError, match=reason):
            sim.follow(list(sim.config.arm_joints), [1.0], positions, velocities)
        for _ in range(50):
            sim.step()
        assert np.allclose(sim.arm_positions(), before, atol=1e-3)
    finally:
        sim.close()
