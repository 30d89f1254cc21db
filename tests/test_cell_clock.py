"""The default cell runs on sim time exactly where a node reads the clock.

A node with ``use_sim_time`` takes every /clock message (about 300 us of CPU each in
rclpy): the nodes that never read the clock run without it. If a node's code starts to
read the clock, this test names it, so that it is given sim time again.
"""

import ast
import os
import re
from pathlib import Path

from grasp_bringup import cell_description

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CELL = os.path.join(ROOT, 'src', 'grasp_bringup', 'config', 'cell.yaml')
# Calls that read the node's clock (a timer without an explicit clock runs on it).
READS_CLOCK = re.compile(
    r'get_clock\(\)|self\.now\(\)|create_timer\((?![^)]*clock=)|create_rate\('
)
# Nodes that read the clock on purpose on wall time, and why.
WALL_TIME = {
    'cell_monitor': 'reports every period of wall time: a stopped /clock must not stop it'
}


def entry_points():
    """{(package, executable): module path} from every package's setup.cfg or setup.py."""
    found = {}
    for package in os.listdir(os.path.join(ROOT, 'src')):
        for name in ('setup.cfg', 'setup.py'):
            setup = os.path.join(ROOT, 'src', package, name)
            if not os.path.exists(setup):
                continue
            pattern = r"^\s*'?(\w+) = ([\w.]+):\w+'?,?$"
            for exe, module in re.findall(pattern, Path(setup).read_text(), re.M):
                path = os.path.join(ROOT, 'src', package, *module.split('.')) + '.py'
                found[(package, exe)] = path
    return found


def project_modules(path):
    """``path`` and the project modules it imports (one level: the nodes' helpers)."""
    paths = [path]
    for node in ast.walk(ast.parse(Path(path).read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith('grasp_'):
            package, *rest = node.module.split('.')
            base = os.path.join(ROOT, 'src', package, package, *rest)
            candidates = [base + '.py'] + [os.path.join(base, a.name + '.py') for a in node.names]
            paths += [c for c in candidates if os.path.exists(c)]
    return paths


def reads_clock(path):
    return any(READS_CLOCK.search(open(p).read()) for p in project_modules(path))


def test_every_node_that_reads_the_clock_has_sim_time_and_no_other():
    cell = cell_description.load(CELL)
    modules = entry_points()
    wrong = []
    for spec in cell.nodes:
        path = modules[(spec.package, spec.executable)]
        if spec.name == 'sim':
            assert not spec.use_sim_time, 'the simulator is the clock'
            continue
        needs = reads_clock(path) and spec.name not in WALL_TIME
        if needs != spec.use_sim_time:
            wrong.append(
                f'{spec.name}: use_sim_time {spec.use_sim_time}, but its code '
                f'{"reads" if needs else "never reads"} the clock'
            )
    assert not wrong, '; '.join(wrong)
    assert any(spec.use_sim_time for spec in cell.nodes if spec.name == 'grasp_executor')


def test_the_check_sees_a_clock_read(tmp_path):
    module = tmp_path / 'node.py'
    module.write_text('class N:\n    def f(self):\n        return self.get_clock().now()\n')
    assert reads_clock(str(module))
    module.write_text(
        'class N:\n    def f(self):\n        self.create_timer(1.0, self.g, '
        'clock=Clock(clock_type=STEADY))\n'
    )
    assert not reads_clock(str(module))
