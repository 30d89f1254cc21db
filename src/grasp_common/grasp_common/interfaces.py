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
opening (the simulator; a GripperActionController on a joint that is the gap) or half of it,
each finger's travel (franka_gripper's ``gripper_action``). Both ends say which with
``gripper.command_position`` (`GRIPPER_POSITIONS`); the executor converts by it.
"""

import importlib

from grasp_common.parameters import Parameter

CHOICES = ('auto', 'control_msgs', 'grasp_msgs')

# what a GripperCommand's position is, as a multiple of the finger opening (m per m)
GRIPPER_POSITIONS = {'opening': 1.0, 'half_opening': 0.5}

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


def gripper_position_parameter(side):
    """The ``gripper.command_position`` parameter: what the GripperCommand's position means
    for the node on ``side`` 'server' (the simulator) or 'client' (the executor)."""
    who = {'server': 'served', 'client': "of the gripper's controller"}[side]
    return Parameter(
        'gripper.command_position',
        'opening',
        f'position in the GripperCommand {who}: the finger opening, or half of it '
        '(franka_gripper)',
        choices=tuple(GRIPPER_POSITIONS),
    )


def command_position(opening, meaning):
    """The GripperCommand position (m) that means a finger ``opening`` (m)."""
    return float(opening) * GRIPPER_POSITIONS[meaning]


def opening_from(position, meaning):
    """The finger opening (m) that a GripperCommand ``position`` (m) means."""
    return float(position) / GRIPPER_POSITIONS[meaning]
