"""grasp_supervisor: the learn_grasp action (grasp_msgs/LearnGrasp), Zhang & Roessler's
Algorithm 1 over the cell's nodes -- or, by the ``strategy`` parameter (or the goal's
``strategy``), one trial of Kamon, Flash & Edelman's scheme (``kamon``: the kamon_learner
node chooses the candidate and learns from the grade), of their S3 heuristic alone
(``heuristic``, also from kamon_learner) or across the centre of area (``centroid``),
graded from the side camera.

Each step is one trial: look at the object (move_hand_camera + hand_camera/trigger ->
vision/observation), compute the grasp features (vision/compute_grasp_features), ask a
learner for an action, execute the grasp (execute_grasp), look again, wait for the
valuation (self_valuation/valuation), and teach the learner the transition. Orientation
episodes run until the grip is locally optimal (the object did not move: orientation
penalty above -orientation_tolerance) or orientation_steps; position episodes until the
hold torque is under torque_threshold (globally optimal) or position_steps; the two
alternate until optimal or steps_max. Every trial is written to the store.
"""

import dataclasses
import math
import threading
import time

import numpy as np
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.node import Node
from std_srvs.srv import Trigger

from grasp_common import node_main, parameters
from grasp_common.action_client import SafeActionClient, first_answer
from grasp_common.parameters import Parameter
from grasp_common.stamps import seconds
from grasp_common.store import STORE_URL, Store, default_store_url
from grasp_learner.strategies import STRATEGIES, SUCCESS_GRADE
from grasp_learner.supervisor_core import (
    HAND_ON,
    AlgorithmParameters,
    ObjectGrasp,
    TrialSettings,
    grasp_from_record,
    initial_grasp,
    learn_grasp,
    learned_grasp_record,
    observe,
    position_learner_for,
    position_torque,
    to_object_frame,
)
from grasp_learner.valuation import Valuation, with_grip_view, with_hold_view, with_side_view
from grasp_msgs.action import ExecuteGrasp, LearnGrasp, MoveHandCamera
from grasp_msgs.msg import (
    GraspValuation,
    HeldPartView,
    ObjectObservation,
    SideView,
    TrialPhase,
)
from grasp_msgs.srv import (
    ComputeGraspFeatures,
    CreateLearner,
    KamonChoose,
    KamonLearn,
    LearnTrail,
    LearnTransition,
    QuerySimilarObject,
    SelectAction,
    StoreObject,
)
from grasp_vision.grip_view import grip_shift
from grasp_vision.hold_view import hang
from grasp_vision.side_view import side_view_grade

USABLE = (ObjectObservation.STATUS_OK, ObjectObservation.STATUS_CUT_BY_BORDER)


PHASE_NAMES = (
    'idle',
    'move_above',
    'descend',
    'close',
    'lift',
    'hold',
    'lower',
    'open',
    'retreat',
    'done',
    'aborted',
)  # TrialPhase's constants, by value


def trial_span(phase_stamps, valuation_stamp):
    """``{'start', 'end', 'phases'}`` (s): the earliest nonzero phase stamp of a trial (its
    phases that ran), its valuation's stamp, and the start of each phase that ran by name
    (``PHASE_NAMES``); start None when no phase ran."""
    phases = {
        PHASE_NAMES[k]: seconds(t)
        for k, t in enumerate(phase_stamps)
        if (t.sec or t.nanosec) and k < len(PHASE_NAMES)
    }
    return {
        'start': min(phases.values()) if phases else None,
        'end': seconds(valuation_stamp),
        'phases': phases,
    }


# trials running whose wrench was too noisy at rest (GraspValuation.sensor_ok false) after
# which a goal aborts: one disturbed tare is no broken sensor, three are
NOISY_TRIALS = 3


class Failure(Exception):
    pass


_A = AlgorithmParameters()
_T = TrialSettings()

