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
overwritten. Parameters: grasp_learner.kamon.SchemeParameters' fields, ``store_path``,
``seed``.
"""

import math
import threading

import numpy as np
import rclpy
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

from grasp_learner import kamon
from grasp_learner.learner_node import default_store_path
from grasp_learner.store import Store
from grasp_learner.strategies import ImageSearch, scheme_for
from grasp_msgs.msg import ObjectObservation
from grasp_msgs.srv import KamonChoose, KamonLearn

USABLE = (ObjectObservation.STATUS_OK, ObjectObservation.STATUS_CUT_BY_BORDER)
KNOWLEDGE = 'kamon'


class KamonLearner(Node):
    def __init__(self):
        super().__init__('kamon_learner')
        d = kamon.SchemeParameters()

        def p(name, default, text):
            return self.declare_parameter(
                name, default, ParameterDescriptor(description=text)
            ).value

        self.params = kamon.SchemeParameters(
            success_grade=p('success_grade', d.success_grade, 'an estimate at least this is a go'),
            store_grade=p('store_grade', d.store_grade, 'store a trial graded at least this'),
            keep_grade=p(
                'keep_grade', d.keep_grade, 'delete an example whose average falls below'
            ),
            fail_grade=p(
                'fail_grade', d.fail_grade, 'delete an example matching a trial graded below'
            ),
            radius=p('radius', d.radius, 'initial matching radius (scaled quality space)'),
            radius_shrink=p(
                'radius_shrink', d.radius_shrink, 'radius factor after a failure it matched'
            ),
            min_separation=p(
                'min_separation', d.min_separation, 'a new example is stored only this far away'
            ),
            quality_scale=tuple(
                p('quality_scale', list(d.quality_scale), 'weights of (a1, a2, d)')
            ),
            margin_rate=p('margin_rate', d.margin_rate, 'k of the ranges margins exp(-k n)'),
            rbf_width=p('rbf_width', d.rbf_width, 'Gaussian width (scaled quality space)'),
            estimator=p('estimator', d.estimator, ', '.join(kamon.ESTIMATORS)),
            f1_sigma=p('f1_sigma', d.f1_sigma, 'S3: f1 ~ N(0, sigma), main-axis lengths'),
            f2_mean=p('f2_mean', d.f2_mean, 'S3: rad towards the centre of mass'),
            f2_sigma=p('f2_sigma', d.f2_sigma, 'S3: rad'),
            heuristic_tries=p(
                'heuristic_tries', d.heuristic_tries, 'S3 candidates before "not graspable"'
            ),
        )
        self.rng = np.random.default_rng(p('seed', 0, 'random draws of S3'))
        self.store = Store(
            p('store_path', '', 'SQLite store; empty: $CELL_STORE or ./var/cell.db')
            or default_store_path()
        )
        stored = self.store.load_knowledge(KNOWLEDGE)
        try:
            knowledge = (
                kamon.KnowledgeBase.from_dict(stored, self.params)
                if stored
                else kamon.KnowledgeBase(self.params)
            )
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
        values = [*request.location, *request.quality, request.grade]
        if not all(math.isfinite(v) for v in values) or not 0 <= request.grade <= 100:
            response.success, response.message = (
                False,
                'location, quality and grade (0..100) must be finite',
            )
            self.get_logger().warning(f'learn rejected: {response.message}')
            return response
        with self._lock:
            # learn on a copy and commit it; only a committed knowledge base replaces the old one
            knowledge = kamon.KnowledgeBase.from_dict(self.scheme.knowledge.to_dict(), self.params)
            happened = knowledge.update(
                list(request.location), list(request.quality), request.grade
            )
            self.store.save_knowledge(KNOWLEDGE, knowledge.to_dict())
            self.scheme.knowledge = knowledge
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
    rclpy.init(args=args)
    node = None
    try:
        node = KamonLearner()
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.store.close()
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
