"""The cell description: which nodes a cell runs, with which parameters, in which namespace.

One YAML file describes a cell; both ``./cell up`` (the process runner) and
``cell.launch.py`` (for ROS installs) read it through :func:`load`. Format::

    namespace: ""              # optional, applied to every node
    use_sim_time: true         # optional default for every node (default true)
    nodes:
      - name: sim              # node name, also the log prefix
        package: grasp_sim
        executable: sim_node
        parameters: [sim.yaml] # files: relative to this YAML, absolute, or
                               #   package://PKG/PATH (in PKG's share directory)
        use_sim_time: false    # per-node override
        arguments: []          # extra command-line arguments, before --ros-args
        remappings: {from: to}

This module has no rclpy import; package:// paths are resolved with ament_index_python.
"""

import dataclasses
import os
import re

import yaml

from grasp_bringup.security import enclave_of

_NAME = re.compile(r'^[A-Za-z_][A-Za-z0-9_]*$')
_NAMESPACE = re.compile(r'^(/?[A-Za-z_][A-Za-z0-9_]*)*/?$')
_NODE_KEYS = {
    'name',
    'package',
    'executable',
    'parameters',
    'use_sim_time',
    'arguments',
    'remappings',
}
_TOP_KEYS = {'namespace', 'use_sim_time', 'nodes'}


class CellDescriptionError(ValueError):
    """The cell description is malformed; the message says where."""


@dataclasses.dataclass
class NodeSpec:
    name: str
    package: str
    executable: str
    parameters: list
    use_sim_time: bool
    arguments: list
    remappings: dict
    # this node's own namespace ('/': the root), in place of the cell's (a fleet's cells)
    namespace: str = None

    @property
    def label(self):
        """The node's name in logs and exit codes: with its own namespace, if it has one."""
        return f'{self.namespace.strip("/")}/{self.name}' if self.namespace else self.name

    def enclave(self, namespace):
        """The node process's SROS2 enclave (its fully qualified name: grasp_bringup.security),
        in the cell's ``namespace`` unless it has its own."""
        return enclave_of(self.namespace if self.namespace is not None else namespace, self.name)

    def ros_arguments(self, namespace):
        """Return the ``--ros-args`` part of the node's command line."""
        args = ['--ros-args', '-r', f'__node:={self.name}']
        namespace = self.namespace if self.namespace is not None else namespace
        if namespace and namespace != '/':
            args += ['-r', f'__ns:={namespace}']
        # its identity under DDS security; without security only a name on the graph
        args += ['--enclave', self.enclave(namespace)]
        for path in self.parameters:
            args += ['--params-file', path]
        args += ['-p', f'use_sim_time:={"true" if self.use_sim_time else "false"}']
        for src, dst in self.remappings.items():
            args += ['-r', f'{src}:={dst}']
        return args


@dataclasses.dataclass
class CellDescription:
    namespace: str
    nodes: list


def resolve_package_path(path, where):
    """``package://PKG/PATH``: PATH in PKG's share directory."""
    package, _, relative = path[len('package://') :].partition('/')
    from ament_index_python.packages import PackageNotFoundError, get_package_share_directory

    try:
        share = get_package_share_directory(package)
    except PackageNotFoundError:
        raise CellDescriptionError(f"{where}: package '{package}' not found") from None
    return os.path.join(share, relative)


def _resolve_path(path, base_dir, where):
    if not isinstance(path, str) or not path:
        raise CellDescriptionError(f'{where}: parameter file must be a non-empty string')
    if path.startswith('package://'):
        resolved = resolve_package_path(path, where)
    else:
        resolved = path if os.path.isabs(path) else os.path.join(base_dir, path)
    if not os.path.isfile(resolved):
        raise CellDescriptionError(f'{where}: parameter file {path} not found ({resolved})')
    return os.path.abspath(resolved)


