"""The cell in one process, for experiments over many seeds. No rclpy.

The same pieces as the node graph -- the pybullet cell (``CellSim``, driven through a
grasp trial by ``InProcessTrial``), hand-camera images, the vision (``silhouette``,
``grasp_features``, ``medial_axis_tree``), the self-valuation (``valuation``), the
persistent learners and Algorithm 1 (``supervisor_core.learn_grasp``) -- called directly
instead of over DDS, so that a trial costs about a third of the wall time. The learning
loop still sees only images and the wrist wrench; the simulator's ground truth is read
only by :meth:`InProcessCell.truth`, for reports.
"""

import dataclasses
import functools
import math
import os
import types

import numpy as np
from ament_index_python.packages import get_package_share_directory

from grasp_common.store import Store
from grasp_executor.arm_kinematics import ArmKinematics, KinematicsError
from grasp_executor.grasp_plan import CameraMount, solve_view
from grasp_learner import supervisor_core as core
from grasp_learner import valuation as valuation_core
from grasp_learner.learner_core import ORIENTATION, POSITION, PersistentLearner
from grasp_sim.cell_sim import PANDA_URDF, CellSim, SimConfig
from grasp_sim.in_process_trial import InProcessTrial
from grasp_similarity.library import TreeLibrary
from grasp_vision import grip_view, hold_view, medial_axis_tree, silhouette
from grasp_vision.camera_model import PinholeCamera
from grasp_vision.grasp_features import compute
from grasp_vision.side_view import held_object_min_height, side_view_grade

PHASES = {
    'move_above': valuation_core.MOVE_ABOVE,
    'descend': valuation_core.DESCEND,
    'close': valuation_core.CLOSE,
    'lift': valuation_core.LIFT,
    'hold': valuation_core.HOLD,
    'lower': valuation_core.LOWER,
}


def rendered_camera(config, image):
    """The pinhole model of a camera (`config`: its intrinsics and size) at the pose the
    simulator rendered `image` from."""
    return PinholeCamera(
        *config.intrinsics(),
        config.width,
        config.height,
        image.camera_position,
        image.camera_rotation,
    )


class Observation:
    """A silhouette dressed as grasp_msgs/ObjectObservation for supervisor_core."""

    def __init__(self, seen):
        self.silhouette = seen
        self.status = seen.status
        self.centroid = types.SimpleNamespace(
            x=float(seen.centroid[0]), y=float(seen.centroid[1]), z=float(seen.top_height)
        )
        self.axis_angle = float(seen.axis_angle)
        self.occluded_area = float(seen.occluded_area)
        self.has_view_point = seen.view_point is not None
        vp = seen.view_point if self.has_view_point else (0.0, 0.0)
        self.view_point = types.SimpleNamespace(x=float(vp[0]), y=float(vp[1]))

    def pose(self):
        """``(centre, axis, minor / major extent)`` as the valuation takes it."""
        s = self.silhouette
        return (
            (self.centroid.x, self.centroid.y),
            self.axis_angle,
            s.minor_length / s.major_length if s.major_length > 0 else 1.0,
        )

    @functools.cached_property
    def tree(self):
        """The medial-axis tree (computed once, when first asked for)."""
        return medial_axis_tree.medial_axis_tree(self.silhouette)


