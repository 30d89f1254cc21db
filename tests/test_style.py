"""The project's Python is ruff-clean: lint and format (ruff.toml: 99 columns, single quotes)."""

import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def ruff(*args):
    return subprocess.run(
        [sys.executable, '-m', 'ruff', *args], cwd=ROOT, capture_output=True, text=True
    )


def test_ruff_check_is_clean():
    result = ruff('check', '--no-cache', '--output-format', 'concise', '.')
    assert result.returncode == 0, result.stdout + result.stderr


def test_ruff_format_leaves_every_file_unchanged():
    result = ruff('format', '--no-cache', '--check', '.')
    assert result.returncode == 0, result.stdout + result.stderr


def test_the_pre_commit_hooks_run_the_same_checks_clean():
    import shlex

    import yaml

    with open(os.path.join(ROOT, '.pre-commit-config.yaml')) as f:
        config = yaml.safe_load(f)
    hooks = [h for repo in config['repos'] for h in repo['hooks']]
    assert {h['id'] for h in hooks} == {'ruff-check', 'ruff-format'}
    for hook in hooks:
        command = shlex.split(hook['entry'])
        # the venv's pinned ruff, as ./cell setup installs it; here the running one
        assert command[0] == '.venv/bin/ruff' and hook['language'] == 'system'
        result = ruff(*command[1:], '--no-cache', '.')
        assert result.returncode == 0, (hook['id'], result.stdout + result.stderr)


def test_the_hosted_ci_workflow_runs_the_container_ci():
    import yaml

    with open(os.path.join(ROOT, '.github', 'workflows', 'docker-ci.yml')) as f:
        workflow = yaml.safe_load(f)
    steps = workflow['jobs']['docker-ci']['steps']
    assert [s['run'] for s in steps if 'run' in s] == ['docker/ci.sh']
    assert os.access(os.path.join(ROOT, 'docker', 'ci.sh'), os.X_OK)


def test_the_container_has_room_for_every_participants_shared_memory():
    import re

    with open(os.path.join(ROOT, 'src', 'grasp_bringup', 'config', 'fastdds.xml')) as f:
        segment = int(re.search(r'<segment_size>(\d+)</segment_size>', f.read()).group(1))
    with open(os.path.join(ROOT, 'docker', 'ci.sh')) as f:
        size = re.search(r'--shm-size "\$\{CELL_SHM_SIZE:-(\d+)g\}"', f.read())
    # two test workers' cells (15 nodes each) and their probes, with room for what killed
    # nodes leave: 40 segments at least (docker's default /dev/shm holds one)
    assert size and int(size.group(1)) * 2**30 >= 40 * segment
