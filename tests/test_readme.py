"""The README is short, and every command it shows exists and takes the flags it shows."""

import os
import re
import subprocess

import pytest

from grasp_bringup.testing import CELL, ROOT

README = os.path.join(ROOT, 'README.md')
# what prints a command's flags: ./cell ARGS
HELP = {
    'learn': ['learn', '--help'],
    'eval': ['eval', '--help'],
    'objects': ['objects', '{}', '--help'],  # the README's own verb: generate, import
    'up': ['up', '--help'],
}


def readme():
    with open(README) as f:
        return f.read()


def commands():
    """Every `./cell ...` command of the README: in inline code and in shell blocks."""
    text = readme()
    found = re.findall(r'`(\./cell [^`]+)`', text)
    for block in re.findall(r'```sh\n(.*?)```', text, re.S):
        found += [line.split('#')[0].strip() for line in block.splitlines()]
    return sorted({c for c in found if c.startswith('./cell')})


def cell_subcommands():
    with open(CELL) as f:
        script = f.read()
    names = set()
    for pattern in re.findall(r'^\s+([a-z|]+)\)', script, re.M):
        names.update(pattern.split('|'))
    return names


def test_readme_is_at_most_200_lines():
    assert len(readme().splitlines()) <= 200


def test_readme_links_resolve():
    for target in re.findall(r'\]\(([^)#]+)\)', readme()):
        if '://' not in target:
            assert os.path.exists(os.path.join(ROOT, target)), target


@pytest.mark.parametrize('command', commands())
def test_readme_command_exists_and_takes_its_flags(command):
    words = command.split()
    sub = words[1]
    assert sub in cell_subcommands(), f'{command}: ./cell has no {sub}'
    if sub in ('bench', 'experiment') and len(words) > 2 and words[2].islower():
        directory = 'benchmarks' if sub == 'bench' else 'experiments'
        assert os.path.isfile(os.path.join(ROOT, directory, words[2] + '.py')), command
    if sub == 'run' and len(words) > 3 and not words[2].startswith(('-', '[')):
        from grasp_bringup import runner

        assert os.access(runner.find_executable(words[2], words[3]), os.X_OK), command
        return  # what follows are the node's own ROS arguments
    flags = {re.sub(r'[^a-z-]', '', w) for w in words if w.lstrip('[').startswith('--')}
    if not flags or sub not in HELP:
        return
    asked = [w.format(words[2]) for w in HELP[sub]]
    result = subprocess.run([CELL, *asked], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert result.returncode == 0, result.stderr
    accepted = set(re.findall(r'--[a-z-]+', result.stdout + result.stderr))
    assert flags <= accepted, f'{command}: {sorted(flags - accepted)} not accepted'


@pytest.mark.parametrize(
    'sub, directory', [('bench', 'benchmarks'), ('experiment', 'experiments')]
)
def test_readme_names_every_script_and_only_scripts(sub, directory):
    row = next(line for line in readme().splitlines() if line.startswith(f'| `./cell {sub} '))
    named = set(re.findall(r'`([a-z_0-9]+)`', row.split('|')[2]))
    present = {f[:-3] for f in os.listdir(os.path.join(ROOT, directory)) if f.endswith('.py')}
    assert named == present


def test_headline_results_are_what_the_result_files_say():
    from grasp_bringup import headline

    assert headline.current(readme()) == headline.render(ROOT), (
        'the README headline results are stale: run ./cell results'
    )


def test_headline_results_follow_a_new_eval(tmp_path):
    import shutil

    from grasp_bringup import headline

    for source in headline.SOURCES:
        shutil.copytree(os.path.join(ROOT, source), tmp_path / source)
    shutil.copy(README, tmp_path / 'README.md')
    rows = (tmp_path / headline.EVAL_TEST / 'presentations.csv').read_text().splitlines()
    flipped = [rows[0]] + [
        r.replace(',True,True,', ',False,True,', 1) if r.startswith('zhang,') else r
        for r in rows[1:]
    ]
    (tmp_path / headline.EVAL_TEST / 'presentations.csv').write_text('\n'.join(flipped) + '\n')
    assert headline.refresh(str(tmp_path))
    train = headline.train_success(str(tmp_path))['zhang']
    # each strategy's train figure from the first train run that holds it
    runs = [headline.final_success(str(tmp_path / d)) for d in headline.EVAL_TRAIN]
    merged = headline.train_success(str(tmp_path))
    for k, run in enumerate(runs):
        earlier = set().union(*runs[:k])
        assert all(merged[s] == run[s] for s in run if s not in earlier)
    assert set(merged) == set().union(*runs)
    assert f'`zhang` 0.00 / {train:.2f}' in (tmp_path / 'README.md').read_text()
