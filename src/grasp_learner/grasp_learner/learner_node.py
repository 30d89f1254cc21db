"""orientation_learner and position_learner: Sarsa learners behind services.

Services (relative names, ``<node>/...``): select_action (grasp_msgs/SelectAction),
learn (grasp_msgs/LearnTransition), learn_trail (grasp_msgs/LearnTrail: the paper's
accumulating trails) and, for position learners, create
(grasp_msgs/CreateLearner: fresh or a copy). Every learning step is committed to the
store (SQLite or PostgreSQL) before the response is sent, applied to the last committed
weights under the learner's lock (several processes may learn one learner); a restarted
node continues from it.
Bad requests (unknown ids, wrong sizes, NaN) get success=false and a message.
"""

from rclpy.node import Node

from grasp_common import parameters
from grasp_common.parameters import Parameter
from grasp_common.store import STORE_URL, Store, default_store_url
from grasp_learner.learner_core import ORIENTATION, POSITION, PersistentLearner
from grasp_msgs.srv import CreateLearner, LearnTrail, LearnTransition, SelectAction

PARAMETERS = (
    STORE_URL,
    Parameter('seed', 0, 'exploration seed', '', 0),
)


class LearnerNode(Node):
    def __init__(self, kind):
        super().__init__(f'{kind}_learner')
        self.kind = kind
        values = parameters.declare(self, PARAMETERS)
        path = values['store_url'] or default_store_url()
        self.seed = values['seed']
        self.store = Store(path)
        self.learners = {}
        if kind == ORIENTATION:
            self._learner('orientation')
        self.create_service(SelectAction, f'{self.get_name()}/select_action', self._select)
        self.create_service(LearnTransition, f'{self.get_name()}/learn', self._learn)
        self.create_service(LearnTrail, f'{self.get_name()}/learn_trail', self._learn_trail)
        if kind == POSITION:
            self.create_service(CreateLearner, f'{self.get_name()}/create', self._create)
        known = self.store.learner_ids(kind)
        self.get_logger().info(
            f'store {self.store.path}: {len(known)} {kind} learners ({", ".join(known)})'
        )

    def _learner(self, learner_id, create=True):
        if self.kind == ORIENTATION:
            learner_id = 'orientation'
        if learner_id not in self.learners:
            if not create and learner_id not in self.store.learner_ids(self.kind):
                raise KeyError(f"no {self.kind} learner '{learner_id}'")
            self.learners[learner_id] = PersistentLearner(
                self.store, learner_id, self.kind, seed=self.seed
            )
        return self.learners[learner_id]

    def close(self):
        self.store.close()

    def _answer(self, service, response, work):
        """Fill ``response`` from ``work()`` (its message on success); a KeyError or
        ValueError (an unknown learner, a malformed request) is answered as a refusal with
        the reason and logged: nothing was learned."""
        try:
            response.message = work()
            response.success = True
        except (KeyError, ValueError) as error:
            response.success, response.message = False, str(error)
            self.get_logger().warning(f'{service}: {error}')
        return response

    def _select(self, request, response):
        def work():
            learner = self._learner(request.learner_id, create=False)
            action, q = learner.select(list(request.state), request.greedy)
            response.action, response.q_value = [float(a) for a in action], float(q)
            return 'ok'

        return self._answer('select_action', response, work)

    def _learn(self, request, response):
        def work():
            learner = self._learner(request.learner_id, create=False)
            response.td_error = learner.learn(
                list(request.state),
                list(request.action),
                request.reward,
                list(request.next_state) or None,
                list(request.next_action) or None,
                request.terminal,
                request.episode_start,
                request.episode_id,
            )
            return f'step {learner.steps} committed'

        return self._answer('learn', response, work)

    def _learn_trail(self, request, response):
        def work():
            learner = self._learner(request.learner_id, create=False)
            response.td_error = learner.learn_trail(
                list(request.first_state), list(request.actions), request.final_reward
            )
            return f'trail of {len(request.actions)} values committed'

        return self._answer('learn_trail', response, work)

    def _create(self, request, response):
        try:
            if not request.learner_id:
                raise ValueError('learner_id is empty')
            if request.learner_id in self.store.learner_ids(POSITION):
                response.success, response.message = True, f"'{request.learner_id}' exists"
                return response
            if request.copy_from:
                self.learners[request.learner_id] = self._learner(
                    request.copy_from, create=False
                ).copy_to(request.learner_id)
                response.message = f"'{request.learner_id}' copied from '{request.copy_from}'"
            else:
                self._learner(request.learner_id)
                response.message = f"'{request.learner_id}' created"
            response.success = True
        except (KeyError, ValueError) as error:
            response.success, response.message = False, str(error)
        return response
