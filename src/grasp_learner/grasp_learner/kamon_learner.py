"""kamon_learner: Kamon, Flash & Edelman's comparative scheme as a node holding its
knowledge base.

Services:
- ``kamon_learner/choose`` (grasp_msgs/KamonChoose): the candidate loop on one
  hand-camera observation (the stored examples in both axis directions, then S3 samples,
  through the estimators), or S3 alone for the ``heuristic`` strategy;
- ``kamon_learner/learn`` (grasp_msgs/KamonLearn): the grade of a performed candidate
  updates the knowledge base, which is committed to the cell's store before the answer.

The knowledge base is loaded from the store at start, so a restarted node goes on where
it was; a malformed one in the store stops the node with the reason rather than being
overwritten.
"""

import math
import threading

import numpy as np
from rclpy.node import Node

from grasp_common import node_main, parameters
from grasp_common.parameters import Parameter
from grasp_common.store import STORE_URL, Store, StoreError, default_store_url
from grasp_learner import kamon
from grasp_learner.strategies import ImageSearch, scheme_for
from grasp_msgs.msg import ObjectObservation
from grasp_msgs.srv import KamonChoose, KamonLearn

USABLE = (ObjectObservation.STATUS_OK, ObjectObservation.STATUS_CUT_BY_BORDER)
KNOWLEDGE = 'kamon'


MAX_F1 = 10.0  # main-axis lengths: a candidate's location lies on or near the object
MAX_D = 2.0  # main-axis lengths: the centre of mass lies within the object


def learn_request_problem(location, quality, grade):
    """Why a kamon_learner/learn request must not reach the knowledge base, or ''."""
    values = [*location, *quality, grade]
    if not all(math.isfinite(v) for v in values) or not 0 <= grade <= 100:
        return 'location, quality and grade (0..100) must be finite'
    f1, f2 = location
    a1, a2, d = quality
    if abs(f1) > MAX_F1 or abs(f2) > math.pi:
        return f'location (f1, f2) must lie in [-{MAX_F1:g}, {MAX_F1:g}] x [-pi, pi]'
    if not (0 <= a1 <= math.pi and 0 <= a2 <= math.pi and 0 <= d <= MAX_D):
        return f'quality (a1, a2, d) must lie in [0, pi] x [0, pi] x [0, {MAX_D:g}]'
    return ''


_K = kamon.SchemeParameters()

PARAMETERS = (
    Parameter(
        'estimator',
        _K.estimator,
        'the quality estimators a candidate must pass',
        choices=tuple(kamon.ESTIMATORS),
    ),
    Parameter('success_grade', _K.success_grade, 'an estimate at least this is a go', '', 0, 100),
    Parameter('store_grade', _K.store_grade, 'store a trial graded at least this', '', 0, 100),
    Parameter(
        'keep_grade', _K.keep_grade, 'delete an example whose average falls below', '', 0, 100
    ),
    Parameter(
        'fail_grade',
        _K.fail_grade,
        'delete an example that matches a trial graded below',
        '',
        0,
        100,
    ),
    Parameter('radius', _K.radius, 'initial matching radius (scaled quality space)', '', 1e-9),
    Parameter(
        'radius_shrink', _K.radius_shrink, 'radius factor after a failure it matched', '', 1e-9, 1
    ),
    Parameter(
        'min_separation',
        _K.min_separation,
        'a new example is stored only this far from the others',
        '',
        0.0,
    ),
    Parameter('quality_scale', _K.quality_scale, 'weights of (a1, a2, d)', '', 0.0),
    Parameter('margin_rate', _K.margin_rate, 'k of the ranges margins exp(-k n)', '', 0.0),
    Parameter('rbf_width', _K.rbf_width, 'Gaussian width (scaled quality space)', '', 1e-9),
    Parameter('f1_sigma', _K.f1_sigma, 'S3: f1 ~ N(0, sigma), in main-axis lengths', '', 0.0),
    Parameter('f2_mean', _K.f2_mean, 'S3: f2 ~ N(mean, sigma), towards the centre of mass', 'rad'),
    Parameter('f2_sigma', _K.f2_sigma, 'S3: sigma of f2', 'rad', 0.0),
    Parameter(
        'heuristic_tries', _K.heuristic_tries, 'S3 candidates before "not graspable"', '', 1
    ),
    Parameter('seed', 0, 'random draws of S3', '', 0),
    STORE_URL,
)


