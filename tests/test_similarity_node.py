"""object_similarity through its services: store, query with the A/B/C decision, bad
trees rejected with a reason, and the library survives a restart."""

import math
import os
import threading

from grasp_bringup import cell_description, runner
from grasp_bringup.testing import call_service, spin_until, write_cell
from grasp_common.store import Store
from grasp_learner.learner_core import POSITION, PersistentLearner
from grasp_msgs.msg import MedialAxisTree
from grasp_msgs.srv import QuerySimilarObject, StoreObject

NODE = {
    'name': 'object_similarity',
    'package': 'grasp_similarity',
    'executable': 'object_similarity',
    'parameters': ['package://grasp_similarity/config/object_similarity.yaml'],
}
LEDGE_5 = MedialAxisTree(parent=[-1, 0, 0], branch_length=[0.0, 0.052, 0.052])


def start(tmp_path, store, node, spec=NODE):
    cell = runner.Cell(
        cell_description.load(write_cell(tmp_path, [spec])), env=dict(os.environ, CELL_STORE=store)
    )
    outcome = {}
    thread = threading.Thread(target=lambda: outcome.update(result=cell.run()), daemon=True)
    thread.start()
    probe = node.create_client(QuerySimilarObject, 'object_similarity/query')
    for _ in range(15):  # endpoints of an earlier node linger until their lease ends
        assert not outcome, f'object_similarity died: {outcome}'
        probe.wait_for_service(timeout_sec=2.0)
        future = probe.call_async(QuerySimilarObject.Request(tree=LEDGE_5))
        if spin_until(node, future.done, 2.0):
            break
    return cell, thread


def query(node, tree):
    client = node.create_client(QuerySimilarObject, 'object_similarity/query')
    return call_service(node, client, QuerySimilarObject.Request(tree=tree))


def test_store_query_reject_and_restart(ros_node, tmp_path):
    store_path = str(tmp_path / 'cell.db')
    PersistentLearner(Store(store_path), 'ledge_5', POSITION)  # what a stored object names
    cell, thread = start(tmp_path, store_path, ros_node)
    try:
        empty = query(ros_node, LEDGE_5)
        assert (
            empty.success
            and not empty.found
            and empty.decision == QuerySimilarObject.Request.CASE_C
        )
        store = ros_node.create_client(StoreObject, 'object_similarity/store')
        unknown = call_service(
            ros_node,
            store,
            StoreObject.Request(object_name='ledge_5', tree=LEDGE_5, learner_id='nobody'),
        )
        assert not unknown.success and "no position learner 'nobody'" in unknown.message
        assert not query(ros_node, LEDGE_5).found  # nothing of it kept
        stored = call_service(
            ros_node,
            store,
            StoreObject.Request(object_name='ledge_5', tree=LEDGE_5, learner_id='ledge_5'),
        )
        assert stored.success, stored.message
        near = query(ros_node, MedialAxisTree(parent=[-1, 0, 0], branch_length=[0.0, 0.05, 0.053]))
        assert near.found and near.object_name == 'ledge_5' and near.learner_id == 'ledge_5'
        assert (
            near.decision == QuerySimilarObject.Request.CASE_A
            and abs(near.distance - 0.003) < 1e-9
        )
        longer = query(
            ros_node, MedialAxisTree(parent=[-1, 0, 0], branch_length=[0.0, 0.081, 0.081])
        )
        assert longer.decision == QuerySimilarObject.Request.CASE_B, longer.message
        tee = query(
            ros_node, MedialAxisTree(parent=[-1, 0, 0, 0], branch_length=[0.0, 0.08, 0.08, 0.1])
        )
        assert tee.decision == QuerySimilarObject.Request.CASE_C, tee.message
        for parent, lengths, reason in (
            ([], [], 'empty tree'),
            ([-1, 2, 1], [0.0, 0.01, 0.01], 'not an earlier'),
            ([-1, 0], [0.0, math.nan], 'finite'),
        ):
            bad = query(ros_node, MedialAxisTree(parent=parent, branch_length=lengths))
            assert not bad.success and reason in bad.message
        bad_store = call_service(
            ros_node,
            store,
            StoreObject.Request(object_name='x', tree=MedialAxisTree(), learner_id='x'),
        )
        assert not bad_store.success and 'empty tree' in bad_store.message
        assert all(code is None for code in cell.exit_codes().values())
    finally:
        cell.request_stop('restart')
        thread.join(30.0)
    cell, thread = start(tmp_path, store_path, ros_node)
    try:
        again = query(ros_node, LEDGE_5)
        assert again.found and again.object_name == 'ledge_5' and again.distance == 0.0
    finally:
        cell.request_stop('test over')
        thread.join(30.0)


def test_tree_limits_are_parameters(ros_node, tmp_path):
    limits = tmp_path / 'limits.yaml'
    limits.write_text(
        '/**:\n  ros__parameters:\n    max_tree_nodes: 10\n    max_branch_length: 0.5\n'
    )
    spec = dict(NODE, parameters=NODE['parameters'] + [str(limits)])
    cell, thread = start(tmp_path, str(tmp_path / 'cell.db'), ros_node, spec)
    try:
        chain = MedialAxisTree(parent=[-1] + list(range(11)), branch_length=[0.0] + [0.01] * 11)
        big = query(ros_node, chain)
        assert not big.success and '12 nodes: more than max_tree_nodes 10' in big.message
        long = query(ros_node, MedialAxisTree(parent=[-1, 0], branch_length=[0.0, 0.6]))
        assert not long.success and 'max_branch_length 0.5 m' in long.message
        assert query(ros_node, LEDGE_5).success
    finally:
        cell.request_stop('test over')
        thread.join(30.0)
