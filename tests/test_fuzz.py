"""Fuzz the whole default cell: every topic, service and action its nodes offer gets inputs
that hypothesis builds from the interface's type (NaN, inf, 1e308, negative times, any
text, any length up to 8, with hints that reach past the first check). No input may end a
node, hang it, go unanswered or be refused without a reason, and nothing non-finite may
reach the store. The campaign here is short (CELL_FUZZ_EXAMPLES inputs per interface,
default 8); `./cell bench fuzz` runs a longer one and writes its figures.
"""

import math
import os

import pytest

from grasp_bringup import fuzz_campaign
from grasp_bringup.testing import fuzzed_cell
from grasp_msgs.srv import SelectAction

EXAMPLES = int(os.environ.get('CELL_FUZZ_EXAMPLES', '8'))
# interfaces every default cell has (the campaign fuzzes whatever the graph offers)
EXPECTED = {
    '/sim/spawn_object',
    '/execute_grasp',
    '/learn_grasp',
    '/gripper_controller/gripper_cmd',
    '/object_similarity/query',
    '/vision/observation',
    '/joint_states',
    '/clock',
}


@pytest.fixture(scope='module')
def cell(tmp_path_factory):
    store = str(tmp_path_factory.mktemp('fuzz') / 'cell.db')
    for the_cell, campaign, outcome in fuzzed_cell(store):
        yield the_cell, campaign, store, outcome


@pytest.mark.slow
def test_every_interface_survives_fuzzed_input_and_the_store_stays_finite(cell):
    the_cell, campaign, store, outcome = cell
    assert fuzz_campaign.prepare(campaign, EXPECTED), campaign.interfaces()
    interfaces = campaign.interfaces()
    kinds = {kind for kind, *_ in interfaces}
    assert kinds == {'service', 'action', 'topic'}, interfaces
    names = {name for _, name, *_ in interfaces}
    tally = campaign.run(EXAMPLES, action_examples=max(2, EXAMPLES // 3))
    report = tally.markdown() + '\n' + '\n'.join(map(str, campaign.findings))
    assert not campaign.dead(), report
    assert tally.total('crash') == 0 and tally.total('hang') == 0, report
    assert tally.total('unexplained') == 0, report
    assert set(tally.rows) == names, report
    assert tally.total('rejected') > 0 and tally.total('accepted') > 0, report
    assert 'result' not in outcome, outcome  # the runner saw no node die
    assert fuzz_campaign.check_store(store) == []
    # and the learners still answer a good question with a finite answer
    select = campaign.node.create_client(SelectAction, 'orientation_learner/select_action')
    request = SelectAction.Request(state=[0.04, 0.1, -0.1, 0.2, -0.2], greedy=True)
    answer = select.call(request, timeout_sec=20.0)
    assert answer is not None and answer.success, answer
    assert all(math.isfinite(v) for v in answer.action)
