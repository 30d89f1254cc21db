"""The README's headline results, generated from the result files of ./cell eval and learn.

The README holds a small table between two markers; this module renders it from the
committed outputs named in SOURCES (each written by `./cell eval ... --out DIR` or
`./cell learn --out DIR`). `./cell eval` and `./cell learn` call `refresh` when they end,
so a run that writes into one of these directories updates the README;
`./cell results` does the same by hand, and tests/test_readme.py fails when the table is
not what the files say.
"""

import csv
import json
import os

BEGIN = '<!-- headline results: made by ./cell results from the files named; do not edit -->'
END = '<!-- end of headline results -->'
EVAL_TEST = 'docs/results/headline/test'
# the train split's runs, the first one's strategies first: a change that touches one
# strategy may be re-run for it alone (the others' code did not change)
EVAL_TRAIN = ('docs/results/headline/train',)
# runs of the default learn job, the same command each: through the node graph a run is
# not repeatable (timing decides what the learners see), so the table gives their spread
LEARN = (
    'docs/results/headline/learn',
    'docs/results/headline/learn_b',
    'docs/results/headline/learn_c',
)
SOURCES = (EVAL_TEST, *EVAL_TRAIN, *LEARN)


def _read_csv(path):
    with open(path, newline='') as f:
        return list(csv.DictReader(f))


def final_success(directory):
    """{strategy: share of presentations whose reported grasp succeeded} of an eval run."""
    by = {}
    for row in _read_csv(os.path.join(directory, 'presentations.csv')):
        by.setdefault(row['strategy'], []).append(row['final_success'] == 'True')
    return {s: sum(v) / len(v) for s, v in by.items()}


def train_success(root):
    """final_success over the EVAL_TRAIN runs: each strategy from the first run that has it."""
    merged = {}
    for directory in EVAL_TRAIN:
        for strategy, value in final_success(os.path.join(root, directory)).items():
            merged.setdefault(strategy, value)
    return merged


def learn_run(directory):
    """(presentations optimal, presentations, trials, wall s of learning) of a learn job's
    learn.csv, or None when there is none. Optimal: the cell's word checked against the
    true centre of mass (``truly_optimal``) where the file has it."""
    path = os.path.join(directory, 'learn.csv')
    if not os.path.isfile(path):
        return None
    rows = _read_csv(path)
    return (
        sum(r.get('truly_optimal', r['success']) == 'True' for r in rows),
        len(rows),
        sum(int(r['trials']) for r in rows),
        sum(float(r['wall_s']) for r in rows),
    )


def _span(values, form):
    """'a' or 'a–b' of the smallest and largest value."""
    low, high = (form.format(v) for v in (min(values), max(values)))
    return low if low == high else f'{low}–{high}'


def _summary(directory):
    with open(os.path.join(directory, 'summary.json')) as f:
        return json.load(f)


def render(root):
    """The table (with its markers) from the result files under ``root``."""
    lines = [BEGIN, '', '| study | result | source |', '|---|---|---|']
    test_dir = os.path.join(root, EVAL_TEST)
    if os.path.isdir(test_dir) and all(os.path.isdir(os.path.join(root, d)) for d in EVAL_TRAIN):
        test, train = final_success(test_dir), train_success(root)
        summary = _summary(test_dir)
        figures = ', '.join(
            f'`{s}` {test[s]:.2f} / {train[s]:.2f}' for s in summary['strategies'] if s in train
        )
        p = next(
            (
                w['p']
                for w in summary['wilcoxon_final_grade']
                if {w['a'], w['b']} == {'zhang', 'heuristic'}
            ),
            None,
        )
        wilcoxon = '' if p is None else f'; zhang against heuristic on the test split p = {p:.2g}'
        lines.append(
            f'| held-out objects: final success, test / train split ({summary["objects"]} '
            f'test objects never tuned on) | {figures}{wilcoxon} | [{EVAL_TEST}]({EVAL_TEST}/'
            f'report.md) (`{summary["command"]}`, {summary["commit"]}); train: '
            + ', '.join(f'[{d}]({d}/report.md)' for d in EVAL_TRAIN)
            + ' |'
        )
    runs = [learn_run(os.path.join(root, d)) for d in LEARN]
    runs = [(d, r) for d, r in zip(LEARN, runs, strict=True) if r is not None]
    if runs:
        optimal = ', '.join(str(r[0]) for _, r in runs)
        presentations = sorted({r[1] for _, r in runs})
        trials = _span([r[2] for _, r in runs], '{:d}')
        wall = _span([r[3] for _, r in runs], '{:.0f}')
        lines.append(
            f'| `./cell learn` (defaults), {len(runs)} run{"s" if len(runs) > 1 else ""} | '
            f'{optimal} of {"/".join(map(str, presentations))} presentations optimal, '
            f'{trials} trials in {wall} s of learning | '
            + ', '.join(f'[{d}]({d}/learn.csv)' for d, _ in runs)
            + ' |'
        )
    lines += ['', END]
    return '\n'.join(lines)


def current(readme_text):
    """The table as the README has it (markers included), or None."""
    if BEGIN not in readme_text or END not in readme_text:
        return None
    start = readme_text.index(BEGIN)
    return readme_text[start : readme_text.index(END, start) + len(END)]


def refresh(root):
    """Rewrite the README's table from the files; True when it changed."""
    path = os.path.join(root, 'README.md')
    with open(path) as f:
        text = f.read()
    old = current(text)
    if old is None:
        return False
    new = render(root)
    if new == old:
        return False
    with open(path, 'w') as f:
        f.write(text.replace(old, new))
    return True


def main(argv=None):
    root = os.environ.get('CELL_ROOT', os.getcwd())
    changed = refresh(root)
    print('README.md: headline results ' + ('updated' if changed else 'unchanged'))
    return 0