PARAMETERS = (
    Parameter(
        'strategy',
        'zhang',
        "zhang (the two learners), hybrid (Kamon's proposal refined by them), kamon, "
        'heuristic or centroid (one trial each); a goal may name its own',
        choices=tuple(STRATEGIES),
    ),
    # Algorithm 1 (supervisor_core.AlgorithmParameters)
    Parameter('steps_max', _A.steps_max, 'trials per learn_grasp goal at most', '', 1),
    Parameter('orientation_steps', _A.orientation_steps, 'per orientation episode at most', '', 1),
    Parameter('position_steps', _A.position_steps, 'per position episode at most', '', 1),
    Parameter(
        'orientation_tolerance',
        _A.orientation_tolerance,
        'locally optimal: orientation penalty above -this',
        '',
        0.0,
    ),
    Parameter('torque_threshold', _A.torque_threshold, 'globally optimal below', 'N m', 0.0),
    Parameter(
        'lever_threshold',
        _A.lever_threshold,
        'globally optimal also needs |T| / lift force step (the centre of mass from the grasp '
        'line) below; 0: off',
        'm',
        0.0,
    ),
    Parameter(
        'grasp_limit', _A.grasp_limit, 'the grasp point stays this close to the centre', 'm', 0.0
    ),
    Parameter(
        'start_on_part',
        _A.start_on_part,
        'the first grasp on the medial axis when the centre of area is off the silhouette',
    ),
    Parameter(
        'position_unstable',
        _A.position_unstable,
        'a position episode ends after this many grips in a row that did not hold; 0: never',
        '',
        0,
    ),
    Parameter(
        'optimal_after_orientation',
        _A.optimal_after_orientation,
        "Algorithm 1's final test also after the orientation episode (a locally optimal "
        'grip that held with |T| under the threshold ends the goal)',
    ),
    Parameter(
        'optimal_needs_both',
        _A.optimal_needs_both,
        'the final test needs the local criterion too (the object did not move), not only a '
        'stable grip with |T| under the threshold',
    ),
    Parameter(
        'hand_on',
        _A.hand_on,
        'what an episode that misses its goal hands on: last, stable (the last grasp that '
        'held, when the last did not) or best (highest penalty)',
        choices=HAND_ON,
    ),
    Parameter(
        'start_from_learned',
        _A.start_from_learned,
        "a known object's goal starts from its learned grasp (the best of its last goal), "
        'tried as it is first',
    ),
    Parameter(
        'shared_position_learner',
        _A.shared_position_learner,
        'a learner id: one position learner for every object; empty: one per object or family, '
        'chosen by tree distance (case A/B/C)',
    ),
    Parameter(
        'reorient_local',
        _A.reorient_local,
        'an orientation episode also when the grasp it starts from was locally optimal in its '
        'last trial (false: the episode has met its goal, the trial goes to the position learner)',
    ),
    Parameter(
        'veto_landing',
        _A.veto_landing,
        "a learner's grasp whose open fingers the hand camera sees coming down on the part is "
        'not executed: learned as the failed trial it would be, and the learner chooses again',
    ),
    Parameter('vetoes_max', _A.vetoes_max, 'vetoes per learn_grasp goal at most', '', 0),
    Parameter(
        'hold_view',
        _A.hold_view,
        'a stable grip whose part the hand camera sees hanging low in the hold is not stable',
    ),
    Parameter('hang_tolerance', _A.hang_tolerance, 'below a firm grip, for hold_view', 'm', 0.0),
    Parameter(
        'grip_view',
        _A.grip_view,
        'a stable grip whose part the hand camera sees move in the fingers between the close '
        'and the hold is not stable',
    ),
    Parameter(
        'grip_shift_tolerance',
        _A.grip_shift_tolerance,
        "the part's move in the fingers, for grip_view",
        'm',
        0.0,
    ),
    Parameter(
        'grip_view_window',
        0.15,
        "of sim time after the lift's phase event in which a hand-camera view shows the fingers"
        " closed on the part still on the table (at most the executor's still_before_lift)",
        's',
        0.0,
    ),
    # looking and grasping (supervisor_core.TrialSettings)
    Parameter('search_view', _T.search_view, 'x, y, height to look for the object', 'm'),
    Parameter('view_height', _T.view_height, 'above the table for observations', 'm', 0.05),
    Parameter(
        'camera_trigger',
        True,
        'trigger the hand camera for each look (hand_camera/trigger, as the simulator offers);'
        ' false: a streaming camera, each look takes the first observation of an image stamped'
        ' at or after the camera came to rest',
    ),
    Parameter(
        'second_view_area',
        _T.second_view_area,
        'hidden behind tall parts above which to look again from over them',
        'm^2',
        0.0,
    ),
    Parameter('max_opening', _T.max_opening, 'gripper opening for a grasp', 'm', 0.0),
    Parameter('gripper_force', _T.gripper_force, 'closing force', 'N', 0.0),
    Parameter('hold_time', _T.hold_time, 'lifted hold the valuation averages over', 's', 0.0),
    Parameter('approach_height', _T.approach_height, 'above the grasp, and lift height', 'm', 0.0),
    Parameter('grasp_offset', _T.grasp_offset, "above half the object's height", 'm'),
    Parameter('finger_reach', 0.012, 'the fingertips end this far below the tool frame', 'm'),
    Parameter(
        'use_similarity',
        True,
        'pick the position learner by tree distance '
        '(object_similarity); false: one fresh learner per object name',
    ),
    Parameter('call_timeout', 120.0, 'of wall time for one call', 's', 0.1),
    Parameter('side_view_timeout', 10.0, 'of wall time to wait for the side view', 's', 0.1),
    Parameter(
        'hold_view_timeout',
        2.0,
        "of wall time after the trial to wait for the hold's hand-camera view (hold_view)",
        's',
        0.1,
    ),
    STORE_URL,
)


