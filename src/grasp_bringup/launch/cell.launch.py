"""Launch a cell from its YAML description on a ROS install.

Usage: ros2 launch grasp_bringup cell.launch.py [cell:=PATH] [fleet:=PATH [cells:=N] [part:=P]]

Reads the same description as ``./cell up`` (grasp_bringup.cell_description), so both
start the same nodes with the same parameters. ``fleet:=PATH``: a fleet description
(grasp_bringup.fleet, e.g. config/fleet.yaml) in place of the cell; ``cells:=N`` overrides
its number of cells; ``part:=knowledge`` or ``part:=cell_K``: only that part of the fleet
(what one machine of a fleet across machines runs, docs/fleet.md).
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction, RegisterEventHandler, Shutdown
from launch.event_handlers import OnProcessExit
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from grasp_bringup import cell_description, fleet


def _nodes(context):
    fleet_path = LaunchConfiguration('fleet').perform(context)
    if fleet_path:
        cells = LaunchConfiguration('cells').perform(context)
        description = fleet.load(fleet_path, int(cells) if cells else None)
        part = LaunchConfiguration('part').perform(context)
        if part:
            description = fleet.part(description, part)
    else:
        description = cell_description.load(LaunchConfiguration('cell').perform(context))
    actions = []
    for spec in description.nodes:
        namespace = spec.namespace if spec.namespace is not None else description.namespace
        node = Node(
            package=spec.package,
            executable=spec.executable,
            name=spec.name,
            namespace=namespace or None,
            output='screen',
            arguments=spec.arguments,
            ros_arguments=['--enclave', spec.enclave(description.namespace)],  # SROS2 identity
            parameters=[*spec.parameters, {'use_sim_time': spec.use_sim_time}],
            remappings=list(spec.remappings.items()),
        )
        actions.append(node)
        # like ./cell up: when one node dies, the whole cell stops
        actions.append(
            RegisterEventHandler(
                OnProcessExit(
                    target_action=node, on_exit=[Shutdown(reason=f"node '{spec.label}' exited")]
                )
            )
        )
    return actions


def generate_launch_description():
    default = os.path.join(get_package_share_directory('grasp_bringup'), 'config', 'cell.yaml')
    return LaunchDescription(
        [
            DeclareLaunchArgument(
                'cell', default_value=default, description='cell description YAML'
            ),
            DeclareLaunchArgument(
                'fleet', default_value='', description='fleet description YAML (not the cell)'
            ),
            DeclareLaunchArgument(
                'cells', default_value='', description="number of the fleet's cells"
            ),
            DeclareLaunchArgument(
                'part', default_value='', description="only 'knowledge' or 'cell_K' of the fleet"
            ),
            OpaqueFunction(function=_nodes),
        ]
    )