def _node(entry, index, default_sim_time, base_dir):
    where = f'nodes[{index}]'
    if not isinstance(entry, dict):
        raise CellDescriptionError(f'{where}: must be a mapping')
    unknown = set(entry) - _NODE_KEYS
    if unknown:
        raise CellDescriptionError(f'{where}: unknown keys {sorted(unknown)}')
    for key in ('name', 'package', 'executable'):
        if not isinstance(entry.get(key), str) or not entry[key]:
            raise CellDescriptionError(f"{where}: '{key}' must be a non-empty string")
    if not _NAME.match(entry['name']):
        raise CellDescriptionError(f"{where}: node name '{entry['name']}' is not a valid ROS name")
    where = f"node '{entry['name']}'"
    params = entry.get('parameters', [])
    if isinstance(params, str):
        params = [params]
    if not isinstance(params, list):
        raise CellDescriptionError(f"{where}: 'parameters' must be a list of files")
    arguments = entry.get('arguments', [])
    if not isinstance(arguments, list) or not all(isinstance(a, str) for a in arguments):
        raise CellDescriptionError(f"{where}: 'arguments' must be a list of strings")
    remappings = entry.get('remappings', {})
    if not isinstance(remappings, dict) or not all(
        isinstance(k, str) and isinstance(v, str) for k, v in remappings.items()
    ):
        raise CellDescriptionError(f"{where}: 'remappings' must map names to names")
    use_sim_time = entry.get('use_sim_time', default_sim_time)
    if not isinstance(use_sim_time, bool):
        raise CellDescriptionError(f"{where}: 'use_sim_time' must be true or false")
    return NodeSpec(
        name=entry['name'],
        package=entry['package'],
        executable=entry['executable'],
        parameters=[_resolve_path(p, base_dir, where) for p in params],
        use_sim_time=use_sim_time,
        arguments=arguments,
        remappings=remappings,
    )


def parse(data, base_dir='.'):
    """Validate a loaded YAML document and return a :class:`CellDescription`."""
    if not isinstance(data, dict):
        raise CellDescriptionError('the cell description must be a YAML mapping')
    unknown = set(data) - _TOP_KEYS
    if unknown:
        raise CellDescriptionError(f'unknown top-level keys {sorted(unknown)}')
    namespace = data.get('namespace') or ''
    if not isinstance(namespace, str) or not _NAMESPACE.match(namespace):
        raise CellDescriptionError(f"'namespace' {namespace!r} is not a valid ROS namespace")
    if namespace and not namespace.startswith('/'):
        namespace = '/' + namespace
    default_sim_time = data.get('use_sim_time', True)
    if not isinstance(default_sim_time, bool):
        raise CellDescriptionError("'use_sim_time' must be true or false")
    nodes = data.get('nodes')
    if not isinstance(nodes, list) or not nodes:
        raise CellDescriptionError("'nodes' must be a non-empty list")
    specs = [_node(entry, i, default_sim_time, base_dir) for i, entry in enumerate(nodes)]
    names = [s.name for s in specs]
    duplicated = sorted({n for n in names if names.count(n) > 1})
    if duplicated:
        raise CellDescriptionError(f'node names used twice: {duplicated}')
    return CellDescription(
        namespace=namespace.rstrip('/') if namespace != '/' else '', nodes=specs
    )


def load(path):
    """Read and validate a cell description file."""
    try:
        with open(path) as stream:
            data = yaml.safe_load(stream)
    except OSError as error:
        raise CellDescriptionError(f'cannot read {path}: {error.strerror}') from None
    except yaml.YAMLError as error:
        mark = getattr(error, 'problem_mark', None)
        at = f' at line {mark.line + 1}' if mark else ''
        raise CellDescriptionError(f'{path} is not valid YAML{at}') from None
    return parse(data, os.path.dirname(os.path.abspath(path)))


def recorder_node(path):
    """A cell_recorder node for a cell, writing its topics to the MCAP file `path` (its
    parameter file is written next to it); ./cell learn --record and ./cell up --record."""
    settings = os.path.splitext(path)[0] + '_recorder.yaml'
    with open(settings, 'w') as f:
        yaml.safe_dump({'/**': {'ros__parameters': {'path': os.path.abspath(path)}}}, f)
    return NodeSpec(
        name='cell_recorder',
        package='grasp_bringup',
        executable='cell_recorder',
        parameters=[settings],
        use_sim_time=False,
        arguments=[],
        remappings={},
    )
