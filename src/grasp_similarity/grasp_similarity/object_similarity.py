"""object_similarity: the library of learned objects behind two services.

- ``object_similarity/query`` (grasp_msgs/QuerySimilarObject): a medial-axis tree in;
  the nearest stored object, its tree distance, its position learner and the case
  (A: reuse within ``d_min``, B: copy within ``d_max``, C: new learner).
- ``object_similarity/store`` (grasp_msgs/StoreObject): object name, tree, learner id.

The library lives in the cell's store (table ``objects``) and is loaded at start, so it
survives restarts. Bad trees (empty, wrong parent indices or cycles, NaN or negative
lengths) are rejected with the reason; the node keeps running.
"""

import time

from rclpy.node import Node

from grasp_common import node_main, parameters
from grasp_common.parameters import Parameter
from grasp_common.store import STORE_URL, Store, StoreError, default_store_url
from grasp_msgs.srv import QuerySimilarObject, StoreObject
from grasp_similarity import tree_distance
from grasp_similarity.library import CASE_NAMES, TreeLibrary
from grasp_similarity.tree_distance import TreeError
from grasp_vision.medial_axis_tree import MAX_BRANCH_LENGTH, MAX_TREE_NODES

PARAMETERS = (
    Parameter(
        'distance',
        'edit',
        'tree distance: edit (Zhang-Shasha) or alignment (Jiang-Wang-Zhang)',
        choices=('edit', 'alignment'),
    ),
    Parameter('d_min', 0.015, 'case A (reuse the learner) within this tree distance', 'm', 0.0),
    Parameter('d_max', 0.075, 'case B (start from a copy) within this; case C beyond', 'm', 0.0),
    STORE_URL,
    Parameter(
        'max_tree_nodes',
        MAX_TREE_NODES,
        'trees with more nodes are rejected (a part has tens; a 1,000-node query takes'
        ' about 0.15 s, docs/results/fuzz)',
        '',
        2,
        MAX_TREE_NODES,
    ),
    Parameter(
        'max_branch_length',
        MAX_BRANCH_LENGTH,
        'trees with a longer branch are rejected',
        'm',
        0.001,
        MAX_BRANCH_LENGTH,
    ),
)


class ObjectSimilarity(Node):
    def __init__(self):
        super().__init__('object_similarity')
        values = parameters.declare(self, PARAMETERS)
        distance, d_min, d_max = values['distance'], values['d_min'], values['d_max']
        if d_max < d_min:
            raise ValueError(f'd_max {d_max} m is below d_min {d_min} m')
        path = values['store_url'] or default_store_url()
        self.max_nodes, self.max_branch = values['max_tree_nodes'], values['max_branch_length']
        self.library = TreeLibrary(distance, d_min, d_max)
        self.store = Store(path)
        for name, parent, length, learner_id in self.store.objects():
            try:
                self.library.add(name, (parent, length), learner_id)
            except (TreeError, ValueError) as error:
                self.get_logger().error(f"stored object '{name}' skipped: {error}")
        self.create_service(QuerySimilarObject, 'object_similarity/query', self._query)
        self.create_service(StoreObject, 'object_similarity/store', self._store)
        self.get_logger().info(
            f'store {path}: {len(self.library)} objects; {distance} distance, '
            f'D_min {d_min * 1000:.0f} mm, D_max {d_max * 1000:.0f} mm'
        )

    def close(self):
        self.store.close()

    def _tree(self, msg):
        """(parent, length) of a tree message within this node's limits, else TreeError."""
        parent, length = list(msg.parent), list(msg.branch_length)
        if len(parent) > self.max_nodes:
            raise TreeError(f'{len(parent)} nodes: more than max_tree_nodes {self.max_nodes}')
        if any(v > self.max_branch for v in length):
            raise TreeError(f'a branch longer than max_branch_length {self.max_branch:g} m')
        return parent, length

    def _query(self, request, response):
        try:
            started = time.perf_counter()
            match = self.library.nearest(self._tree(request.tree))
            response.success, response.found = True, match.found
            response.decision = match.decision
            if match.found:
                response.object_name, response.learner_id = match.object_name, match.learner_id
                response.distance = float(match.distance)
                response.message = (
                    f"nearest '{match.object_name}' at {match.distance * 1000:.1f} mm: case "
                    f'{CASE_NAMES[match.decision]} ({match.exact_distances} exact distances, '
                    f'{(time.perf_counter() - started) * 1000:.1f} ms)'
                )
            else:
                response.distance = float('inf')
                response.message = 'library empty: case C (new)'
        except (TreeError, ValueError) as error:
            response.success, response.message = False, f'bad tree: {error}'
            self.get_logger().warning(f'query rejected: {error}')
        return response

    def _store(self, request, response):
        try:
            tree = self._tree(request.tree)
            tree_distance.prepare(tree)  # a bad tree: TreeError before anything is stored
            if not request.object_name or not request.learner_id:
                raise ValueError('object name and learner id must not be empty')
            self.store.save_object(request.object_name, *tree, request.learner_id)
            self.library.add(request.object_name, tree, request.learner_id)
            response.success = True
            response.message = (
                f"'{request.object_name}' stored with learner '{request.learner_id}'"
            )
        except (TreeError, ValueError, StoreError) as error:
            response.success, response.message = False, f'not stored: {error}'
            self.get_logger().warning(f'store rejected: {error}')
        return response


def main(args=None):
    node_main.entry(ObjectSimilarity, args=args)


if __name__ == '__main__':
    main()
