"""The real-cell description (config/cell_real.yaml) is complete and means what it says:
no simulator, wall time, a monitor that expects exactly its nodes, remappings of names the
nodes really use, and parameters the nodes really declare."""

import importlib
import os
import re
from pathlib import Path

import yaml

from grasp_bringup import cell_description

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, 'src', 'grasp_bringup', 'config')
REAL = os.path.join(CONFIG, 'cell_real.yaml')
PARAMS = os.path.join(CONFIG, 'cell_real_params.yaml')


def entry_module(package, executable):
    """The module of PKG's console script EXE (setup.cfg, or setup.py for C extensions)."""
    for name in ('setup.cfg', 'setup.py'):
        path = os.path.join(ROOT, 'src', package, name)
        text = Path(path).read_text() if os.path.exists(path) else ''
        found = re.search(rf"^\s*'?{executable} = ([\w.]+):main'?,?$", text, re.M)
        if found:
            return found.group(1)
    raise AssertionError(f'{package} has no executable {executable}')


def test_the_real_cell_has_every_node_but_the_simulator_on_wall_time():
    real = cell_description.load(REAL)
    default = cell_description.load(os.path.join(CONFIG, 'cell.yaml'))
    assert 'grasp_sim' not in {n.package for n in real.nodes}
    assert all(not n.use_sim_time for n in real.nodes)  # a real arm has no /clock
    optional = {'side_camera_vision'}  # a side camera is for Kamon's grade only
    assert {n.name for n in real.nodes} == {n.name for n in default.nodes} - {'sim'} - optional
    expected = yaml.safe_load(Path(PARAMS).read_text())['cell_monitor']['ros__parameters'][
        'expected_nodes'
    ]
    assert sorted(expected) == sorted(n.name for n in real.nodes)


def test_remappings_name_what_the_nodes_use_and_parameters_are_declared():
    real = cell_description.load(REAL)
    sections = yaml.safe_load(Path(PARAMS).read_text())
    for node in real.nodes:
        module = importlib.import_module(entry_module(node.package, node.executable))
        source = Path(module.__file__).read_text()
        for name in node.remappings:
            assert f"'{name}'" in source, f'{node.name} uses no name {name!r}: a remap of nothing'
        declared = {p.name for p in module.PARAMETERS}
        for key in sections.get(node.name, {}).get('ros__parameters', {}):
            assert key in declared, f'{node.name} declares no parameter {key!r}'
    assert set(sections) <= {n.name for n in real.nodes}


def test_no_description_remaps_an_action():
    # ROS 2 Jazzy applies no remapping rule to an action's name (ros2/ros2#1312): such a
    # remapping would silently leave the node on its default name
    rows = Path(os.path.join(ROOT, 'docs', 'interfaces.md')).read_text()
    actions = set(re.findall(r'^\| `([^`]+)` \(action\)', rows, re.M))
    assert {'gripper_controller/gripper_cmd', 'learn_grasp'} <= actions
    for name in os.listdir(CONFIG):
        if name.endswith('.yaml') and 'nodes' in (
            yaml.safe_load(Path(os.path.join(CONFIG, name)).read_text()) or {}
        ):
            for node in cell_description.load(os.path.join(CONFIG, name)).nodes:
                remapped = {src.strip('/').removeprefix('~/') for src in node.remappings}
                assert not remapped & actions, f'{name}: {node.name} remaps an action'
