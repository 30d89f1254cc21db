"""The default cell's SROS2 policy (config/sros2/cell_policy.xml) against the running cell.

The pip path's Fast DDS has no security plugins, so nothing here enforces the policy (a
ROS install does: docs/fleet.md). What is checked: every node process runs under the
enclave of its name; the policy grants each enclave what its nodes use on the graph, and
nothing more (but the operator's enclave); and the guards hold: only the executor commands
the arm and the gripper, only the supervisor sends the executor grasps.
"""

import os
import threading

import pytest

from grasp_bringup import cell_description, graph_policy, runner, security

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, 'src', 'grasp_bringup', 'config')
POLICY = os.path.join(CONFIG, 'sros2', 'cell_policy.xml')
CELL = os.path.join(CONFIG, 'cell.yaml')


def committed():
    with open(POLICY) as stream:
        return security.from_xml(stream.read())


# ------------------------------------------------------------------ the policy alone
def test_the_policy_file_reads_back_as_it_is_written():
    policy = committed()
    assert security.from_xml(security.to_xml(policy)) == policy
    with open(POLICY) as stream:
        assert security.to_xml(policy) == stream.read(), 'regenerate it: ./cell policy'


def test_the_committed_policy_keeps_the_guards_and_names_only_the_cells_nodes():
    policy = committed()
    assert security.guard_violations(policy, ['']) == []
    cell = cell_description.load(CELL)
    enclaves = {spec.enclave(cell.namespace) for spec in cell.nodes}
    assert set(policy) == enclaves | {security.OPERATOR}
    executor = policy['/grasp_executor']
    assert '/arm_controller/joint_trajectory' in executor['publish']
    assert '/gripper_controller/gripper_cmd' in executor['call']
    assert '/execute_grasp' in policy['/grasp_supervisor']['call']
    assert '/execute_grasp' in executor['execute']


def test_a_grant_that_breaks_a_guard_is_found_also_through_a_pattern():
    policy = committed()
    policy['/grasp_supervisor']['publish'].add('/arm_controller/joint_trajectory')
    policy['/hand_camera_vision']['call'].add('/*')  # a DDS pattern: every action
    wrong = security.guard_violations(policy, [''])
    assert ('/grasp_supervisor', 'publish', '/arm_controller/joint_trajectory') in wrong
    assert ('/hand_camera_vision', 'call', '/execute_grasp') in wrong
    assert ('/hand_camera_vision', 'call', '/gripper_controller/gripper_cmd') in wrong
    # in a fleet, the guards hold in each cell's namespace
    fleet = {'/cell_1/grasp_supervisor': security.empty()}
    fleet['/cell_1/grasp_supervisor']['call'].add('/cell_1/gripper_controller/gripper_cmd')
    assert security.guard_violations(fleet, ['/cell_1']) == [
        ('/cell_1/grasp_supervisor', 'call', '/cell_1/gripper_controller/gripper_cmd')
    ]


@pytest.mark.parametrize(
    'text, problem',
    [
        ('<policy', 'not a policy'),
        ('<policy version="0.1.0"><enclaves/></policy>', 'version 0.2.0'),
        ('<policy version="0.2.0"><enclaves/></policy>', 'no enclave'),
        (
            '<policy version="0.2.0"><enclaves><enclave path="/a"><profiles>'
            '<profile ns="/" node="a"><topics publish="DENY"><topic>/x</topic></topics>'
            '</profile></profiles></enclave></enclaves></policy>',
            'only ALLOW',
        ),
        (
            '<policy version="0.2.0"><enclaves><enclave path="/a"><profiles>'
            '<profile ns="/" node="a"><topics publish="ALLOW"><topic>x</topic></topics>'
            '</profile></profiles></enclave></enclaves></policy>',
            'fully qualified',
        ),
        (
            '<policy version="0.2.0"><enclaves><enclave path="/a"><profiles>'
            '<profile ns="/" node="a"><topics call="ALLOW"><topic>/x</topic></topics>'
            '</profile></profiles></enclave></enclaves></policy>',
            'is not a rule',
        ),
    ],
)
def test_a_bad_policy_file_is_refused_with_the_reason(text, problem):
    with pytest.raises(security.PolicyError, match=problem):
        security.from_xml(text)


def test_every_node_of_a_description_runs_under_the_enclave_of_its_name():
    cell = cell_description.load(CELL)
    for spec in cell.nodes:
        args = spec.ros_arguments(cell.namespace)
        assert args[args.index('--enclave') + 1] == f'/{spec.name}'
    spec = cell.nodes[0]
    assert spec.enclave('/cell_1') == f'/cell_1/{spec.name}'


# ------------------------------------------------------------------ the running cell
@pytest.fixture(scope='module')
def running(tmp_path_factory, ros_node):
    description = cell_description.load(CELL)
    env = dict(os.environ, CELL_STORE=str(tmp_path_factory.mktemp('policy') / 'cell.db'))
    cell = runner.Cell(description, env=env)
    thread = threading.Thread(target=cell.run, daemon=True)
    thread.start()
    yield description
    cell.request_stop('tests over')
    thread.join(60.0)


def test_the_policy_grants_what_the_running_cell_uses_and_nothing_more(running, ros_node):
    expected = {spec.enclave(running.namespace) for spec in running.nodes}
    used = graph_policy.settled_snapshot(
        ros_node, expected, timeout=180.0, ignore={ros_node.get_name()}
    )
    assert set(used) == expected  # each process under its enclave, companions included
    policy = committed()
    assert security.missing(policy, used) == [], 'used but not granted: ./cell policy'
    granted = {e: g for e, g in policy.items() if e != security.OPERATOR}
    assert security.missing(used, granted) == [], 'granted but not used: ./cell policy'
    assert security.guard_violations(used, ['']) == []


def test_in_the_fleet_policy_no_cell_reaches_into_another_cell():
    with open(os.path.join(CONFIG, 'sros2', 'fleet_policy.xml')) as stream:
        policy = security.from_xml(stream.read())
    cells = ['/cell_0', '/cell_1']
    assert security.guard_violations(policy, cells) == []
    for enclave, grants in policy.items():
        own = [c for c in cells if enclave.startswith(c + '/')]
        if not own:  # the knowledge nodes and the operator serve every cell
            continue
        others = [c for c in cells if c not in own]
        reached = [
            (kind, name)
            for kind, names in grants.items()
            for name in names
            if any(name.startswith(c + '/') for c in others)
        ]
        assert reached == [], f'{enclave} reaches {reached}'
    assert policy['/cell_1/grasp_executor']['call'] == {
        '/cell_1/arm_controller/follow_joint_trajectory',
        '/cell_1/gripper_controller/gripper_cmd',
    }


@pytest.mark.parametrize(
    'argv, says',
    [
        (['/nonexistent/cell.yaml'], 'cannot read /nonexistent/cell.yaml'),
        (['package://no_such_package/cell.yaml'], "package 'no_such_package' not found"),
        (['--fleet', '/nonexistent/fleet.yaml'], 'cannot read /nonexistent/fleet.yaml'),
    ],
)
def test_a_bad_description_gets_one_line_and_no_cell(argv, says, capsys):
    assert graph_policy.main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith('cell policy: ') and says in err and 'Traceback' not in err