class KamonLearner(Node):
    def __init__(self):
        super().__init__('kamon_learner')
        values = parameters.declare(self, PARAMETERS)
        self.params = parameters.build(kamon.SchemeParameters, values)
        self.rng = np.random.default_rng(values['seed'])
        self.store = Store(values['store_url'] or default_store_url())
        self._updated = self.store.knowledge_updated(KNOWLEDGE)
        try:
            knowledge = self._knowledge(self.store.load_knowledge(KNOWLEDGE))
        except ValueError as error:
            raise RuntimeError(
                f'the knowledge base in {self.store.path} is malformed ({error}); '
                'not overwriting it'
            ) from None
        self.scheme = kamon.Scheme(knowledge, self.params, self.rng)
        self._lock = threading.Lock()
        self.create_service(KamonChoose, 'kamon_learner/choose', self._choose)
        self.create_service(KamonLearn, 'kamon_learner/learn', self._learn)
        self.get_logger().info(
            f'knowledge base: {len(knowledge.examples)} examples after {knowledge.trials} trials'
        )

    def close(self):
        self.store.close()

    def _knowledge(self, stored):
        """The knowledge base from its stored form (None: a new, empty one); ValueError
        when it is malformed."""
        if not stored:
            return kamon.KnowledgeBase(self.params)
        return kamon.KnowledgeBase.from_dict(stored, self.params)

    def _take_up(self):
        """Take up the knowledge base another replica committed since this one last read
        or wrote it (one small query when nothing changed)."""
        updated = self.store.knowledge_updated(KNOWLEDGE)
        if updated == self._updated:
            return
        try:
            self.scheme.knowledge = self._knowledge(self.store.load_knowledge(KNOWLEDGE))
            self._updated = updated
        except (ValueError, StoreError) as error:
            self.get_logger().error(f'the stored knowledge base is malformed ({error}): kept mine')

    def _choose(self, request, response):
        obs = request.observation
        try:
            if obs.status not in USABLE:
                raise ValueError(
                    f'the observation is not usable (status {obs.status}: {obs.status_message})'
                )
            if not (math.isfinite(request.max_opening) and request.max_opening > 0):
                raise ValueError('max_opening must be a positive number of metres')
            estimator = (
                'none' if request.heuristic_only else (request.estimator or self.params.estimator)
            )
            if estimator not in kamon.ESTIMATORS:
                raise ValueError(
                    f"unknown estimator '{estimator}' (one of {', '.join(kamon.ESTIMATORS)})"
                )
            search = ImageSearch(
                [(q.x, q.y) for q in obs.contour],
                (obs.centroid.x, obs.centroid.y),
                obs.axis_angle,
                obs.major_length,
                request.max_opening,
            )
        except ValueError as error:
            response.success, response.message = False, str(error)
            self.get_logger().warning(f'choose rejected: {error}')
            return response
        with self._lock:
            self._take_up()
            scheme = (
                scheme_for('heuristic', params=self.params, rng=self.rng)
                if request.heuristic_only
                else self.scheme
            )
            candidate = scheme.choose(search.locate, search.quality, estimator)
        response.success = True
        if candidate is None:
            response.found, response.message = (
                False,
                'not graspable: no candidate passed the estimators',
            )
            return response
        grasp = search.grasp(candidate.points)
        x, y, yaw = grasp.in_table((obs.centroid.x, obs.centroid.y), obs.axis_angle)
        response.found = True
        response.grasp.header = obs.header
        response.grasp.x, response.grasp.y, response.grasp.yaw = float(x), float(y), float(yaw)
        response.location = [float(v) for v in candidate.location]
        response.direction = int(candidate.direction)
        response.quality = [float(v) for v in candidate.quality.vector()]
        response.source, response.estimate = candidate.source, float(candidate.estimate)
        response.message = f'{candidate.source} candidate, estimate {candidate.estimate:.0f}'
        return response

    def _learn(self, request, response):
        reason = learn_request_problem(request.location, request.quality, request.grade)
        if reason:
            response.success, response.message = False, reason
            self.get_logger().warning(f'learn rejected: {reason}')
            return response

        def apply(stored):
            # learn on the last committed knowledge base (another replica's updates
            # included) and commit it; only a committed one replaces this node's
            knowledge = self._knowledge(stored)
            happened = knowledge.update(
                list(request.location), list(request.quality), request.grade
            )
            return knowledge.to_dict(), (knowledge, happened)

        with self._lock:
            try:
                (knowledge, happened), updated = self.store.update_knowledge(KNOWLEDGE, apply)
            except (ValueError, StoreError) as error:
                response.success, response.message = False, f'not learned: {error}'
                self.get_logger().error(response.message)
                return response
            self.scheme.knowledge, self._updated = knowledge, updated
        response.success = True
        response.stored = happened['stored']
        response.matched, response.deleted = len(happened['matched']), len(happened['deleted'])
        response.examples, response.trials = len(knowledge.examples), knowledge.trials
        response.message = (
            f'trial {knowledge.trials} committed: {response.matched} matched, {response.deleted} '
            f'deleted, {"stored" if response.stored else "not stored"}; '
            f'{response.examples} examples'
        )
        return response


def main(args=None):
    node_main.entry(KamonLearner, args=args, fatal=(ValueError, RuntimeError))


if __name__ == '__main__':
    main()
