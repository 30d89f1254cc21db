"""A real cell installs without the simulator: the packages its description runs need
neither grasp_sim nor pybullet, by colcon's own reading of their package.xml files, and
every one of its nodes' modules imports with both missing."""

import os
import subprocess
import sys
from importlib.metadata import entry_points

from grasp_bringup import cell_description

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REAL = os.path.join(ROOT, 'src', 'grasp_bringup', 'config', 'cell_real.yaml')
SIMULATION = ('grasp_sim', 'grasp_evaluation', 'pybullet', 'pybullet_data')


def test_colcon_needs_no_simulator_for_the_real_cell(tmp_path):
    packages = sorted({n.package for n in cell_description.load(REAL).nodes} | {'grasp_bringup'})
    colcon = os.path.join(os.path.dirname(sys.executable), 'colcon')
    listed = subprocess.run(
        [
            colcon,
            '--log-base',
            str(tmp_path),
            'list',
            '--names-only',
            '--base-paths',
            'src',
            '--packages-up-to',
            *packages,
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    assert set(packages) <= set(listed), listed
    assert not set(listed) & set(SIMULATION), listed
    assert 'grasp_msgs' in listed  # the closure is real: the interfaces come with it


def entry_module(package, executable):
    """The module name of PKG's console script EXE, as installed (not imported here)."""
    for entry in entry_points(group='console_scripts'):
        if entry.name == executable and entry.dist is not None and entry.dist.name == package:
            return entry.value.partition(':')[0]
    raise LookupError(f'no executable {executable} in package {package}')


def test_every_node_of_the_real_cell_imports_without_the_simulator():
    modules = [entry_module(n.package, n.executable) for n in cell_description.load(REAL).nodes]
    script = (
        'import sys\n'
        f'for name in {SIMULATION!r}:\n'
        '    sys.modules[name] = None  # import fails, as where it is not installed\n'
        f'for module in {modules!r}:\n'
        '    __import__(module)\n'
    )
    done = subprocess.run([sys.executable, '-c', script], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    # and the blocking is real: the simulator's node does not import so
    blocked = script.replace(repr(modules), repr(['grasp_sim.sim_node']))
    assert subprocess.run([sys.executable, '-c', blocked], capture_output=True).returncode != 0
