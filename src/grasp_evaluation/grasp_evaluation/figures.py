"""The figures of ``./cell eval`` from its rows: success and trials per strategy, by
presentation and family, the learning and pairwise tests, and the cell's own word against
the ground truth (grasp_common.truth). Plain functions over the rows ``evaluation`` makes or
reads back from its CSVs (``read_presentations``, ``read_trials``); no simulator, no rclpy.
"""

import csv
import math

import numpy as np

from grasp_common.truth import TRUE_LINE, TRUE_MOVE, TRUE_TILT
from grasp_learner.strategies import SUCCESS_GRADE

LEARNING = ('zhang', 'hybrid')


def summarize(rows, strategies):
    """Per strategy: the protocol's figures (see the module docstring)."""
    table = {}
    for s in strategies:
        mine = [r for r in rows if r['strategy'] == s]
        if not mine:
            continue
        firsts = [r['first_success_trial'] for r in mine if r['first_success_trial']]
        com = [r['com_line_mm'] for r in mine if math.isfinite(r['com_line_mm'])]
        table[s] = dict(
            presentations=len(mine),
            success_within_5=float(np.mean([r['success_within_budget'] for r in mine])),
            final_success=float(np.mean([r['final_success'] for r in mine])),
            final_grade_mean=float(np.mean([r['final_grade'] for r in mine])),
            trials_per_presentation=float(np.mean([r['trials'] for r in mine])),
            trials_to_first_success=float(np.mean(firsts)) if firsts else float('nan'),
            never_successful=int(sum(1 for r in mine if not r['first_success_trial'])),
            com_line_mm_median=float(np.median(com)) if com else float('nan'),
        )
    return table


def by_group(rows, strategies, key):
    """final_success per strategy and value of ``key`` (family, or presentation number)."""
    values = sorted({r[key] for r in rows})
    return {
        s: {
            str(v): float(
                np.mean([r['final_success'] for r in rows if r['strategy'] == s and r[key] == v])
            )
            for v in values
            if any(r['strategy'] == s and r[key] == v for r in rows)
        }
        for s in strategies
    }


def first_trial_by_presentation(rows, strategies):
    """Per strategy and presentation number: how often the presentation's first trial
    succeeded. From the second presentation on, a learner starts from what it learned
    (the object's best grasp); the one-trial baselines start from the same rule each time."""
    return {
        s: {
            str(i): float(
                np.mean(
                    [
                        r['first_success_trial'] == 1
                        for r in rows
                        if r['strategy'] == s and r['iteration'] == i
                    ]
                )
            )
            for i in sorted({r['iteration'] for r in rows if r['strategy'] == s})
        }
        for s in strategies
    }


def learning_test(rows, strategies):
    """Does success rise from an object's first presentation to its last (same seed)?
    Per strategy and measure (``first_trial``: the first trial succeeded; ``final``: the
    final re-execution succeeded): pairs, pairs better at the last, worse at the last,
    and the one-sided exact sign test's p over the pairs that differ (McNemar's)."""
    from scipy.stats import binomtest

    measures = {
        'first_trial': lambda r: r['first_success_trial'] == 1,
        'final': lambda r: bool(r['final_success']),
    }
    result = {}
    for s in strategies:
        by_object = {}
        for r in rows:
            if r['strategy'] == s:
                by_object.setdefault((r['seed'], r['object']), {})[r['iteration']] = r
        pairs = [(p[min(p)], p[max(p)]) for p in by_object.values() if len(p) > 1]
        if not pairs:
            continue
        result[s] = {}
        for name, succeeded in measures.items():
            better = sum(1 for a, b in pairs if succeeded(b) and not succeeded(a))
            worse = sum(1 for a, b in pairs if succeeded(a) and not succeeded(b))
            p = (
                binomtest(better, better + worse, 0.5, alternative='greater').pvalue
                if better + worse
                else 1.0
            )
            result[s][name] = dict(pairs=len(pairs), better=better, worse=worse, p=float(p))
    return result


