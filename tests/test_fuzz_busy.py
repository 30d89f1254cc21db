"""Fuzz the cell while it learns (issue 44): a learn_grasp goal runs while a second client
feeds every service of the cell that does not change the world (the learners', the
similarity library's, the vision's, the supervisor's own) with hypothesis's inputs, sends
more goals, and calls the action protocol's own services of learn_grasp with unknown goal
ids. The goal must still end, every trial it counted must be in the store, each protocol
call must get the answer the ROS 2 action design gives it, and no node may die or hang.
Then a goal cancelled as its first step's feedback arrives ends CANCELED with its trials.
"""

import uuid

import pytest
from action_msgs.msg import GoalInfo, GoalStatus, GoalStatusArray
from action_msgs.srv import CancelGoal
from unique_identifier_msgs.msg import UUID

from grasp_bringup import fuzz_campaign
from grasp_bringup.testing import fuzzed_cell
from grasp_common.action_client import SafeActionClient
from grasp_common.store import Store
from grasp_msgs.action import LearnGrasp
from grasp_msgs.srv import RemoveObject, SpawnObject

SendGoal, GetResult = LearnGrasp.Impl.SendGoalService, LearnGrasp.Impl.GetResultService

EXAMPLES = 3
# what would change the world or the arm under the running goal: not this test's inputs
# (test_fuzz feeds them to an idle cell)
WORLD = ('/sim/', '/execute_grasp', '/move_hand_camera', '_controller/', '/kamon_learner/')
ACTION = '/learn_grasp/_action/'


@pytest.fixture(scope='module')
def busy_cell(tmp_path_factory):
    store = str(tmp_path_factory.mktemp('busy') / 'cell.db')
    for _cell, campaign, outcome in fuzzed_cell(store):
        yield campaign, store, outcome


def goal_id():
    return UUID(uuid=list(uuid.uuid4().bytes))


def object_and_learner(campaign, name):
    """``name`` spawned at a random pose, and a learn_grasp client that sees its server."""
    spawn = campaign.node.create_client(SpawnObject, 'sim/spawn_object')
    spawned = call(campaign, spawn, SpawnObject.Request(name=name, random_pose=True))
    assert spawned.success, spawned.message
    client = SafeActionClient(campaign.node, LearnGrasp, 'learn_grasp')
    assert client.wait_for_server(timeout_sec=60.0)
    return spawned, client


def call(campaign, client, request, timeout=20.0):
    future = client.call_async(request)
    assert campaign._wait(future, timeout), f'{client.srv_name} did not answer'
    return future.result()


