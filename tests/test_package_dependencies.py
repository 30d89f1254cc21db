"""Every package.xml declares exactly what its code imports.

A real cell installs some packages and not others (no grasp_sim, no pybullet, on a real
arm); rosdep and colcon know a package's needs only from its package.xml. This walks every
import of every Python file of each package (its module, its launch files, its tests),
maps it to the rosdep key a package.xml names it by, and compares: a code import that is
not declared, or a declared run dependency that no code imports, fails the test.
"""

import ast
import os
import sys
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SRC = os.path.join(ROOT, 'src')

# Python module -> rosdep key, for what is not a ROS package of the same name. The pip-only
# ones (pybullet, ikpy, hypothesis' pin) are installed from requirements.txt here.
KEYS = {
    'numpy': 'python3-numpy',
    'scipy': 'python3-scipy',
    'cv2': 'python3-opencv',
    'skimage': 'python3-skimage',
    'yaml': 'python3-yaml',
    'hypothesis': 'python3-hypothesis',
    'pybullet': 'python3-pybullet',
    'pybullet_data': 'python3-pybullet',
    'ikpy': 'python3-ikpy',
    'matplotlib': 'python3-matplotlib',
    'pytest': 'python3-pytest',
    'mcap': 'python3-mcap',
    'psycopg': 'python3-psycopg',
    'trimesh': 'python3-trimesh',
}
# ROS packages imported by their own name
ROS = {
    'rclpy',
    'rcl_interfaces',
    'rosgraph_msgs',
    'builtin_interfaces',
    'std_msgs',
    'std_srvs',
    'geometry_msgs',
    'sensor_msgs',
    'trajectory_msgs',
    'action_msgs',
    'unique_identifier_msgs',
    'ament_index_python',
    'rosidl_parser',
    'launch',
    'launch_ros',
}
# declared for the build or the message runtime, imported by nothing
BUILD_ONLY = {'rosidl_default_runtime'}
# imported only where present, and why
OPTIONAL = {
    'grasp_executor': {
        'python3-pybullet'
    },  # the default URDF when robot_description_file is empty
}


def packages():
    return sorted(
        p
        for p in os.listdir(SRC)
        if os.path.exists(os.path.join(SRC, p, 'package.xml'))
        and os.path.isdir(os.path.join(SRC, p, p))
    )


def declared(package):
    root = ElementTree.parse(os.path.join(SRC, package, 'package.xml')).getroot()
    run = {e.text.strip() for tag in ('depend', 'exec_depend') for e in root.iter(tag)}
    test = {e.text.strip() for e in root.iter('test_depend')}
    return run, test


def imports(directory):
    """{top-level module: [file, ...]} of every import in the .py files under directory."""
    found = {}
    for base, _, files in os.walk(directory):
        for name in files:
            if not name.endswith('.py'):
                continue
            path = os.path.join(base, name)
            for node in ast.walk(ast.parse(Path(path).read_text(), path)):
                if isinstance(node, ast.Import):
                    modules = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                    modules = [node.module]
                else:
                    continue
                for module in modules:
                    found.setdefault(module.split('.')[0], []).append(os.path.relpath(path, ROOT))
    return found


def keys(found, package, directory):
    """{rosdep key: files} for the imports that are dependencies (not stdlib, not itself,
    not a helper module beside the importing file)."""
    result, unknown = {}, []
    for module, files in found.items():
        if module == package or module in sys.stdlib_module_names:
            continue
        if all(
            os.path.exists(os.path.join(ROOT, os.path.dirname(f), module + '.py')) for f in files
        ):
            continue
        if module.startswith('grasp_') or module in ROS:
            key = module
        elif module in KEYS:
            key = KEYS[module]
        else:
            unknown.append(f'{module} ({files[0]})')
            continue
        result.setdefault(key, []).extend(files)
    assert not unknown, f'imports with no rosdep key in this test: {", ".join(unknown)}'
    return result


@pytest.mark.parametrize('package', packages())
def test_package_xml_declares_exactly_what_the_code_imports(package):
    run, test = declared(package)
    code = keys(imports(os.path.join(SRC, package, package)), package, package)
    launch = os.path.join(SRC, package, 'launch')
    if os.path.isdir(launch):
        for key, files in keys(imports(launch), package, launch).items():
            code.setdefault(key, []).extend(files)
    optional = OPTIONAL.get(package, set())
    missing = {k: v[0] for k, v in code.items() if k not in run | optional}
    assert not missing, f'{package}: imported but not in package.xml: {missing}'
    unused = run - set(code) - BUILD_ONLY
    assert not unused, f'{package}: declared but imported by no code: {sorted(unused)}'
    tests = keys(imports(os.path.join(SRC, package, 'test')), package, 'test')
    missing_tests = {k: v[0] for k, v in tests.items() if k not in run | test | optional}
    assert not missing_tests, f'{package}: tests import undeclared {missing_tests}'


def test_the_executor_needs_no_simulator():
    """A real cell installs the executor without pybullet or grasp_sim (issue 16)."""
    run, _ = declared('grasp_executor')
    assert not {'grasp_sim', 'python3-pybullet'} & run
    code = imports(os.path.join(SRC, 'grasp_executor', 'grasp_executor'))
    assert 'grasp_sim' not in code
    # its only pybullet import is the default URDF's lookup, made when no URDF is given
    assert code.get('pybullet_data', []) == ['src/grasp_executor/grasp_executor/grasp_executor.py']
