"""When the simulator may pause (cell_sim.IdleWatch, the sim node's pause_when_idle): only
after pause_after s of sim time with no command and nothing moving, judged by displacement;
and the world coordinates it is judged on (CellSim.rest_state, motion_planned)."""

import math
import os

import numpy as np

from grasp_sim.cell_sim import CellSim, IdleWatch, SimConfig

CATALOG = os.path.join(os.path.dirname(__file__), '..', 'objects', 'catalog.yaml')
DT = 1.0 / 480


def first_pause(watch, quiet, states, dt=DT):
    """The sim time of the first update that allows a pause, or None."""
    for k, (q, state) in enumerate(zip(quiet, states, strict=True)):
        if watch.update(k * dt, q, lambda s=state: s):
            return k * dt
    return None


def test_a_world_at_rest_pauses_after_pause_after_and_not_before():
    steps = 480
    at = first_pause(IdleWatch(0.3), [True] * steps, [[0.1, 0.2]] * steps)
    assert at is not None and math.isclose(at, 0.3, abs_tol=DT)


def test_zero_never_pauses():
    assert first_pause(IdleWatch(0.0), [True] * 960, [[0.0]] * 960) is None


def test_a_command_or_a_motion_restarts_the_wait():
    steps = 480
    quiet = [True] * steps
    quiet[100] = False  # a command at 100 / 480 s
    at = first_pause(IdleWatch(0.3), quiet, [[0.0]] * steps)
    assert math.isclose(at, 101 * DT + 0.3, abs_tol=DT)
    # a coordinate creeping 1 mm/s moves more than the tolerance within 0.3 s
    creeping = [[1e-3 * k * DT] for k in range(steps)]
    assert first_pause(IdleWatch(0.3, tolerance=1e-4), [True] * steps, creeping) is None
    # below the tolerance it counts as rest
    settling = [[1e-7 * k] for k in range(steps)]
    assert first_pause(IdleWatch(0.3, tolerance=1e-4), [True] * steps, settling) is not None


def test_an_object_spawned_or_removed_is_a_change_of_state():
    watch = IdleWatch(0.1)
    for k in range(47):
        assert not watch.update(k * DT, True, lambda: [0.0, 0.0])
    assert not watch.update(47 * DT, True, lambda: [0.0, 0.0, 1.0])  # a new object's pose
    assert watch.quiet_since == 47 * DT


def test_rest_state_holds_the_joints_and_every_objects_pose_and_motion_planned_the_arm():
    sim = CellSim(SimConfig(catalog_file=CATALOG))
    try:
        joints = len(sim.arm_joints) + len(sim.finger_joints)
        assert len(sim.rest_state()) == joints
        object_id = sim.spawn('ledge_3', (0.5, 0.0, 0.0))
        state = np.array(sim.rest_state())
        assert len(state) == joints + 7
        sim.place(object_id, (0.55, 0.0, 0.0))  # 50 mm along x
        moved = np.array(sim.rest_state()) - state
        assert abs(moved[joints] - 0.05) < 0.005 and np.allclose(moved[:joints], 0.0)
        assert not sim.motion_planned()
        q = sim.arm_positions()
        sim.follow(sim.config.arm_joints, [0.2], [list(q + 0.02)])
        assert sim.motion_planned()
        while sim.motion_planned():
            sim.step()
        assert abs(sim.time - 0.2) < 2 * DT
        assert np.max(np.abs(np.array(sim.rest_state())[: len(q)] - state[: len(q)])) > 0.01
    finally:
        sim.close()


def test_the_watch_past_a_motions_end_counts_only_while_the_arm_has_not_arrived():
    sim = CellSim(SimConfig(catalog_file=CATALOG))
    try:
        q = sim.arm_positions()
        sim.follow(sim.config.arm_joints, [0.2], [list(q + 0.02)])
        while sim.motion_planned():
            sim.step()
        # at the planned end the arm still trails its last point by about 0.2 mrad
        assert sim.motion_planned(0.4)  # wherever it stands
        assert sim.motion_planned(0.4, tolerance=1e-6)  # it never comes this close
        while sim.motion_planned(0.4, tolerance=5e-5):
            sim.step()
        arrived = sim.time
        assert 0.2 + DT < arrived < 0.6 - 2 * DT  # it arrived within the watch
        assert np.max(np.abs(sim.arm_positions() - (q + 0.02))) <= 5e-5
        assert sim.motion_planned(0.4)  # without a tolerance the whole watch counts
        while sim.motion_planned(0.4):
            sim.step()
        assert abs(sim.time - 0.6) < 2 * DT

        # an arm held short of its goal (an empty trajectory stops it where it is): the
        # whole watch counts, whatever the tolerance
        start = sim.time
        q = sim.arm_positions()
        sim.follow(sim.config.arm_joints, [0.3], [list(q + 0.3)])
        for _ in range(48):  # 0.1 s
            sim.step()
        sim.stop()
        while sim.motion_planned(0.4, tolerance=0.01):
            sim.step()
        assert abs(sim.time - (start + 0.7)) < 2 * DT
    finally:
        sim.close()
