"""Which action types the cell speaks: control_msgs' where it is installed.

A real gripper's controller (ros2_control's GripperActionController, the Robotiq and Franka
hand drivers) serves ``control_msgs/action/GripperCommand``; joint_trajectory_controller
serves ``control_msgs/action/FollowJointTrajectory``. control_msgs is not on PyPI, so this
workspace also has ``grasp_msgs/action/GripperCommand`` and
``grasp_msgs/action/FollowJointTrajectory``, their mirrors field for field
(`CONTROL_MSGS`). The simulator and the executor choose at start with their
``gripper_action_type`` and ``trajectory_action_type`` parameters: ``auto`` (control_msgs
if importable, else the mirror), ``control_msgs`` (required: an error if missing) or
``grasp_msgs``. Both ends of an action must speak the same type; `ros2 action info` shows
which one a node offers.

What ``command.position`` means differs between drivers, not only its name: the finger
opening (the simulator; a GripperActionController on a joint that is the gap), half of it,
each finger's travel (franka_gripper's ``gripper_action``), or a Robotiq 2F's knuckle joint
angle in rad (ros2_robotiq_gripper's GripperActionController). Both ends say which with
``gripper.command_position`` (`GripperPosition`); the executor converts by it.
"""

import dataclasses
import importlib

from grasp_common.parameters import Parameter

CHOICES = ('auto', 'control_msgs', 'grasp_msgs')

# what a GripperCommand's position can be (GripperPosition)
GRIPPER_POSITIONS = ('opening', 'half_opening', 'knuckle_angle')

_POINT = 'trajectory_msgs/JointTrajectoryPoint'
_MULTI_POINT = 'trajectory_msgs/MultiDOFJointTrajectoryPoint'
# control_msgs' actions of ROS 2 Jazzy (control_msgs 5.x), as rosidl's
# get_fields_and_field_types gives them, with their package's own message types unqualified
# (the mirrors' package differs by design): per action, its parts and the messages of the
# package that they hold, (field, type) in order
CONTROL_MSGS = {
    'GripperCommand': {
        'Goal': (('command', 'GripperCommand'),),
        'Result': (
            ('position', 'double'),
            ('effort', 'double'),
            ('stalled', 'boolean'),
            ('reached_goal', 'boolean'),
        ),
        'Feedback': (
            ('position', 'double'),
            ('effort', 'double'),
            ('stalled', 'boolean'),
            ('reached_goal', 'boolean'),
        ),
        'GripperCommand': (('position', 'double'), ('max_effort', 'double')),
    },
    'FollowJointTrajectory': {
        'Goal': (
            ('trajectory', 'trajectory_msgs/JointTrajectory'),
            ('multi_dof_trajectory', 'trajectory_msgs/MultiDOFJointTrajectory'),
            ('path_tolerance', 'sequence<JointTolerance>'),
            ('component_path_tolerance', 'sequence<JointComponentTolerance>'),
            ('goal_tolerance', 'sequence<JointTolerance>'),
            ('component_goal_tolerance', 'sequence<JointComponentTolerance>'),
            ('goal_time_tolerance', 'builtin_interfaces/Duration'),
        ),
        'Result': (('error_code', 'int32'), ('error_string', 'string')),
        'Feedback': (
            ('header', 'std_msgs/Header'),
            ('joint_names', 'sequence<string>'),
            ('desired', _POINT),
            ('actual', _POINT),
            ('error', _POINT),
            ('multi_dof_joint_names', 'sequence<string>'),
            ('multi_dof_desired', _MULTI_POINT),
            ('multi_dof_actual', _MULTI_POINT),
            ('multi_dof_error', _MULTI_POINT),
        ),
        'JointTolerance': (
            ('name', 'string'),
            ('position', 'double'),
            ('velocity', 'double'),
            ('acceleration', 'double'),
        ),
        'JointComponentTolerance': (
            ('joint_name', 'string'),
            ('component', 'uint16'),
            ('position', 'double'),
            ('velocity', 'double'),
            ('acceleration', 'double'),
        ),
    },
}


def fields(action, import_module=importlib.import_module):
    """`CONTROL_MSGS`'s shape of an action type (control_msgs' or a mirror)."""
    package = action.__module__.split('.')[0]

    def shape(message):
        return tuple(
            (name, kind.replace(f'{package}/', ''))
            for name, kind in message.get_fields_and_field_types().items()
        )

    result = {part: shape(getattr(action, part)) for part in ('Goal', 'Result', 'Feedback')}
    messages = import_module(f'{package}.msg')
    for name in CONTROL_MSGS[action.__name__]:
        if name not in result:
            result[name] = shape(getattr(messages, name))
    return result