def _plain(valuation):
    """A GraspValuation message's stability and penalties as a ``valuation.Valuation``."""
    return Valuation(
        stable=valuation.stable,
        orientation_penalty=valuation.orientation_penalty,
        position_penalty=valuation.position_penalty,
    )


def _gate(valuation, gated):
    """Write a gate's word (``with_side_view``, ``with_hold_view``) into the message."""
    valuation.stable = gated.stable
    valuation.orientation_penalty = gated.orientation_penalty
    valuation.position_penalty = gated.position_penalty


def _grid(view):
    """A HeldPartView's grip-view grid as an array; None when its size does not add up."""
    rows, columns = int(view.grid_height), int(view.grid_width)
    if rows * columns != len(view.part_depth) or rows * columns == 0:
        return None
    return np.asarray(view.part_depth, dtype=np.float32).reshape(rows, columns)


def _grip_shift(closed_views, hold_views):
    """``grip_view.grip_shift`` of the first usable closed view against the first usable
    hold view, or None."""
    closed = [g for g in map(_grid, closed_views) if g is not None]
    held = [g for g in map(_grid, hold_views) if g is not None]
    if not closed or not held or closed[0].shape != held[0].shape:
        return None
    return grip_shift(closed[0], held[0])


def _finite_or_none(x):
    """JSON has no inf: a part gone from view is stored as 1 m (moved without doubt)."""
    if x is None:
        return None
    return float(x) if math.isfinite(x) else 1.0