class InProcessCell:
    """Algorithm 1's ``cell`` (see supervisor_core.learn_grasp) in-process."""

    def __init__(
        self,
        store_path,
        seed=0,
        catalog_file=None,
        settings=None,
        algorithm=None,
        learner_configs=None,
        d_min=0.015,
        d_max=0.075,
        object_dirs=(),
    ):
        catalog_file = catalog_file or os.path.join(
            get_package_share_directory('grasp_sim'), 'objects', 'catalog.yaml'
        )
        self.sim = CellSim(
            SimConfig(catalog_file=catalog_file, seed=seed, object_dirs=tuple(object_dirs))
        )
        self.kinematics = ArmKinematics(PANDA_URDF, 'panda_link0', 'panda_grasptarget')
        self.driver = InProcessTrial(self.sim, self.kinematics)
        self.mount = CameraMount(self.sim.config.hand_camera_xyz, self.sim.config.hand_camera_rpy)
        self.settings = settings or core.TrialSettings()
        self.algorithm = algorithm or core.AlgorithmParameters()
        self.store = Store(store_path)
        self.seed = seed
        self.configs = learner_configs or {}
        self.learners = {}
        self.library = TreeLibrary('edit', d_min, d_max)
        for name, parent, length, learner_id in self.store.objects():
            self.library.add(name, (parent, length), learner_id)
        self.object_id = None
        self.trials = 0
        self.view_offset = (0.0, 0.0)
        self.on_step = None  # callback(outcome, kind, penalty)
        self.grade_trials = False  # grade every trial from the side camera (Kamon)
        self.side_view_stability = (
            False  # and let that grade decide stability too (hybrid; needs grade_trials)
        )
        self.trial_log = []  # one dict per trial while grade_trials

    # ------------------------------------------------------------ the object
    def present(self, name, pose=None):
        """Put catalog object ``name`` on the table (random pose unless given)."""
        if self.object_id is not None:
            self.sim.remove(self.object_id)
        self.object_id = self.sim.spawn(name, pose)
        self.driver.object_id = self.object_id
        for _ in range(100):
            self.sim.step()
        self.view_offset = (0.0, 0.0)
        return self.object_id

    def place(self, rng=None):
        """Put the object at a new random pose (drawn from ``rng`` if given, so that two
        runs can share their poses) and let it settle."""
        c = self.sim.config
        pose = (
            None
            if rng is None
            else (
                float(rng.uniform(*c.spawn_x)),
                float(rng.uniform(*c.spawn_y)),
                float(rng.uniform(-math.pi, math.pi)),
            )
        )
        self.sim.place(self.object_id, pose)
        for _ in range(100):
            self.sim.step()
        self.view_offset = (0.0, 0.0)

    def place_at(self, pose):
        """Put the object back at ``(x, y, yaw)`` and let it settle."""
        self.sim.place(self.object_id, pose)
        for _ in range(100):
            self.sim.step()
        self.view_offset = (0.0, 0.0)

    def truth(self):
        """Ground truth of the object (reports only): the simulator's object state."""
        return self.sim.object_state(self.object_id)

    # ------------------------------------------------------------ sensors
    def look(self, x, y, yaw, height=None):
        """Centre the hand camera over (x, y), image, vision: an :class:`Observation`."""
        try:
            q = solve_view(
                self.kinematics,
                self.mount,
                x,
                y,
                height or self.settings.view_height,
                yaw,
                self.sim.arm_positions(),
            )
        except KinematicsError as error:
            raise RuntimeError(f'camera view unreachable: {error}') from None
        self.driver.move(q)
        missed = float(np.max(np.abs(self.sim.arm_positions() - np.asarray(q))))
        if missed > 0.02:  # the arm's reflex stopped it on the way: no image from a wrong pose
            raise RuntimeError(
                f'camera move stopped {missed:.2f} rad short (the arm met something)'
            )
        image = self.sim.render_hand_camera()
        camera = rendered_camera(self.sim.config.hand_camera, image)
        seen = silhouette.extract(image.rgb, image.depth, camera)
        if not seen.ok:
            raise RuntimeError(f'vision: {seen.message}')
        return Observation(seen)

    def first_look(self):
        x, y, height = self.settings.search_view
        obs = self.look(x, y, 0.0, height)
        return self.observe(obs)

    def observe(self, obs):
        seen, self.view_offset = core.observe(
            self.look, obs, self.view_offset, self.settings.second_view_area
        )
        return seen

    def initial_grasp(self, obs):
        s, tree = obs.silhouette, obs.tree
        return core.initial_grasp(
            (obs.centroid.x, obs.centroid.y), obs.axis_angle, s.contour, tree.position, tree.parent
        )

    def features(self, grasp, obs):
        x, y, yaw = grasp.in_table((obs.centroid.x, obs.centroid.y), obs.axis_angle)
        s = obs.silhouette
        f = compute(s.contour, s.centroid, s.major_length, (x, y), yaw, self.settings.max_opening)
        return types.SimpleNamespace(
            length=f.length,
            theta1=f.theta[0],
            theta2=f.theta[1],
            theta3=f.theta[2],
            theta4=f.theta[3],
            distance=f.distance,
            fingers_clear=f.fingers_clear,
            raw=f,
        )

    # ------------------------------------------------------------ learners
    def learner(self, kind, learner_id):
        key = 'orientation' if kind == 'orientation' else learner_id
        if key not in self.learners:
            self.learners[key] = PersistentLearner(
                self.store,
                key,
                ORIENTATION if kind == 'orientation' else POSITION,
                self.configs.get(kind),
                seed=self.seed,
            )
        return self.learners[key]

    def create_position_learner(self, learner_id, copy_from=''):
        """A fresh position learner or a copy of ``copy_from``; one that exists is kept."""
        if copy_from and learner_id not in self.store.learner_ids(POSITION):
            self.learners[learner_id] = self.learner('position', copy_from).copy_to(learner_id)
        return self.learner('position', learner_id)

    def choose_position_learner(self, name, obs):
        """The similarity decision (as the supervisor makes it): (learner id, match)."""
        tree = obs.tree
        match = self.library.nearest((tree.parent, tree.length))
        learner_id = core.position_learner_for(
            name,
            match.found,
            match.decision,
            match.learner_id,
            self.create_position_learner,
            self.algorithm.shared_position_learner,
        )
        return learner_id, match

    def remember(self, name, obs, learner_id):
        """Store the object in the library (after learning, as the supervisor does)."""
        tree = obs.tree
        self.library.add(name, (tree.parent, tree.length), learner_id)
        self.store.save_object(name, tree.parent, tree.length, learner_id)

    def select(self, kind, learner_id, state):
        return self.learner(kind, learner_id).select(state)[0]

    def learn(self, kind, learner_id, transition):
        self.learner(kind, learner_id).learn(*transition)

    def learn_trail(self, kind, learner_id, first_state, actions, final_reward):
        self.learner(kind, learner_id).learn_trail(first_state, actions, final_reward)

    # ------------------------------------------------------------ a trial
    def trial(self, grasp, obs, kind, episode, step):
        s = self.settings
        x, y, yaw = grasp.in_table((obs.centroid.x, obs.centroid.y), obs.axis_angle)
        grasp_height = max(0.006, 0.5 * obs.centroid.z + s.grasp_offset)
        side, held, grip = {}, {}, {}
        # ground truth for the trial log only: the true centre of mass before the trial
        com = self.truth()['center_of_mass'] if self.grade_trials else None

        def on_closed(sim):
            if self.algorithm.grip_view:
                grip['closed'] = self.grip_grid()

        def on_hold(sim):
            if self.grade_trials:
                side.update(self.side_view())
            if self.algorithm.hold_view:
                held.update(self.hold_view())
            if self.algorithm.grip_view:
                grip['held'] = self.grip_grid()

        record = self.driver.run(
            x,
            y,
            yaw,
            approach_height=s.approach_height,
            grasp_height=grasp_height,
            gripper_force=s.gripper_force,
            lift_height=s.approach_height,
            hold_time=s.hold_time,
            opening=s.max_opening,
            on_hold=on_hold,
            on_closed=on_closed,
        )
        self.trials += 1
        phases = {PHASES[k]: t for k, t in record.phase_start.items() if k in PHASES}
        after, lost = None, None
        try:
            after = self.observe(obs)
        except (
            RuntimeError
        ) as error:  # the trial is still valued and logged, then the error goes on
            lost = error
        v = valuation_core.valuate(
            record.times,
            record.force,
            record.torque,
            phases,
            obs.pose(),
            None if after is None else after.pose(),
        )
        torque = core.position_torque(
            v.hold_torque, record.executed_yaw, obs.axis_angle + grasp.direction
        )
        grade = side_view_grade(side['min_height'], grasp_height, v.stable) if side else 0.0
        hang = (
            hold_view.hang(held['min_height'], s.approach_height - grasp_height)
            if held.get('visible')
            else None
        )
        if self.algorithm.hold_view:
            v = valuation_core.with_hold_view(v, hang, self.algorithm.hang_tolerance)
        shift = (
            grip_view.grip_shift(grip['closed'], grip['held'])
            if 'closed' in grip and 'held' in grip
            else None
        )
        if self.algorithm.grip_view:
            v = valuation_core.with_grip_view(v, shift, self.algorithm.grip_shift_tolerance)
        if self.grade_trials:
            # a trial stopped on the descent never held anything: no side view, grade 0
            self.trial_log.append(
                dict(
                    kind=kind,
                    x=x,
                    y=y,
                    yaw=yaw,
                    stable=v.stable,
                    torque=torque,
                    local=v.stable
                    and v.orientation_penalty > -self.algorithm.orientation_tolerance,
                    min_height=side.get('min_height', float('nan')),
                    hang=float('nan') if hang is None else hang,
                    grip_shift=float('nan') if shift is None else shift,
                    aborted=record.aborted,
                    grade=grade,
                    com_line_truth_mm=1000 * core.distance_from_line(com, x, y, yaw),
                    **_truth_of(record),
                )
            )
            if self.side_view_stability:
                v = valuation_core.with_side_view(v, grade)
        if lost is not None:
            raise lost
        return v, after, torque

    def side_view(self):
        """The side camera's minimal height of what hangs from the tool (pixels only; the
        tool pose from the arm's kinematics)."""
        image = self.sim.render_side_camera()
        camera = rendered_camera(self.sim.config.side_camera, image)
        tool = self.kinematics.forward(self.sim.arm_positions())[0]
        visible, min_height = held_object_min_height(image.depth, camera, tool)
        return {'visible': visible, 'min_height': min_height}

    def hold_view(self):
        """The hand camera's lowest point of what hangs from the hand (pixels only; the
        camera's pose as the simulator renders it, as hand_camera/pose gives it)."""
        image = self.sim.render_hand_camera()
        camera = rendered_camera(self.sim.config.hand_camera, image)
        visible, min_height = hold_view.held_part_min_height(image.depth, camera)
        return {'visible': visible, 'min_height': min_height}

    def grip_grid(self):
        """The hand camera's grid of what is above the table (``grip_view.part_depth``)."""
        image = self.sim.render_hand_camera()
        camera = rendered_camera(self.sim.config.hand_camera, image)
        return grip_view.part_depth(image.depth, camera)

    def report(self, out, kind, penalty):
        if self.on_step is not None:
            self.on_step(out, kind, penalty)

    def cancelled(self):
        return False

    # ------------------------------------------------------------ Algorithm 1
    def learn_grasp(
        self, learner_id, steps_max=None, grasp=None, similarity=False, try_first=False, obs=None
    ):
        """Algorithm 1 on the object on the table (seen in ``obs``, or looked at first).
        With ``similarity``, ``learner_id`` is the object's name and the library picks the
        position learner (returned as ``outcome.learner_id``, with ``outcome.match``), and
        stores the object after.

        The goal starts from ``grasp`` if given (tried as it is first with ``try_first``),
        else from the object's learned grasp when it has one (``start_from_learned``: tried
        first), else from the initial grasp; the goal's best grasp that held becomes the
        object's learned grasp."""
        params = dataclasses.replace(
            self.algorithm, steps_max=steps_max or self.algorithm.steps_max
        )
        obs = obs or self.first_look()
        name, match = learner_id, None
        if similarity:
            learner_id, match = self.choose_position_learner(name, obs)
        known = (
            self.store.load_grasp(name) if params.start_from_learned and grasp is None else None
        )
        if known is not None:
            grasp, try_first = core.grasp_from_record(known), True
        out = core.learn_grasp(self, obs, learner_id, params, grasp, try_first=try_first)
        out.learner_id, out.match, out.known = learner_id, match, known is not None
        record = core.learned_grasp_record(out.best)
        if record is not None:
            self.store.save_grasp(name, record)
        if similarity:
            self.remember(name, obs, learner_id)
        return out

    def grasp_learned(self, name, obs=None):
        """Grasp object ``name`` once with what was learned, without exploring: its learned
        grasp, or the initial grasp when it has none; ``(valuation, grasp, known)``."""
        obs = obs or self.first_look()
        known = self.store.load_grasp(name)
        grasp = core.grasp_from_record(known) if known else self.initial_grasp(obs)
        valuation, _, _ = self.trial(grasp, obs, 'learned', 0, 0)
        return valuation, grasp, known is not None

    def close(self):
        self.store.close()
        self.sim.close()


