"""The action types: the mirrors equal control_msgs' field for field; the choice; what a
GripperCommand position means."""

import types

import pytest

from grasp_common import interfaces
from grasp_msgs.action import FollowJointTrajectory as TrajectoryMirror
from grasp_msgs.action import GripperCommand as Mirror

MIRRORS = {'GripperCommand': Mirror, 'FollowJointTrajectory': TrajectoryMirror}


@pytest.mark.parametrize('name', list(interfaces.CONTROL_MSGS))
def test_the_mirror_has_control_msgs_fields_in_order(name):
    assert interfaces.fields(MIRRORS[name]) == interfaces.CONTROL_MSGS[name]


def test_a_changed_mirror_would_be_seen():
    shape = interfaces.fields(TrajectoryMirror)
    assert shape['Result'] == (('error_code', 'int32'), ('error_string', 'string'))
    assert 'JointTolerance' in shape and 'JointComponentTolerance' in shape


@pytest.mark.parametrize('name', list(interfaces.CONTROL_MSGS))
def test_control_msgs_where_installed_has_the_same_fields(name):
    control_msgs = pytest.importorskip('control_msgs.action')  # on a ROS install
    assert interfaces.fields(getattr(control_msgs, name)) == interfaces.fields(MIRRORS[name])


def test_the_result_codes_are_control_msgs_ones():
    r = TrajectoryMirror.Result
    codes = (r.SUCCESSFUL, r.INVALID_GOAL, r.INVALID_JOINTS, r.OLD_HEADER_TIMESTAMP)
    assert codes + (r.PATH_TOLERANCE_VIOLATED, r.GOAL_TOLERANCE_VIOLATED) == (
        0,
        -1,
        -2,
        -3,
        -4,
        -5,
    )


def importer(with_control_msgs):
    fake = types.SimpleNamespace(
        GripperCommand='control_msgs GripperCommand',
        FollowJointTrajectory='control_msgs FollowJointTrajectory',
    )

    def import_module(name):
        if name == 'control_msgs.action':
            if with_control_msgs:
                return fake
            raise ModuleNotFoundError("No module named 'control_msgs'")
        return __import__(name, fromlist=['GripperCommand', 'FollowJointTrajectory'])

    return import_module


@pytest.mark.parametrize(
    ('choice', 'installed', 'chosen'),
    [
        ('auto', True, 'control_msgs'),
        ('auto', False, 'grasp_msgs'),
        ('control_msgs', True, 'control_msgs'),
        ('grasp_msgs', True, 'grasp_msgs'),
        ('grasp_msgs', False, 'grasp_msgs'),
    ],
)
def test_the_choice(choice, installed, chosen):
    action, name = interfaces.action_type('GripperCommand', choice, importer(installed))
    assert name == chosen
    assert (action is Mirror) == (chosen == 'grasp_msgs')
    action, name = interfaces.action_type('FollowJointTrajectory', choice, importer(installed))
    assert name == chosen
    assert (action is TrajectoryMirror) == (chosen == 'grasp_msgs')


@pytest.mark.parametrize(
    ('choice', 'reason'), [('control_msgs', 'not installed'), ('x', 'one of')]
)
def test_bad_choices_say_why(choice, reason):
    with pytest.raises(ValueError, match='gripper_action_type .*' + reason):
        interfaces.action_type('GripperCommand', choice, importer(False), 'gripper_action_type')


def test_franka_reads_half_the_opening():
    # franka_gripper's gripper_action: command.position is each finger's travel
    assert interfaces.command_position(0.08, 'half_opening') == pytest.approx(0.04)
    assert interfaces.opening_from(0.015, 'half_opening') == pytest.approx(0.03)
    assert interfaces.command_position(0.08, 'opening') == pytest.approx(0.08)


@pytest.mark.parametrize('meaning', list(interfaces.GRIPPER_POSITIONS))
def test_the_conversion_goes_back_and_forth(meaning):
    for opening in (0.0, 0.013, 0.08):
        position = interfaces.command_position(opening, meaning)
        assert interfaces.opening_from(position, meaning) == pytest.approx(opening)


def test_an_unknown_meaning_is_refused():
    with pytest.raises(KeyError):
        interfaces.command_position(0.08, 'per_mille')
