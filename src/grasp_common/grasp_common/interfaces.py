"""Which GripperCommand action type the cell speaks: control_msgs' where it is installed.

A real gripper's controller (ros2_control's GripperActionController, the Robotiq and Franka
hand drivers) serves ``control_msgs/action/GripperCommand``. control_msgs is not on PyPI, so
this workspace also has ``grasp_msgs/action/GripperCommand``, its mirror field for field
(`CONTROL_MSGS_GRIPPER_COMMAND`). The simulator and the executor choose at start with their
``gripper_action_type`` parameter: ``auto`` (control_msgs if importable, else the mirror),
``control_msgs`` (required: an error if missing) or ``grasp_msgs``. Both ends of the action
must speak the same type; `ros2 action info` shows which one a node offers.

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

# control_msgs/action/GripperCommand and control_msgs/msg/GripperCommand of ROS 2 Jazzy
# (control_msgs 5.x): (field, type) in order, as rosidl's get_fields_and_field_types gives
CONTROL_MSGS_GRIPPER_COMMAND = {
    'Goal': (('command', 'control_msgs/GripperCommand'),),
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
    'command': (('position', 'double'), ('max_effort', 'double')),
}


def fields(action):
    """`CONTROL_MSGS_GRIPPER_COMMAND`'s shape of an action type, the package name of the
    nested command message left out (it differs by design)."""
    shape = {
        part: tuple(getattr(action, part).get_fields_and_field_types().items())
        for part in ('Goal', 'Result', 'Feedback')
    }
    command = type(action.Goal().command)
    shape['command'] = tuple(command.get_fields_and_field_types().items())
    shape['Goal'] = tuple((name, kind.split('/')[-1]) for name, kind in shape['Goal'])
    return shape


def gripper_command_type(choice='auto', import_module=importlib.import_module):
    """(the GripperCommand action class, 'control_msgs' or 'grasp_msgs') for a choice of
    `CHOICES`; ValueError for an unknown choice or control_msgs required and missing."""
    if choice not in CHOICES:
        raise ValueError(f"gripper_action_type '{choice}' is not one of {', '.join(CHOICES)}")
    if choice in ('auto', 'control_msgs'):
        try:
            return import_module('control_msgs.action').GripperCommand, 'control_msgs'
        except ImportError:
            if choice == 'control_msgs':
                raise ValueError(
                    'gripper_action_type control_msgs: control_msgs is not installed '
                    '(use auto or grasp_msgs, or install ros-jazzy-control-msgs)'
                ) from None
    return import_module('grasp_msgs.action').GripperCommand, 'grasp_msgs'


def gripper_action_type_parameter(side):
    """The ``gripper_action_type`` parameter of a node on ``side`` 'server' (the
    simulator, standing in for the gripper's controller) or 'client' (the executor)."""
    who = {'server': 'served', 'client': "of the gripper's controller"}[side]
    return Parameter(
        'gripper_action_type',
        'auto',
        f'GripperCommand type {who}: control_msgs where installed (auto), or the mirror',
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