class Supervisor(Node):
    def __init__(self):
        super().__init__('grasp_supervisor')
        v = parameters.declare(self, PARAMETERS)
        self.algorithm = parameters.build(AlgorithmParameters, v)
        self.search_view = v['search_view']
        self.view_height = v['view_height']
        self.camera_trigger = v['camera_trigger']
        self.second_view_area = v['second_view_area']
        self.max_opening = v['max_opening']
        self.grasp_force = v['gripper_force']
        self.hold_time = v['hold_time']
        self.approach_height = v['approach_height']
        self.grasp_offset = v['grasp_offset']
        self.timeout = v['call_timeout']
        self.use_similarity = v['use_similarity']
        self.strategy = v['strategy']
        self.finger_reach = v['finger_reach']
        self.side_view_timeout = v['side_view_timeout']
        self.hold_view_timeout = v['hold_view_timeout']
        self.grip_view_window = v['grip_view_window']
        path = v['store_url'] or default_store_url()
        self.store = Store(path)
        group = ReentrantCallbackGroup()
        self._observations = []
        self._observation_count = 0
        self._valuations = {}
        self._cond = threading.Condition()
        self.create_subscription(
            ObjectObservation, 'vision/observation', self._on_observation, 10, callback_group=group
        )
        self.create_subscription(
            GraspValuation,
            'self_valuation/valuation',
            self._on_valuation,
            10,
            callback_group=group,
        )
        self._graded_trial, self._side_views = None, []
        self.create_subscription(
            TrialPhase, 'grasp_executor/phase', self._on_phase, 20, callback_group=group
        )
        self.create_subscription(
            SideView, 'vision/side_view', self._on_side_view, 10, callback_group=group
        )
        self._hold_trial, self._hold = None, {}  # the trial whose hold the hand camera sees
        self.create_subscription(
            HeldPartView, 'vision/held_part', self._on_held_part, 10, callback_group=group
        )
        c = self.create_client
        self.trigger = c(Trigger, 'hand_camera/trigger', callback_group=group)
        self.side_trigger = c(Trigger, 'side_camera/trigger', callback_group=group)
        self.features_client = c(
            ComputeGraspFeatures, 'vision/compute_grasp_features', callback_group=group
        )
        self.selects = {
            k: c(SelectAction, f'{k}_learner/select_action', callback_group=group)
            for k in ('orientation', 'position')
        }
        self.learns = {
            k: c(LearnTransition, f'{k}_learner/learn', callback_group=group)
            for k in ('orientation', 'position')
        }
        self.trails = {
            k: c(LearnTrail, f'{k}_learner/learn_trail', callback_group=group)
            for k in ('orientation', 'position')
        }
        self.create_position = c(CreateLearner, 'position_learner/create', callback_group=group)
        self.similar = c(QuerySimilarObject, 'object_similarity/query', callback_group=group)
        self.store_object = c(StoreObject, 'object_similarity/store', callback_group=group)
        self.kamon_choose = c(KamonChoose, 'kamon_learner/choose', callback_group=group)
        self.kamon_learn = c(KamonLearn, 'kamon_learner/learn', callback_group=group)
        self.camera = SafeActionClient(
            self, MoveHandCamera, 'move_hand_camera', callback_group=group
        )
        self.grasp = SafeActionClient(self, ExecuteGrasp, 'execute_grasp', callback_group=group)
        self._busy = threading.Lock()
        self._trial = 0
        self._noisy = 0  # trials running with a wrench too noisy at rest
        self.last_grade = -1.0
        self.last_hang = None
        self.last_grip_shift = None
        self._grade_next = False  # grade the next Algorithm 1 trial (hybrid: Kamon's proposal)
        self._strategy, self._start_grade = self.strategy, -1.0
        ActionServer(
            self,
            LearnGrasp,
            'learn_grasp',
            self._execute,
            callback_group=group,
            goal_callback=lambda _g: (
                GoalResponse.REJECT if self._busy.locked() else GoalResponse.ACCEPT
            ),
            cancel_callback=lambda _g: CancelResponse.ACCEPT,
        )

    def close(self):
        self.store.close()

    # -------------------------------------------------------------- plumbing
    def _on_observation(self, msg):
        with self._cond:
            self._observations.append(msg)
            del self._observations[:-5]
            self._observation_count += 1
            self._cond.notify_all()

    def _on_valuation(self, msg):
        with self._cond:
            self._valuations[msg.trial_id] = msg
            self._cond.notify_all()

    def _on_phase(self, msg):
        """At the end of the hold of a trial to grade, one side-camera image; at the start
        of the hold (the part has come to rest in the fingers), one hand-camera image for
        the hold and grip views; at the lift's phase event (the fingers closed, the hand
        standing still before it rises), one for the grip view."""
        if (
            msg.trial_id == self._graded_trial
            and msg.phase == TrialPhase.LOWER
            and self.side_trigger.service_is_ready()
        ):
            self.side_trigger.call_async(Trigger.Request())
        watched = (TrialPhase.LIFT, TrialPhase.HOLD, TrialPhase.LOWER)
        if msg.trial_id == self._hold_trial and msg.phase in watched:
            with self._cond:
                self._hold[msg.phase] = seconds(msg.header.stamp)
                self._cond.notify_all()
            wanted = (TrialPhase.LIFT,) if self.algorithm.grip_view else ()
            if self.algorithm.hold_view or self.algorithm.grip_view:
                wanted += (TrialPhase.HOLD,)
            if msg.phase in wanted and self.camera_trigger and self.trigger.service_is_ready():
                self.trigger.call_async(Trigger.Request())

    def _on_held_part(self, msg):
        if msg.part_visible and not math.isfinite(msg.min_height):
            self.get_logger().warning(f'held part view rejected: min_height {msg.min_height}')
            return
        with self._cond:
            if self._hold_trial is not None:
                self._hold.setdefault('views', []).append(msg)
                self._cond.notify_all()

    def _held_in_hold(self):
        """The hold views stamped within the hold (between its HOLD and LOWER phases)."""
        start = self._hold.get(TrialPhase.HOLD)
        end = self._hold.get(TrialPhase.LOWER, float('inf'))
        if start is None:
            return []
        return [v for v in self._hold.get('views', []) if start <= seconds(v.header.stamp) <= end]

    def _grip_closed(self):
        """The views with a grid stamped within ``grip_view_window`` after the lift's phase
        event: the fingers closed on the part still on the table."""
        start = self._hold.get(TrialPhase.LIFT)
        if start is None:
            return []
        return [
            v
            for v in self._hold.get('views', [])
            if v.part_depth and start <= seconds(v.header.stamp) <= start + self.grip_view_window
        ]

    def _on_side_view(self, msg):
        with self._cond:
            if self._graded_trial is not None:
                self._side_views.append(msg)
                self._cond.notify_all()

    def _wait_future(self, future, what):
        done = threading.Event()
        future.add_done_callback(lambda _f: done.set())
        if not done.wait(self.timeout):
            raise Failure(f'{what} did not answer')
        return future.result()

    def _call(self, client, request, what, resend=False):
        """``resend``: a request that changes nothing (a query, an image trigger) is sent
        again each 5 s without an answer, as a lost action goal is (SafeActionClient)."""
        # discovery is part of the call's wall time: a loaded machine finds servers late
        if not client.wait_for_service(timeout_sec=self.timeout):
            raise Failure(f'{what}: service not available')
        if resend:
            deadline = time.monotonic() + self.timeout
            try:
                response = first_answer(lambda: client.call_async(request), deadline, 5.0)
            except TimeoutError as error:
                raise Failure(f'{what} did not answer ({error})') from None
        else:
            response = self._wait_future(client.call_async(request), what)
        if hasattr(response, 'success') and not response.success:
            raise Failure(f'{what}: {response.message}')
        return response

    def _action(self, client, goal, what):
        """Both actions may be sent again when an answer is late (SafeActionClient): a
        camera pose to move to, and a grasp the executor runs once per trial_id and answers
        again from its record."""
        if not client.wait_for_server(timeout_sec=self.timeout):
            raise Failure(f'{what}: action server not available')
        try:
            # the executor rejects a goal only while a motion runs
            response = client.call_idempotent(goal, self.timeout, retry_rejected=True)
        except TimeoutError as error:
            raise Failure(f'{what} did not answer ({error})') from None
        if response is None:
            raise Failure(f'{what}: goal rejected')
        return response.result

    def look(self, x, y, yaw):
        goal = MoveHandCamera.Goal(height=float(self.view_height))
        goal.view.x, goal.view.y, goal.view.yaw = float(x), float(y), float(yaw)
        result = self._action(self.camera, goal, 'move_hand_camera')
        if not result.success:
            raise Failure(f'camera: {result.message}')
        at_rest = seconds(result.camera_pose.header.stamp)

        def seen():  # an observation of an image taken once the camera was at rest
            last = self._observations[-1].header.stamp if self._observations else None
            return last is not None and seconds(last) >= at_rest

        if not self.camera_trigger:  # streaming
            with self._cond:
                if not self._cond.wait_for(seen, 10.0):
                    raise Failure('no observation of an image taken after the camera came to rest')
                return self._usable(self._observations[-1])
        for attempt in range(3):  # an image can be lost on a busy machine: trigger again
            with self._cond:
                count = self._observation_count
            self._call(self.trigger, Trigger.Request(), 'hand_camera/trigger', resend=True)
            with self._cond:
                # not a late one of an earlier image (the hold view's, of the last trial)
                if self._cond.wait_for(
                    lambda count=count: self._observation_count > count and seen(), 10.0
                ):
                    break
            self.get_logger().warning(
                f'no observation after trigger {attempt + 1}, triggering again'
            )
        else:
            raise Failure('no observation after three triggers')
        with self._cond:
            obs = self._observations[-1]
        return self._usable(obs)

    @staticmethod
    def _usable(obs):
        if obs.status not in USABLE:
            raise Failure(f'vision: {obs.status_message}')
        return obs

    def observe(self, obs):
        """Look again at the object seen in ``obs`` (supervisor_core.observe: from over its
        tall parts when they hide some of it)."""
        seen, offset = observe(self.look, obs, self._view_offset, self.second_view_area)
        if offset != self._view_offset:
            self.get_logger().info(
                f'object partly hidden behind its tall parts: looking from over them '
                f'({offset[0] * 1000:.0f}, {offset[1] * 1000:.0f}) mm from its centre'
            )
        self._view_offset = offset
        return seen

    def initial_grasp(self, obs):
        return initial_grasp(
            (obs.centroid.x, obs.centroid.y),
            obs.axis_angle,
            [(q.x, q.y) for q in obs.contour],
            [(q.x, q.y) for q in obs.tree.position],
            list(obs.tree.parent),
        )

    def grasp_features(self, grasp, obs):
        x, y, yaw = grasp.in_table((obs.centroid.x, obs.centroid.y), obs.axis_angle)
        request = ComputeGraspFeatures.Request(
            max_opening=float(self.max_opening), use_observation=True, observation=obs
        )
        request.grasp.x, request.grasp.y, request.grasp.yaw = x, y, yaw
        return self._call(
            self.features_client, request, 'compute_grasp_features', resend=True
        ).features

    def run_trial(self, grasp, obs, object_name, learner, episode, step, graded=False):
        """Execute one grasp; return (valuation, observation after, hold torque in the
        object's frame). ``graded``: also Kamon's grade from the side camera at the end of
        the hold (``self.last_grade``, -1 when no side view came)."""
        self._trial += 1
        trial_id = f'{object_name}-{int(time.time())}-{self._trial}'
        x, y, yaw = grasp.in_table((obs.centroid.x, obs.centroid.y), obs.axis_angle)
        grasp_height = float(max(0.006, 0.5 * obs.centroid.z + self.grasp_offset))
        goal = ExecuteGrasp.Goal(
            trial_id=trial_id,
            approach_height=float(self.approach_height),
            grasp_height=grasp_height,
            gripper_force=float(self.grasp_force),
            lift_height=float(self.approach_height),
            hold_time=float(self.hold_time),
        )
        goal.grasp.header.frame_id = 'table'
        goal.grasp.x, goal.grasp.y, goal.grasp.yaw = x, y, yaw
        with self._cond:
            self._graded_trial, self._side_views = (trial_id if graded else None), []
            views_wanted = self.algorithm.hold_view or self.algorithm.grip_view
            self._hold_trial = trial_id if views_wanted else None
            self._hold = {}
        try:
            result = self._action(self.grasp, goal, 'execute_grasp')
            if result.result_code == ExecuteGrasp.Result.NO_WRENCH:
                # the wrist sensor is silent: no trial can be valued, none is stored
                raise Failure(f'execute_grasp {trial_id}: {result.message}')
            # a descent stopped by contact holds nothing: no side view to wait for, grade 0
            held = result.result_code != ExecuteGrasp.Result.CONTACT
            with self._cond:
                if (
                    graded
                    and held
                    and not self._cond.wait_for(lambda: self._side_views, self.side_view_timeout)
                ):
                    self.get_logger().warning(f'{trial_id}: no side view of the hold; not graded')
                views = list(self._side_views)
            with self._cond:
                held_part = self._hold_trial is not None and held and TrialPhase.HOLD in self._hold
                if held_part and not self._cond.wait_for(
                    lambda: TrialPhase.LOWER in self._hold and self._held_in_hold(),
                    self.hold_view_timeout,
                ):  # e.g. an image triggered on a busy machine that came after the hold
                    self.get_logger().warning(
                        f'{trial_id}: no hand-camera view of the hold; valued by the wrist alone'
                    )
                hold_views = [v for v in self._held_in_hold() if v.part_visible]
                grids = [v for v in self._held_in_hold() if v.part_depth]
                closed_grids = self._grip_closed()
        finally:
            with self._cond:
                self._graded_trial, self._hold_trial = None, None
        after = self.observe(obs)
        with self._cond:
            if not self._cond.wait_for(lambda: trial_id in self._valuations, self.timeout):
                raise Failure(f'no valuation of {trial_id}')
            valuation = self._valuations.pop(trial_id)
        # a wrist sensor too noisy for the valuation's lift threshold, trial after trial,
        # is a sensor the cell cannot learn from: the goal stops, this trial unstored
        self._noisy = 0 if valuation.sensor_ok else self._noisy + 1
        if self._noisy >= NOISY_TRIALS:
            self._noisy = 0
            raise Failure(
                f'{trial_id}: the wrist wrench was too noisy at rest in {NOISY_TRIALS} trials '
                f'running (force std {valuation.force_noise:.4f} N, torque std '
                f'{valuation.torque_noise:.5f} N m) for self_valuation.lift_threshold; see its '
                'noise_margin'
            )
        torque = position_torque(
            valuation.hold_torque, result.executed_yaw, obs.axis_angle + grasp.direction
        )
        self.last_grade = -1.0 if held else 0.0
        if views:
            self.last_grade = side_view_grade(
                min(v.min_height for v in views), grasp_height, valuation.stable, self.finger_reach
            )
        self.last_hang = None
        if hold_views and self.algorithm.hold_view:  # the tool rose from grasp_height to
            # approach_height for the hold
            self.last_hang = hang(
                min(v.min_height for v in hold_views), self.approach_height - grasp_height
            )
            _gate(
                valuation,
                with_hold_view(_plain(valuation), self.last_hang, self.algorithm.hang_tolerance),
            )
        self.last_grip_shift = _grip_shift(closed_grids, grids) if held else None
        if self.last_grip_shift is None and held and self.algorithm.grip_view:
            self.get_logger().warning(
                f'{trial_id}: no hand-camera grip view (closed {len(closed_grids)}, hold '
                f'{len(grids)}); not checked for a move in the fingers'
            )
        if self.algorithm.grip_view:
            _gate(
                valuation,
                with_grip_view(
                    _plain(valuation), self.last_grip_shift, self.algorithm.grip_shift_tolerance
                ),
            )
        self.store.add_trial(
            trial_id,
            object_name,
            learner,
            {
                'episode': episode,
                'step': step,
                'grasp': {'x': x, 'y': y, 'yaw': yaw},
                'object_grasp': {
                    'u': grasp.u,
                    'v': grasp.v,
                    'yaw': grasp.yaw,
                    'direction': grasp.direction,
                },
                'executor_result': int(result.result_code),
                'lifted': valuation.lifted,
                'stable': valuation.stable,
                'hold_torque': valuation.hold_torque,
                'force_noise': valuation.force_noise,
                'torque_noise': valuation.torque_noise,
                'position_torque': torque,
                'executed_yaw': result.executed_yaw,
                'theta_diff': valuation.theta_diff,
                'd_diff': valuation.d_diff,
                'orientation_penalty': valuation.orientation_penalty,
                'position_penalty': valuation.position_penalty,
                'centre_of_area': {'x': obs.centroid.x, 'y': obs.centroid.y},
                'grade': self.last_grade,
                'hang': self.last_hang,  # m below a firm grip in the hold view, or None
                # m the part moved in the fingers from the close to the hold, or None
                'grip_shift': _finite_or_none(self.last_grip_shift),
                # the trial's span on the clock of the header stamps (sim time under /clock):
                # from its first phase to the view its valuation was made from; in a recording
                # its phases also carry trial_id
                'stamps': trial_span(result.phase_stamps, valuation.header.stamp),
            },
        )
        return valuation, after, torque

    # -------------------------------------------------------------- Algorithm 1
    def _execute(self, goal_handle):
        goal = goal_handle.request
        result = LearnGrasp.Result()
        with self._busy:
            try:
                self._learn(goal_handle, goal, result)
                if goal_handle.is_cancel_requested:
                    # an accepted cancel ends CANCELED; the trials made so far are committed
                    # and the result says what was done (issue 44)
                    result.message = f'canceled after {result.trials} trials: {result.message}'
                    goal_handle.canceled()
                else:
                    goal_handle.succeed()
            except Failure as failure:
                result.success, result.message = False, str(failure)
                self.get_logger().error(f'learn_grasp {goal.object_name}: {failure}')
                goal_handle.abort()
        return result

    def _learn(self, goal_handle, goal, result):
        name = goal.object_name or 'object'
        strategy = goal.strategy or self.strategy
        if strategy not in STRATEGIES:
            raise Failure(f"unknown strategy '{strategy}' (one of {', '.join(STRATEGIES)})")
        params = dataclasses.replace(
            self.algorithm, steps_max=goal.steps_max or self.algorithm.steps_max
        )
        self._view_offset = (0.0, 0.0)
        self._goal_handle, self._feedback = goal_handle, LearnGrasp.Feedback()
        self._object_name, self._strategy = name, strategy
        result.grade = -1.0
        obs = self.observe(self.look(*self.search_view[:2], 0.0))
        known = (
            self.store.load_grasp(name)
            if (params.start_from_learned or goal.use_learned)
            else None
        )
        if goal.use_learned:
            return self._use_learned(name, obs, known, result)
        if strategy not in ('zhang', 'hybrid'):
            return self._one_trial(strategy, name, obs, result)
        learner_id = self.choose_position_learner(name, obs, result)
        result.position_learner_id = learner_id
        start, chosen = None, None
        if known is not None:
            start = grasp_from_record(known)
        elif strategy == 'hybrid':
            chosen, start = self._kamon_grasp(obs, heuristic_only=False)
            self._grade_next = start is not None
        self.last_grade = self._start_grade = -1.0
        out = learn_grasp(self, obs, learner_id, params, start, try_first=start is not None)
        if chosen is not None and chosen.found and self._start_grade >= 0:
            self._kamon_learns(name, chosen, self._start_grade)
        record = learned_grasp_record(out.best)
        if record is not None:
            self.store.save_grasp(name, record)
        if self.use_similarity:
            try:
                stored = self._call(
                    self.store_object,
                    StoreObject.Request(object_name=name, tree=obs.tree, learner_id=learner_id),
                    'object_similarity/store',
                )
                self.get_logger().info(stored.message)
            except Failure as failure:
                self.get_logger().warning(f'{name} not stored in the library: {failure}')
        x, y, yaw = out.grasp.in_table(
            (out.observation.centroid.x, out.observation.centroid.y), out.observation.axis_angle
        )
        result.grasp.header.frame_id = 'table'
        result.grasp.x, result.grasp.y, result.grasp.yaw = x, y, yaw
        result.steps = result.trials = out.steps
        result.best_trial = out.best.step if out.best is not None else 0
        result.known_object = known is not None
        result.success, result.hold_torque = out.success, out.hold_torque
        result.orientation_penalties = out.orientation_penalties
        result.position_penalties = out.position_penalties
        result.message = (
            'optimal grasp found' if out.success else f'no optimal grasp in {out.steps} steps'
        )
        if out.vetoes:
            result.message += f'; {out.vetoes} grasps not tried (fingers on the part)'

    def _kamon_grasp(self, obs, heuristic_only):
        """Kamon's candidate on the observation: ``(answer, ObjectGrasp or None)``."""
        request = KamonChoose.Request(
            observation=obs, max_opening=float(self.max_opening), heuristic_only=heuristic_only
        )
        chosen = self._call(self.kamon_choose, request, 'kamon_learner/choose', resend=True)
        if not chosen.found:
            return chosen, None
        g = chosen.grasp
        u, v = to_object_frame((obs.centroid.x, obs.centroid.y), obs.axis_angle, (g.x, g.y))
        return chosen, ObjectGrasp(u, v, g.yaw - obs.axis_angle)

    def _kamon_learns(self, name, chosen, grade):
        learned = self._call(
            self.kamon_learn,
            KamonLearn.Request(
                location=chosen.location, quality=chosen.quality, grade=float(grade)
            ),
            'kamon_learner/learn',
        )
        self.get_logger().info(
            f'{name}: kamon candidate graded {grade:.0f} ({chosen.source}); {learned.message}'
        )

    def _use_learned(self, name, obs, known, result):
        """One trial with what was learned (the goal's ``use_learned``), graded, no learning."""
        grasp = grasp_from_record(known) if known is not None else self.initial_grasp(obs)
        result.known_object = known is not None
        self._report_one_trial('learned', name, obs, grasp, result)

    def _one_trial(self, strategy, name, obs, result):
        """One trial of a one-trial strategy, graded from the side camera; for ``kamon``
        the kamon_learner node learns from the grade (and commits its knowledge base)."""
        chosen = None
        if strategy == 'centroid':
            grasp = ObjectGrasp()
        else:
            chosen, grasp = self._kamon_grasp(obs, heuristic_only=strategy == 'heuristic')
            if grasp is None:
                result.success, result.message = False, chosen.message
                return
        self._report_one_trial(strategy, name, obs, grasp, result)
        if strategy == 'kamon' and self.last_grade >= 0:
            self._kamon_learns(name, chosen, self.last_grade)

    def _report_one_trial(self, strategy, name, obs, grasp, result):
        _valuation, after, torque = self.run_trial(grasp, obs, name, strategy, 1, 1, graded=True)
        result.grade = self.last_grade
        result.best_trial = 1
        x, y, yaw = grasp.in_table((obs.centroid.x, obs.centroid.y), obs.axis_angle)
        result.grasp.header.frame_id = 'table'
        result.grasp.x, result.grasp.y, result.grasp.yaw = x, y, yaw
        result.steps = result.trials = 1
        result.hold_torque = torque
        result.success = self.last_grade >= SUCCESS_GRADE
        result.message = (
            f'{strategy}: graded {self.last_grade:.0f}'
            if self.last_grade >= 0
            else f'{strategy}: not graded (no side view)'
        )
        f = self._feedback
        f.step, f.episode, f.learner, f.last_penalty = 1, 1, strategy, float(self.last_grade)
        f.grasp.x, f.grasp.y, f.grasp.yaw = x, y, yaw
        self._goal_handle.publish_feedback(f)

    def choose_position_learner(self, name, obs, result):
        """Zhang & Roessler section 6: the nearest stored object by medial-axis tree
        distance decides: case A reuses its position learner, B starts one for this object
        from a copy of it, C starts a fresh one."""
        result.similarity_decision, result.tree_distance = (
            QuerySimilarObject.Request.CASE_C,
            math.inf,
        )
        found, decision, similar_learner = False, QuerySimilarObject.Request.CASE_C, ''
        answer = None
        if self.use_similarity:
            try:
                answer = self._call(
                    self.similar,
                    QuerySimilarObject.Request(tree=obs.tree),
                    'object_similarity/query',
                    resend=True,
                )
                self.get_logger().info(f'{name}: {answer.message}')
            except Failure as failure:  # no library (or it refused the tree): a new learner
                self.get_logger().warning(f'{name}: {failure}; case C')
            if answer is not None and answer.found:
                found, decision, similar_learner = True, answer.decision, answer.learner_id
                result.similarity_decision, result.similar_object = (
                    answer.decision,
                    answer.object_name,
                )
                result.tree_distance = answer.distance

        def create(learner_id, copy_from):
            created = self._call(
                self.create_position,
                CreateLearner.Request(learner_id=learner_id, copy_from=copy_from),
                'position_learner/create',
                resend=True,  # one that exists is answered as such
            )
            self.get_logger().info(f'{name}: position learner {created.message}')

        return position_learner_for(
            name, found, decision, similar_learner, create, self.algorithm.shared_position_learner
        )

    # the cell as Algorithm 1 sees it (supervisor_core.learn_grasp)
    def features(self, grasp, obs):
        return self.grasp_features(grasp, obs)

    def select(self, kind, learner_id, state):
        return self._call(
            self.selects[kind],
            SelectAction.Request(learner_id=learner_id, state=state),
            f'{kind} select',
            resend=True,
        ).action

    def learn(self, kind, learner_id, transition):
        request = LearnTransition.Request(
            learner_id=learner_id,
            episode_id=self.get_fully_qualified_name(),  # its own traces (a fleet's cell)
            **transition._asdict(),
        )
        self._call(self.learns[kind], request, f'{kind} learn')

    def learn_trail(self, kind, learner_id, first_state, actions, final_reward):
        request = LearnTrail.Request(
            learner_id=learner_id,
            first_state=[float(v) for v in first_state],
            actions=[float(v) for action in actions for v in action],
            final_reward=float(final_reward),
        )
        self._call(self.trails[kind], request, f'{kind} learn_trail')

    def trial(self, grasp, obs, kind, episode, step):
        hybrid = self._strategy == 'hybrid'
        graded, self._grade_next = self._grade_next or hybrid, False
        valuation, after, torque = self.run_trial(
            grasp, obs, self._object_name, kind, episode, step, graded=graded
        )
        if kind == 'start':
            self._start_grade = self.last_grade
        if hybrid and self.last_grade >= 0:  # the side camera's word on stability too
            _gate(valuation, with_side_view(_plain(valuation), self.last_grade, SUCCESS_GRADE))
        return valuation, after, torque

    def report(self, out, kind, penalty):
        f = self._feedback
        f.step, f.episode, f.learner, f.last_penalty = (
            out.steps,
            out.episodes,
            kind,
            float(penalty),
        )
        o = out.observation
        f.grasp.x, f.grasp.y, f.grasp.yaw = out.grasp.in_table(
            (o.centroid.x, o.centroid.y), o.axis_angle
        )
        self._goal_handle.publish_feedback(f)

    def cancelled(self):
        return self._goal_handle.is_cancel_requested


def main(args=None):
    node_main.entry(Supervisor, args=args, threads=4)


if __name__ == '__main__':
    main()