@pytest.mark.slow
def test_a_learning_goal_ends_and_commits_while_its_cell_is_fuzzed(busy_cell):
    campaign, store, outcome = busy_cell
    assert fuzz_campaign.prepare(campaign, {'/learn_grasp', '/orientation_learner/learn'})
    node = campaign.node
    spawned, client = object_and_learner(campaign, 'ledge_3')
    sent = client.send_goal_async(LearnGrasp.Goal(object_name='ledge_3', steps_max=4))
    assert campaign._wait(sent, 30.0) and sent.result().accepted
    result = sent.result().get_result_async()

    # the action protocol's own services, called as a client library would not
    protocol = SafeActionClient(node, LearnGrasp, 'learn_grasp')
    send_goal = node.create_client(SendGoal, ACTION + 'send_goal')
    cancel = node.create_client(CancelGoal, ACTION + 'cancel_goal')
    get_result = node.create_client(GetResult, ACTION + 'get_result')
    for client_ in (send_goal, cancel, get_result):
        assert client_.wait_for_service(timeout_sec=30.0), client_.srv_name
    # one goal at a time: a second goal, by the raw service or the library, is rejected
    raw = SendGoal.Request(goal_id=goal_id())
    raw.goal = LearnGrasp.Goal(object_name='ledge_5', steps_max=1)
    assert not call(campaign, send_goal, raw).accepted
    again = protocol.send_goal_async(LearnGrasp.Goal(object_name='l_shape', steps_max=1))
    assert campaign._wait(again, 30.0) and not again.result().accepted
    # an unknown goal id: no goal to cancel, no result to give
    unknown = call(campaign, cancel, CancelGoal.Request(goal_info=GoalInfo(goal_id=goal_id())))
    assert unknown.return_code == CancelGoal.Response.ERROR_UNKNOWN_GOAL_ID
    assert not unknown.goals_canceling
    answer = call(campaign, get_result, GetResult.Request(goal_id=goal_id()))
    assert answer.status == GoalStatus.STATUS_UNKNOWN
    # a status topic written by someone else must not end the goal
    status = node.create_publisher(GoalStatusArray, ACTION + 'status', 10)
    fake = GoalStatus(goal_info=GoalInfo(goal_id=sent.result().goal_id))
    fake.status = GoalStatus.STATUS_ABORTED
    status.publish(GoalStatusArray(status_list=[fake]))

    # every service that leaves the world alone, fuzzed while the goal runs
    services = [
        name
        for kind, name, *_ in campaign.interfaces()
        if kind == 'service' and not any(part in name for part in WORLD)
    ]
    assert '/orientation_learner/learn' in services and '/object_similarity/query' in services
    campaign.run(EXAMPLES, only=set(services))
    report = campaign.tally.markdown() + '\n' + '\n'.join(map(str, campaign.findings))
    assert campaign.tally.total('crash') == 0 and campaign.tally.total('hang') == 0, report
    assert campaign.tally.total('unexplained') == 0, report
    assert not result.done() or result.result().status != GoalStatus.STATUS_UNKNOWN

    assert campaign._wait(result, 600.0), 'the goal did not end'
    ended = result.result()
    assert ended.status == GoalStatus.STATUS_SUCCEEDED, ended.result.message
    assert 1 <= ended.result.trials <= 4
    assert len(Store(store).trials('ledge_3')) == ended.result.trials  # every one committed
    # cancelling a goal that has ended: refused as terminated, and again
    info = GoalInfo(goal_id=sent.result().goal_id)
    for _ in range(2):
        late = call(campaign, cancel, CancelGoal.Request(goal_info=info))
        assert late.return_code == CancelGoal.Response.ERROR_GOAL_TERMINATED, late
    # its result is still given to a client that asks late
    late = call(campaign, get_result, GetResult.Request(goal_id=info.goal_id))
    assert late.status == GoalStatus.STATUS_SUCCEEDED and late.result.trials == ended.result.trials
    assert not campaign.dead() and 'result' not in outcome, outcome
    assert fuzz_campaign.check_store(store) == []
    remove = node.create_client(RemoveObject, 'sim/remove_object')
    assert call(campaign, remove, RemoveObject.Request(object_id=spawned.object_id)).success


@pytest.mark.slow
def test_a_goal_cancelled_at_a_steps_feedback_ends_canceled_with_its_trials(busy_cell):
    # the supervisor takes a cancel between trials: one sent as a step's feedback arrives
    # (the trial just valued and learned) ends the goal CANCELED at the next trial's end
    # at the latest, with every trial it made committed and counted. ledge_bolt: its centre
    # of mass 20 mm off the centre of area, the first grasps of a fresh cell are not optimal
    campaign, store, outcome = busy_cell
    spawned, client = object_and_learner(campaign, 'ledge_bolt')
    handle, steps, cancels = {}, [], []

    def on_feedback(message):
        steps.append(message.feedback.step)
        if len(steps) == 1 and 'goal' in handle:
            cancels.append(handle['goal'].cancel_goal_async())

    sent = client.send_goal_async(
        LearnGrasp.Goal(object_name='ledge_bolt', steps_max=30), feedback_callback=on_feedback
    )
    assert campaign._wait(sent, 30.0) and sent.result().accepted
    handle['goal'] = sent.result()
    result = sent.result().get_result_async()
    assert campaign._wait(result, 600.0), 'the cancelled goal did not end'
    assert cancels and campaign._wait(cancels[0], 30.0)
    assert cancels[0].result().return_code == CancelGoal.Response.ERROR_NONE
    ended = result.result()
    assert ended.status == GoalStatus.STATUS_CANCELED, ended.result.message
    answer = ended.result
    assert answer.message.startswith('canceled after') and 1 <= answer.trials <= 2, answer
    assert len(Store(store).trials('ledge_bolt')) == answer.trials
    assert not campaign.dead() and 'result' not in outcome, outcome
