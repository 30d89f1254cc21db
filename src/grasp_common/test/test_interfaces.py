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
    half = interfaces.GripperPosition('half_opening')
    assert half.command(0.08) == pytest.approx(0.04)
    assert half.opening(0.015) == pytest.approx(0.03)
    assert interfaces.GripperPosition().command(0.08) == pytest.approx(0.08)


def test_a_robotiq_reads_its_knuckle_angle():
    # ros2_robotiq_gripper: 0 rad wide open, gripper_closed_position (0.7929) closed, linear
    knuckle = interfaces.GripperPosition('knuckle_angle')
    assert knuckle.command(0.085) == pytest.approx(0.0)
    assert knuckle.command(0.0) == pytest.approx(0.7929)
    assert knuckle.command(0.0425) == pytest.approx(0.7929 / 2)
    assert knuckle.command(0.10) == 0.0  # beyond the stroke: as wide as it goes
    assert knuckle.opening(0.7929 * 0.2) == pytest.approx(0.068)
    other = interfaces.GripperPosition('knuckle_angle', stroke=0.14, closed_angle=0.7)
    assert other.command(0.07) == pytest.approx(0.35)  # a 2F-140 of another calibration


@pytest.mark.parametrize('meaning', interfaces.GRIPPER_POSITIONS)
def test_the_conversion_goes_back_and_forth(meaning):
    position = interfaces.GripperPosition(meaning)
    for opening in (0.0, 0.013, 0.08):
        assert position.opening(position.command(opening)) == pytest.approx(opening)


@pytest.mark.parametrize(
    ('fields', 'message'),
    [
        (dict(meaning='per_mille'), "'per_mille': one of opening, half_opening"),
        (dict(meaning='knuckle_angle', stroke=0.0), 'both must be positive'),
        (dict(closed_angle=float('nan')), 'both must be positive'),
    ],
)
def test_a_bad_gripper_position_is_refused(fields, message):
    with pytest.raises(ValueError, match=message):
        interfaces.GripperPosition(**fields)


def test_the_parameters_build_the_position():
    values = {p.name: p.default for p in interfaces.gripper_position_parameters('client')}
    assert interfaces.gripper_position(values) == interfaces.GripperPosition()
    values['gripper.command_position'] = 'knuckle_angle'
    assert interfaces.gripper_position(values).command(0.0) == pytest.approx(0.7929)