def action_type(name, choice='auto', import_module=importlib.import_module, parameter=None):
    """(the action class ``name`` of control_msgs or its mirror, 'control_msgs' or
    'grasp_msgs') for a choice of `CHOICES`; ValueError for an unknown choice or
    control_msgs required and missing. ``parameter`` names the choice in errors."""
    parameter = parameter or f'the {name} type'
    if choice not in CHOICES:
        raise ValueError(f"{parameter} '{choice}' is not one of {', '.join(CHOICES)}")
    if choice in ('auto', 'control_msgs'):
        try:
            return getattr(import_module('control_msgs.action'), name), 'control_msgs'
        except ImportError:
            if choice == 'control_msgs':
                raise ValueError(
                    f'{parameter} control_msgs: control_msgs is not installed '
                    '(use auto or grasp_msgs, or install ros-jazzy-control-msgs)'
                ) from None
    return getattr(import_module('grasp_msgs.action'), name), 'grasp_msgs'


def chosen_action_types(values):
    """{action: (class, package)} of the actions a node speaks, each chosen by its
    `action_type_parameter` in ``values`` (the node's declared parameter values)."""
    return {
        action: action_type(action, values[name], parameter=name)
        for action, (name, _) in _TYPE_PARAMETERS.items()
    }


# per action: the parameter that chooses its type, and whose controller serves it
_TYPE_PARAMETERS = {
    'GripperCommand': ('gripper_action_type', "the gripper's controller"),
    'FollowJointTrajectory': ('trajectory_action_type', "the arm's controller"),
}


def action_type_parameter(action, side):
    """The parameter that chooses the type of ``action`` (a `CONTROL_MSGS` name) on a node
    on ``side`` 'server' (the simulator, standing in for the controller) or 'client'."""
    name, controller = _TYPE_PARAMETERS[action]
    who = {'server': 'served', 'client': f'of {controller}'}[side]
    return Parameter(
        name,
        'auto',
        f'{action} type {who}: control_msgs where installed (auto), or the mirror',
        choices=CHOICES,
    )


def gripper_position_parameters(side):
    """The ``gripper.command_position`` parameter, what the GripperCommand's position means
    for the node on ``side`` 'server' (the simulator) or 'client' (the executor), and the
    knuckle's ``gripper.stroke`` and ``gripper.closed_angle`` (`GripperPosition`)."""
    who = {'server': 'served', 'client': "of the gripper's controller"}[side]
    d = GripperPosition()
    return (
        Parameter(
            'gripper.command_position',
            d.meaning,
            f'position in the GripperCommand {who}: the finger opening, half of it '
            "(franka_gripper), or a Robotiq 2F's knuckle angle",
            choices=GRIPPER_POSITIONS,
        ),
        Parameter('gripper.stroke', d.stroke, 'knuckle_angle: the opening at angle 0', 'm', 0.0),
        Parameter(
            'gripper.closed_angle',
            d.closed_angle,
            "knuckle_angle: the angle that closes the fingertips (the driver's "
            'gripper_closed_position)',
            'rad',
            0.0,
        ),
    )


def gripper_position(values, meaning=None):
    """The `GripperPosition` of a node's parameter ``values`` (``meaning``: instead of
    ``gripper.command_position``)."""
    return GripperPosition(
        meaning or values['gripper.command_position'],
        values['gripper.stroke'],
        values['gripper.closed_angle'],
    )


@dataclasses.dataclass(frozen=True)
class GripperPosition:
    """What a gripper's position (a GripperCommand's, or a joint's) means, as a map to and
    from the finger opening (m).

    ``opening``: the opening itself. ``half_opening``: half of it, each finger's travel
    (franka_gripper). ``knuckle_angle``: a Robotiq 2F's knuckle joint (rad), 0 wide open at
    ``stroke`` and ``closed_angle`` with the fingertips together, linear in between, as
    ros2_robotiq_gripper's hardware interface maps that angle linearly onto the gripper's
    position register (whose counts are even steps of the stroke): an opening beyond the
    stroke is commanded as angle 0. The 2F-85's defaults: 85 mm, 0.7929 rad."""

    meaning: str = 'opening'
    stroke: float = 0.085  # m
    closed_angle: float = 0.7929  # rad

    def __post_init__(self):
        if self.meaning not in GRIPPER_POSITIONS:
            raise ValueError(
                f'gripper position {self.meaning!r}: one of {", ".join(GRIPPER_POSITIONS)}'
            )
        if not (self.stroke > 0 and self.closed_angle > 0):
            raise ValueError(
                f'gripper stroke {self.stroke} m and closed angle {self.closed_angle} rad: '
                'both must be positive'
            )

    def command(self, opening):
        """The position that means a finger ``opening`` (m)."""
        opening = float(opening)
        if self.meaning == 'half_opening':
            return 0.5 * opening
        if self.meaning == 'knuckle_angle':
            return self.closed_angle * min(max(1.0 - opening / self.stroke, 0.0), 1.0)
        return opening

    def opening(self, position):
        """The finger opening (m) that a ``position`` means."""
        position = float(position)
        if self.meaning == 'half_opening':
            return 2.0 * position
        if self.meaning == 'knuckle_angle':
            return self.stroke * (1.0 - position / self.closed_angle)
        return position