def com_line_by_family(rows, strategies):
    """Median distance (mm) of the true centre of mass from the reported grasp line, per
    strategy and family (presentations with a final look)."""
    result = {}
    for s in strategies:
        result[s] = {}
        for f in sorted({r['family'] for r in rows}):
            values = [
                r['com_line_mm']
                for r in rows
                if r['strategy'] == s and r['family'] == f and math.isfinite(r['com_line_mm'])
            ]
            if values:
                result[s][f] = float(np.median(values))
    return result


def pairwise(rows, strategies, field='final_grade'):
    """Wilcoxon signed-rank tests of ``field`` on the same presentations (seed,
    iteration, object), zero differences split: (a, b, n, mean a - b, a better, b better, p)."""
    from scipy.stats import wilcoxon

    key = lambda r: (r['seed'], r['iteration'], r['object'])  # noqa: E731
    by = {s: {key(r): float(r[field]) for r in rows if r['strategy'] == s} for s in strategies}
    result = []
    for i, a in enumerate(strategies):
        for b in strategies[i + 1 :]:
            common = sorted(set(by[a]) & set(by[b]))
            diff = np.array([by[a][k] - by[b][k] for k in common])
            try:
                p = float(wilcoxon(diff, zero_method='zsplit').pvalue) if np.any(diff) else 1.0
            except ValueError:
                p = float('nan')
            result.append(
                (
                    a,
                    b,
                    len(common),
                    float(diff.mean()) if len(diff) else float('nan'),
                    int((diff > 0).sum()),
                    int((diff < 0).sum()),
                    p,
                )
            )
    return result


def valuation_errors(trials, d_scale=100.0, tolerance=0.3):
    """Where the self-valuation misjudged, per family, against the ground truth: trials
    valued stable that were not held, held ones valued not stable, and the local
    criterion (the object did not move: Theta_diff + d_scale * D_diff under the tolerance,
    the valuation's and Algorithm 1's defaults) as the camera judged it against the same
    sum from the object's true place before and after the trial."""
    table = {}
    for f in sorted({t['family'] for t in trials}):
        mine = [t for t in trials if t['family'] == f and t['kind'] != 'final']
        if not mine:
            continue
        truly = [
            math.radians(t['turned_truth_deg']) + d_scale * t['moved_truth_mm'] / 1000 <= tolerance
            for t in mine
        ]
        table[f] = dict(
            trials=len(mine),
            stable_not_held=sum(1 for t in mine if t['stable'] and not t['held_truth']),
            held_not_stable=sum(1 for t in mine if t['held_truth'] and not t['stable']),
            # held, but graded under success by the side camera: it hangs in the fingers
            hanging_valued_stable=sum(
                1 for t in mine if t['held_truth'] and t['grade'] < SUCCESS_GRADE and t['stable']
            ),
            firm_valued_unstable=sum(
                1
                for t in mine
                if t['held_truth'] and t['grade'] >= SUCCESS_GRADE and not t['stable']
            ),
            unmoved_valued_moved=sum(
                1 for t, u in zip(mine, truly, strict=True) if t['stable'] and u and not t['local']
            ),
            moved_valued_unmoved=sum(
                1 for t, u in zip(mine, truly, strict=True) if t['stable'] and not u and t['local']
            ),
            truly_unmoved=int(sum(truly)),
        )
    return table


def truly_firm(trial):
    """The ground truth's firm grip: held clear of the table, level, set back unmoved."""
    tilt = trial.get('tilt_truth_deg', float('nan'))
    return bool(
        trial['held_truth']
        and math.isfinite(tilt)
        and tilt <= TRUE_TILT
        and trial['turned_truth_deg'] <= TRUE_TILT
        and trial['moved_truth_mm'] <= TRUE_MOVE
    )