def _z_axis(quaternion):
    x, y, z, w = quaternion
    return np.array([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])


def _truth_of(record):
    """Ground truth of a trial, for the evaluation only: whether the object hung in the
    fingers clear of the table at the end of the hold, how far it tilted there (the angle
    of its up axis against the one it had on the table before the trial), and how far it
    moved and turned on the table between the trial's start and end."""
    held = record.held_state
    tilt = float('nan')
    if held:
        up = float(np.dot(_z_axis(record.object_orientation[0]), _z_axis(held['orientation'])))
        tilt = math.degrees(math.acos(max(-1.0, min(1.0, up))))
    start, end = record.object_position[0], record.object_position[-1]
    turn = 2 * math.degrees(
        math.acos(
            min(
                1.0,
                abs(float(np.dot(record.object_orientation[0], record.object_orientation[-1]))),
            )
        )
    )
    return dict(
        held_truth=bool(held and held['touching_gripper'] and not held['touching_table']),
        tilt_truth_deg=tilt,
        moved_truth_mm=1000 * float(np.hypot(*(end[:2] - start[:2]))),
        turned_truth_deg=turn,
    )


def grasp_error(cell, out):
    """Distances (m) of a learned grasp point from the seen centre of area and from the
    true centre of mass (ground truth, for reports)."""
    o = out.observation
    x, y, _ = out.grasp.in_table((o.centroid.x, o.centroid.y), o.axis_angle)
    com = cell.truth()['center_of_mass']
    return math.hypot(x - o.centroid.x, y - o.centroid.y), math.hypot(x - com[0], y - com[1])