def truth_agreement(trials):
    """Per family, the cell's own word against the ground truth (every strategy's trials but
    the final ones): of the trials the wrist valued stable, how many were truly firm and
    how many of those had their grasp line within TRUE_LINE of the true centre of mass; of
    those it also valued unmoved (``local``: the orientation learner's criteria, from the
    hand camera's views before and after), how many were truly firm; of the trials the side
    camera graded a success (>= 80), how many were truly firm; and the truly firm trials it
    graded below 80."""
    table = {}
    for f in sorted({t['family'] for t in trials}):
        mine = [t for t in trials if t['family'] == f and t['kind'] != 'final']
        if not mine:
            continue
        stable = [t for t in mine if t['stable']]
        graded = [t for t in mine if t['grade'] >= SUCCESS_GRADE]
        table[f] = dict(
            trials=len(mine),
            valued_stable=len(stable),
            stable_truly_firm=sum(truly_firm(t) for t in stable),
            stable_firm_on_line=sum(
                truly_firm(t) and t.get('com_line_truth_mm', math.inf) <= TRUE_LINE for t in stable
            ),
            valued_unmoved=sum(bool(t.get('local')) for t in stable),
            unmoved_truly_firm=sum(truly_firm(t) for t in stable if t.get('local')),
            graded_success=len(graded),
            graded_truly_firm=sum(truly_firm(t) for t in graded),
            firm_graded_below=sum(truly_firm(t) and t['grade'] < SUCCESS_GRADE for t in mine),
        )
    return table


def final_truth(trials, strategies):
    """Per strategy, its final grasps by the ground truth: how many were truly firm
    (:func:`truly_firm`), how many of those on the line (TRUE_LINE of the true centre of
    mass), and the share truly firm by presentation number."""
    table = {}
    for s in strategies:
        mine = [t for t in trials if t['strategy'] == s and t['kind'] == 'final']
        if not mine:
            continue
        firm = [truly_firm(t) for t in mine]
        by = {}
        for t, f in zip(mine, firm, strict=True):
            by.setdefault(str(t['iteration']), []).append(f)
        table[s] = dict(
            finals=len(mine),
            truly_firm=sum(firm),
            on_the_line=sum(
                f and t.get('com_line_truth_mm', math.inf) <= TRUE_LINE
                for t, f in zip(mine, firm, strict=True)
            ),
            truly_firm_by_presentation={k: sum(v) / len(v) for k, v in sorted(by.items())},
        )
    return table


def similarity_decisions(rows):
    """Per family: how often the similarity library answered case A or B with an object of
    the same family or of another, and how often C (a fresh learner), over the learning
    strategies' presentations of objects not seen before in their run."""
    table = {}
    for r in rows:
        if r['strategy'] not in LEARNING or 'known' in r['note']:
            continue
        e = table.setdefault(
            r['family'],
            dict(
                A_same=0,
                A_other=0,
                B_same=0,
                B_other=0,
                C=0,
                final_success_other=[],
                final_success_same=[],
            ),
        )
        case = r.get('similarity') or 'C'
        if case == 'C':
            e['C'] += 1
            continue
        same = r.get('similar_family') == r['family']
        e[f'{case}_{"same" if same else "other"}'] += 1
        e['final_success_same' if same else 'final_success_other'].append(r['final_success'])
    for e in table.values():
        for k in ('final_success_same', 'final_success_other'):
            e[k] = float(np.mean(e[k])) if e[k] else float('nan')
    return table


def read_presentations(path):
    """The rows of a presentations.csv that ``./cell eval`` wrote, with the columns the
    learning figures read typed as it made them."""
    rows = []
    with open(path, newline='') as f:
        for r in csv.DictReader(f):
            try:
                rows.append(
                    dict(
                        r,
                        seed=int(r['seed']),
                        iteration=int(r['iteration']),
                        first_success_trial=int(r['first_success_trial'] or 0),
                        final_success=r['final_success'] == 'True',
                        final_grade=float(r['final_grade']),
                    )
                )
            except (KeyError, ValueError) as error:
                raise ValueError(
                    f'{path}: not a presentations.csv of ./cell eval ({error})'
                ) from None
    if not rows:
        raise ValueError(f'{path}: no presentations')
    return rows


TRIAL_NUMBERS = (
    'grade torque hang grip_shift moved_truth_mm turned_truth_deg tilt_truth_deg com_line_truth_mm'
).split()


def read_trials(path):
    """The rows of a trials.csv that ``./cell eval`` wrote, typed as it made them (a column
    an older run lacks is NaN)."""
    rows = []
    with open(path, newline='') as f:
        for r in csv.DictReader(f):
            row = dict(r, iteration=int(r['iteration']))
            for key in ('stable', 'local', 'held_truth'):
                row[key] = r.get(key) == 'True'
            for key in TRIAL_NUMBERS:
                row[key] = float(r.get(key) or 'nan')
            rows.append(row)
    return rows
