"""``./cell eval``: every grasp strategy on the same objects, poses and seeds, side by side.

Strategies (the supervisor's ``strategy`` parameter names them the same):

- ``zhang``: Zhang & Roessler's two learners (Algorithm 1, one learn_grasp goal of at
  most ``--budget`` trials per presentation, the similarity library choosing the position
  learner, a known object starting from its learned grasp); it reports the goal's best
  grasp by its own valuation;
- ``hybrid``: Kamon's scheme proposes the first grasp of an object it has not learned
  (knowledge base + S3 through the ranges filter and NN, learning from that trial's
  grade), which is tried as it is, and Zhang's learners refine it within the same
  budget, with the side camera's grade deciding stability too (``valuation.with_side_view``:
  the wrench does not see a part that tilts in the fingers);
- ``kamon``: Kamon, Flash & Edelman's scheme, one trial per presentation, learning from
  its grade;
- ``heuristic``: S3 alone, no learning (Kamon's no-learning baseline);
- ``centroid``: close across the centre of area, perpendicular to the least-inertia axis.

The protocol: each presentation puts an object at a random pose (the same poses and
order for every strategy); the strategy makes at most ``--budget`` trials (or stops by
its own valuation); then the grasp it reports is executed once more from the same
presentation pose and graded: that is the presentation's final result. Trials are graded
from the side camera (Kamon's grade, 0..100, success at 80) with the wrist wrench saying
whether the object is held. The simulator's ground truth is read by the evaluation alone
(never by a strategy): whether the object really was held, how far the true centre of
mass lies from the reported grasp line, and where the self-valuation misjudged.

Objects: ``--split train|test`` (the procedural object world: ``./cell objects
generate``), or ``--objects`` (catalog names or URDF paths). ``--seeds``: each seed is a
fresh store for every strategy and its own poses.

Writes OUT/trials.csv (one row per trial), OUT/presentations.csv (one per
presentation), OUT/summary.json, OUT/report.md and OUT/success.png.
"""

import argparse
import csv
import dataclasses
import json
import math
import multiprocessing
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from grasp_bringup import headline
from grasp_common.truth import TRUE_LINE, TRUE_MOVE, TRUE_TILT
from grasp_evaluation.in_process_cell import InProcessCell
from grasp_learner.learner_core import ORIENTATION, POSITION, merged_config
from grasp_learner.strategies import (
    STRATEGIES,
    SUCCESS_GRADE,
    ImageSearch,
    choose_grasp,
    scheme_for,
)
from grasp_learner.supervisor_core import (
    HAND_ON,
    AlgorithmParameters,
    TrialSettings,
    distance_from_line,
)
from grasp_sim import world_files

DEFAULT_OBJECTS = ['ledge_3', 'ledge_5', 'ledge_bolt', 'l_shape', 'steel_bar', 'steel_bar_block']
ROOT = os.environ.get('CELL_ROOT', os.getcwd())  # ./cell sets it to the repository
LEARNING = ('zhang', 'hybrid')


def pose_for(cell, seed, iteration, k):
    rng = np.random.default_rng([seed, iteration, k])
    c = cell.sim.config
    return (
        float(rng.uniform(*c.spawn_x)),
        float(rng.uniform(*c.spawn_y)),
        float(rng.uniform(-math.pi, math.pi)),
    )


def learner_configs(args):
    """New learners' settings over learner_core.DEFAULTS (--orientation, --position)."""
    configs = {
        kind: value
        for kind, value in ((ORIENTATION, args.orientation), (POSITION, args.position))
        if value
    }
    return configs or None


def run_job(job):
    """All presentations of one strategy and seed in its own cell and store; the rows."""
    strategy, seed, args = job
    rows = []
    with tempfile.TemporaryDirectory(prefix=f'eval-{strategy}-') as directory:
        cell = InProcessCell(
            os.path.join(directory, 'cell.db'),
            seed=seed,
            object_dirs=args.object_dirs,
            settings=TrialSettings(gripper_force=args.gripper_force),
            algorithm=algorithm_of(args),
            learner_configs=learner_configs(args),
        )
        cell.grade_trials = True
        cell.side_view_stability = strategy == 'hybrid'
        scheme = (
            scheme_for(
                'heuristic' if strategy == 'heuristic' else 'kamon',
                None,
                rng=np.random.default_rng(seed),
            )
            if strategy in ('kamon', 'heuristic', 'hybrid')
            else None
        )
        try:
            for iteration in range(args.iterations):
                order = np.random.default_rng([seed, iteration]).permutation(len(args.objects))
                for k in order:
                    row = present(cell, scheme, strategy, args, seed, iteration, int(k))
                    rows.append(row)
                    print(
                        f'  {strategy:9s} seed {seed} #{iteration + 1} {row["object"]:24s} '
                        f'final {row["final_grade"]:5.1f} after {row["trials"]} trial(s) '
                        f'{row["note"]}',
                        flush=True,
                    )
        finally:
            cell.close()
    return rows


def present(cell, scheme, strategy, args, seed, iteration, k):
    """One presentation: the strategy's trials, then its reported grasp once more."""
    name = args.objects[k]
    label = os.path.basename(name).removesuffix('.urdf')
    pose = pose_for(cell, seed, iteration, k)
    cell.present(name, pose)
    start = len(cell.trial_log)
    row = dict(
        strategy=strategy,
        seed=seed,
        iteration=iteration + 1,
        object=label,
        family=args.families.get(label, 'catalog'),
        trials=0,
        note='',
        similarity='',
    )
    grasp, candidate = None, None
    try:
        obs = cell.first_look()
        if strategy in LEARNING:
            grasp, note, match = learn(cell, scheme, strategy, label, obs, args.budget)
            row['note'] = note
            if match is not None and match.found:
                row.update(
                    similarity='ABC'[match.decision],
                    similar_object=match.object_name,
                    similar_family=args.families.get(match.object_name, 'catalog'),
                )
        else:
            s = obs.silhouette
            search = ImageSearch(
                s.contour, s.centroid, s.axis_angle, s.major_length, cell.settings.max_opening
            )
            grasp, candidate = choose_grasp(strategy, search, scheme)
            if grasp is None:
                row['note'] = 'not graspable: no candidate passed'
            else:
                cell.trial(grasp, obs, strategy, 1, 1)
    except RuntimeError as error:  # the object left the view, or a pose out of reach
        row['note'] = str(error)[:80]
    except Exception as error:  # a bug must not lose the run: the presentation is noted as failed
        row['note'] = f'{type(error).__name__}: {error}'[:80]
    trials = cell.trial_log[start:]
    if (
        strategy == 'kamon' and candidate is not None and trials
    ):  # graded, even if the look after failed
        scheme.learn(candidate, trials[0]['grade'])
    row['trials'] = len(trials)
    successes = [n + 1 for n, t in enumerate(trials) if is_success(t)]
    row['success_within_budget'] = bool(successes)
    row['first_success_trial'] = successes[0] if successes else 0
    row.update(final(cell, grasp, pose))
    log = cell.trial_log[start:]  # the strategy's trials and the final one
    for n, t in enumerate(log):
        t.update(
            strategy=strategy,
            seed=seed,
            iteration=iteration + 1,
            object=label,
            family=row['family'],
            trial=n + 1,
        )
    cell.trial_log[start:] = []
    return dict(row, trial_log=log)


def learn(cell, scheme, strategy, label, obs, budget):
    """zhang / hybrid: one Algorithm 1 goal of at most ``budget`` trials; (grasp, note)."""
    grasp, try_first, candidate = None, False, None
    if strategy == 'hybrid' and cell.store.load_grasp(label) is None:
        s = obs.silhouette
        search = ImageSearch(
            s.contour, s.centroid, s.axis_angle, s.major_length, cell.settings.max_opening
        )
        grasp, candidate = choose_grasp('kamon', search, scheme)
        try_first = grasp is not None
    start = len(cell.trial_log)
    try:
        out = cell.learn_grasp(
            label, budget, grasp=grasp, similarity=True, try_first=try_first, obs=obs
        )
    finally:
        if (
            candidate is not None and len(cell.trial_log) > start
        ):  # Kamon learns its proposal's grade
            scheme.learn(candidate, cell.trial_log[start]['grade'])
    note = (
        f'similarity case {"ABC"[out.match.decision]} ({out.match.object_name})'
        if out.match and out.match.found
        else ''
    )
    return out.grasp, ('known; ' if out.known else '') + note, out.match


def is_success(trial):
    """A trial graded a success with the object truly held (ground truth)."""
    return trial['grade'] >= SUCCESS_GRADE and trial['held_truth']


def final(cell, grasp, pose):
    """The reported grasp executed once more from the presentation pose, graded."""
    result = dict(final_grade=0.0, final_success=False, final_held=False, com_line_mm=float('nan'))
    if grasp is None:
        return result
    cell.place_at(pose)
    try:
        obs = cell.first_look()
        x, y, yaw = grasp.in_table((obs.centroid.x, obs.centroid.y), obs.axis_angle)
        com = cell.truth()['center_of_mass']
        result['com_line_mm'] = 1000 * distance_from_line(com, x, y, yaw)
        before = len(cell.trial_log)
        try:
            cell.trial(grasp, obs, 'final', 0, 0)
        finally:
            if len(cell.trial_log) > before:
                t = cell.trial_log[-1]
                result.update(
                    final_grade=t['grade'], final_success=is_success(t), final_held=t['held_truth']
                )
    except Exception as error:  # noted; the final grade stays 0
        result['final_note'] = f'{type(error).__name__}: {error}'[:80]
    return result


# ------------------------------------------------------------------ the figures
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


def commit():
    try:
        return (
            subprocess.run(
                ['git', 'rev-parse', '--short', 'HEAD'],
                cwd=ROOT,
                capture_output=True,
                text=True,
                timeout=10,
            ).stdout.strip()
            or 'unknown'
        )
    except (OSError, subprocess.SubprocessError):
        return 'unknown'


def write_csv(path, fields, rows):
    with open(path, 'w', newline='') as f:
        writer = csv.DictWriter(f, fields, extrasaction='ignore')
        writer.writeheader()
        writer.writerows(rows)


def write_report(rows, args, strategies, seconds):
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    os.makedirs(args.out, exist_ok=True)
    trials = [t for r in rows for t in r['trial_log']]
    presentation_fields = (
        'strategy seed iteration object family trials success_within_budget '
        'first_success_trial final_grade final_success final_held com_line_mm similarity '
        'similar_object similar_family note'
    ).split()
    write_csv(os.path.join(args.out, 'presentations.csv'), presentation_fields, rows)
    trial_fields = (
        'strategy seed iteration object family trial kind grade stable local held_truth '
        'torque hang grip_shift moved_truth_mm turned_truth_deg aborted tilt_truth_deg '
        'com_line_truth_mm'
    ).split()
    write_csv(os.path.join(args.out, 'trials.csv'), trial_fields, trials)
    table = summarize(rows, strategies)
    by_presentation = by_group(rows, strategies, 'iteration')
    by_family = by_group(rows, strategies, 'family')
    tests = pairwise(rows, strategies)
    errors = valuation_errors(trials)
    agreement = truth_agreement(trials)
    finals = final_truth(trials, strategies)
    command = (
        './cell eval'
        + (
            f' --split {args.split}'
            if args.split
            else f' --objects {" ".join(args.labels)}'
            if args.objects != DEFAULT_OBJECTS
            else ''
        )
        + f' --iterations {args.iterations} --seeds {" ".join(map(str, args.seeds))} --budget '
        f'{args.budget}'
        + f' --strategies {" ".join(strategies)}'
        + ''.join(f' --set {k}={v}' for k, v in sorted(args.algorithm.items()))
        + (f" --orientation '{json.dumps(args.orientation)}'" if args.orientation else '')
        + (f" --position '{json.dumps(args.position)}'" if args.position else '')
    )
    summary = dict(
        command=command,
        commit=args.commit,
        minutes=round(seconds / 60, 1),
        budget=args.budget,
        algorithm=dataclasses.asdict(algorithm_of(args)),
        orientation_learner=merged_config(ORIENTATION, args.orientation),
        position_learner=merged_config(POSITION, args.position),
        objects=len(args.objects),
        seeds=args.seeds,
        iterations=args.iterations,
        strategies=table,
        final_success_by_presentation=by_presentation,
        first_trial_success_by_presentation=first_trial_by_presentation(rows, strategies),
        learning_first_to_last=learning_test(rows, strategies),
        final_success_by_family=by_family,
        wilcoxon_final_grade=[
            dict(a=a, b=b, n=n, mean_difference=m, a_better=x, b_better=y, p=p)
            for a, b, n, m, x, y, p in tests
        ],
        com_line_mm_median_by_family=com_line_by_family(rows, strategies),
        valuation_errors=errors,
        truth_agreement=agreement,
        final_truth=finals,
        similarity_decisions=similarity_decisions(rows),
    )
    with open(os.path.join(args.out, 'summary.json'), 'w') as f:
        json.dump(summary, f, indent=1, default=float)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4))
    for s in strategies:
        points = sorted((int(k), v) for k, v in by_presentation.get(s, {}).items())
        axes[0].plot([p for p, _ in points], [v for _, v in points], marker='o', label=s)
    axes[0].set(
        xlabel='presentation of each object',
        ylabel='final success rate',
        ylim=(-0.05, 1.05),
        title='does it learn?',
    )
    axes[0].legend(fontsize=8)
    families = sorted({r['family'] for r in rows})
    width = 0.8 / max(1, len(strategies))
    for i, s in enumerate(strategies):
        axes[1].bar(
            np.arange(len(families)) + i * width,
            [by_family.get(s, {}).get(f, 0.0) for f in families],
            width,
            label=s,
        )
    axes[1].set_xticks(
        np.arange(len(families)) + 0.4 - width / 2, families, rotation=30, fontsize=8
    )
    axes[1].set(ylabel='final success rate', ylim=(0, 1.05), title='per family')
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, 'success.png'), dpi=110)
    plt.close(fig)
    lines = [
        '# Every strategy on the same objects, poses and seeds',
        '',
        f'Command: `{command}` (commit {summary["commit"]}, {seconds / 60:.1f} min). '
        f'{len(args.objects)} objects, '
        f'{args.iterations} presentations of each per seed, seeds '
        f'{", ".join(map(str, args.seeds))}; at most '
        f'{args.budget} trials per presentation, then the reported grasp executed once more from '
        'the same pose '
        f'(final). Success: side-camera grade >= {SUCCESS_GRADE:.0f} with the object truly held.',
        '',
        '![success](success.png)',
        '',
        '| strategy | presentations | success within budget | final success | final grade | '
        'trials per '
        'presentation | trials to first success | never successful | CoM to grasp line, median |',
        '|---|---|---|---|---|---|---|---|---|',
    ]
    for s, t in table.items():
        lines.append(
            f'| {s} | {t["presentations"]} | {t["success_within_5"]:.2f} | '
            f'{t["final_success"]:.2f} | '
            f'{t["final_grade_mean"]:.1f} | {t["trials_per_presentation"]:.1f} | '
            f'{t["trials_to_first_success"]:.2f} | {t["never_successful"]} | '
            f'{t["com_line_mm_median"]:.1f} mm |'
        )
    lines += [
        '',
        'Final success by presentation number:',
        '',
        '| strategy | ' + ' | '.join(f'#{i}' for i in range(1, args.iterations + 1)) + ' |',
        '|---|' + '---|' * args.iterations,
    ]
    for s in table:
        lines.append(
            f'| {s} | '
            + ' | '.join(
                f'{by_presentation[s].get(str(i), float("nan")):.2f}'
                for i in range(1, args.iterations + 1)
            )
            + ' |'
        )
    lines += learning_lines(summary, table, args.iterations)
    lines += _family_table('Final success by family:', table, families, by_family, '.2f')
    lines += _family_table(
        'True centre of mass to the reported grasp line, median (mm), by family:',
        table,
        families,
        summary['com_line_mm_median_by_family'],
        '.1f',
    )
    lines += pairwise_lines(tests)
    lines += [
        '',
        "Self-valuation against the ground truth (all strategies' trials but the final ones):",
        '',
        '| family | trials | valued stable, not held | held, valued not stable | '
        'held hanging (grade < 80), valued stable | held firm (grade ≥ 80), valued not stable | '
        'truly not moved | not moved, valued moved | moved, valued not moved |',
        '|---|---|---|---|---|---|---|---|---|',
    ]
    for f, e in errors.items():
        lines.append(
            f'| {f} | {e["trials"]} | {e["stable_not_held"]} | {e["held_not_stable"]} | '
            f'{e["hanging_valued_stable"]} | {e["firm_valued_unstable"]} | '
            f'{e["truly_unmoved"]} | {e["unmoved_valued_moved"]} | {e["moved_valued_unmoved"]} |'
        )
    lines += [
        '',
        f"The cell's word against the ground truth: truly firm = held clear of the table, "
        f'tilted at most {TRUE_TILT:g}°, set back within {TRUE_MOVE:g} mm and {TRUE_TILT:g}°; '
        f'on the line = its grasp line within {TRUE_LINE:g} mm of the true centre of mass.',
        '',
        '| family | trials | valued stable | of those truly firm | and on the line | '
        'valued stable and unmoved | of those truly firm | '
        'graded ≥ 80 | of those truly firm | truly firm, graded < 80 |',
        '|---|---|---|---|---|---|---|---|---|---|',
    ]
    for f, e in agreement.items():
        lines.append(
            f'| {f} | {e["trials"]} | {e["valued_stable"]} | {e["stable_truly_firm"]} | '
            f'{e["stable_firm_on_line"]} | {e["valued_unmoved"]} | {e["unmoved_truly_firm"]} | '
            f'{e["graded_success"]} | {e["graded_truly_firm"]} | {e["firm_graded_below"]} |'
        )
    lines += [
        '',
        'Final grasps by the ground truth (truly firm, as above):',
        '',
        '| strategy | finals | truly firm | and on the line | truly firm by presentation |',
        '|---|---|---|---|---|',
    ]
    for s, e in finals.items():
        by = ', '.join(f'{v:.2f}' for v in e['truly_firm_by_presentation'].values())
        lines.append(
            f'| {s} | {e["finals"]} | {e["truly_firm"] / e["finals"]:.2f} | '
            f'{e["on_the_line"] / e["finals"]:.2f} | {by} |'
        )
    lines += [
        '',
        "Similarity decisions on first presentations (learning strategies): the library's nearest "
        'object of the same family or of another; final success after a hand-over from each.',
        '',
        '| family | A same | A other | B same | B other | C | final success, same | final '
        'success, other |',
        '|---|---|---|---|---|---|---|---|',
    ]
    for f, e in summary['similarity_decisions'].items():
        lines.append(
            f'| {f} | {e["A_same"]} | {e["A_other"]} | {e["B_same"]} | {e["B_other"]} | {e["C"]} '
            '| '
            f'{e["final_success_same"]:.2f} | {e["final_success_other"]:.2f} |'
        )
    notes = [r for r in rows if r['note'] and not r['note'].startswith(('similarity', 'known'))]
    if notes:
        lines += ['', 'Presentations that ended early:', '']
        lines += [
            f'- {r["strategy"]}, seed {r["seed"]}, #{r["iteration"]}, {r["object"]}: {r["note"]}'
            for r in notes[:40]
        ]
    text = '\n'.join(lines) + '\n'
    with open(os.path.join(args.out, 'report.md'), 'w') as f:
        f.write(text)
    return text


def learning_lines(summary, strategies, iterations):
    """The report's section on learning over presentations."""
    first = summary['first_trial_success_by_presentation']
    lines = [
        '',
        'First-trial success by presentation number (from the second on, a learner starts '
        'from what it learned):',
        '',
        '| strategy | ' + ' | '.join(f'#{i}' for i in range(1, iterations + 1)) + ' |',
        '|---|' + '---|' * iterations,
    ]
    for s in strategies:
        lines.append(
            f'| {s} | '
            + ' | '.join(
                f'{first.get(s, {}).get(str(i), float("nan")):.2f}'
                for i in range(1, iterations + 1)
            )
            + ' |'
        )
    tests = summary['learning_first_to_last']
    if tests:
        lines += [
            '',
            "An object's first presentation against its last (same seed): pairs that "
            'succeeded at the last and not the first (better) or the reverse (worse); '
            'one-sided exact sign test.',
            '',
            '| strategy | pairs | first trial: better, worse, p | final: better, worse, p |',
            '|---|---|---|---|',
        ]
        for s, t in tests.items():
            a, b = t['first_trial'], t['final']
            lines.append(
                f'| {s} | {a["pairs"]} | {a["better"]}, {a["worse"]}, {a["p"]:.3g} | '
                f'{b["better"]}, {b["worse"]}, {b["p"]:.3g} |'
            )
    return lines


def pairwise_lines(tests):
    """The report's table of :func:`pairwise`'s tests."""
    lines = [
        '',
        'Pairwise: final grades on the same presentations; Wilcoxon signed-rank test (zero '
        'differences split).',
        '',
        '| A | B | presentations | mean grade A - B | A better | B better | p |',
        '|---|---|---|---|---|---|---|',
    ]
    for a, b, n, mean, better, worse, p in tests:
        lines.append(f'| {a} | {b} | {n} | {mean:+.1f} | {better} | {worse} | {p:.3g} |')
    return lines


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


def rescore(directories):
    """``./cell eval --rescore DIR [DIR ...]``: the figures of earlier runs, from their
    presentations.csv: final success per strategy, learning over presentations and the
    pairwise tests. Runs of different strategies on the same objects, seeds and
    iterations (the same presentation poses) are compared presentation by presentation."""
    rows, origin = [], {}
    for directory in directories:
        for r in read_presentations(os.path.join(directory, 'presentations.csv')):
            key = (r['strategy'], r['seed'], r['iteration'], r['object'])
            if key in origin:
                raise ValueError(
                    f'{directory} and {origin[key]} both hold {r["strategy"]}, seed '
                    f'{r["seed"]}, #{r["iteration"]}, {r["object"]}'
                )
            origin[key] = directory
            rows.append(r)
    strategies = [s for s in STRATEGIES if any(r['strategy'] == s for r in rows)]
    summary = dict(
        first_trial_success_by_presentation=first_trial_by_presentation(rows, strategies),
        learning_first_to_last=learning_test(rows, strategies),
    )
    lines = [
        '| strategy | presentations | final success | final grade |',
        '|---|---|---|---|',
    ]
    for s in strategies:
        mine = [r for r in rows if r['strategy'] == s]
        lines.append(
            f'| {s} | {len(mine)} | {np.mean([r["final_success"] for r in mine]):.2f} | '
            f'{np.mean([r["final_grade"] for r in mine]):.1f} |'
        )
    iterations = max(r['iteration'] for r in rows)
    lines += learning_lines(summary, strategies, iterations)
    tests = pairwise(rows, strategies)
    if tests:
        lines += pairwise_lines(tests)
    summary['pairwise'] = tests
    return '\n'.join(lines) + '\n', summary


def objects_of(args, parser):
    """Resolve ``--split`` / ``--objects`` into object names (URDF paths), object
    directories and families."""
    args.families, args.object_dirs = {}, []
    if args.split:
        try:
            manifest = world_files.ensure_split(
                args.world, args.split, log=lambda m: print(f'cell: {m}')
            )
        except (FileNotFoundError, ValueError) as error:
            parser.error(str(error))
        if args.limit:
            manifest = manifest[: args.limit]
        args.objects = [r['urdf'] for r in manifest]
        args.families = {r['name']: r['family'] for r in manifest}
    for name in args.objects:
        if name.endswith('.urdf'):
            if not os.path.isfile(name):
                parser.error(f'no URDF file {name}')
            directory = os.path.dirname(os.path.abspath(name))
            if directory not in args.object_dirs:
                args.object_dirs.append(directory)
    args.objects = [os.path.abspath(n) if n.endswith('.urdf') else n for n in args.objects]
    args.labels = [os.path.basename(n).removesuffix('.urdf') for n in args.objects]


def _family_table(title, strategies, families, values, number):
    """A report's lines: ``title`` and a table of ``values[strategy][family]``."""
    lines = ['', title, '', '| strategy | ' + ' | '.join(families) + ' |']
    lines.append('|---|' + '---|' * len(families))
    for s in strategies:
        cells = ' | '.join(format(values[s].get(f, float('nan')), number) for f in families)
        lines.append(f'| {s} | {cells} |')
    return lines


def algorithm_of(args):
    """Algorithm 1's parameters of zhang and hybrid: the defaults, ``--set``, ``--hand-on``
    and ``--start-at``."""
    return AlgorithmParameters(
        **dict(args.algorithm, hand_on=args.hand_on, start_on_part=args.start_at == 'part')
    )


def algorithm_settings(pairs):
    """``NAME=VALUE`` pairs as AlgorithmParameters fields of their own type; ValueError
    naming what is wrong (an unknown name, a value of the wrong type, hand_on and
    start_on_part, which have flags of their own)."""
    fields = {f.name: f for f in dataclasses.fields(AlgorithmParameters)}
    settings = {}
    for pair in pairs:
        name, _, text = pair.partition('=')
        if name in ('hand_on', 'start_on_part'):
            raise ValueError(f'--set {name}: use --{name.replace("_", "-")} / --start-at')
        if name not in fields or not text:
            raise ValueError(
                f'--set {pair!r}: need NAME=VALUE, NAME one of {", ".join(sorted(fields))}'
            )
        kind = type(getattr(AlgorithmParameters(), name))
        try:
            if kind is bool:
                if text.lower() not in ('true', 'false'):
                    raise ValueError
                value = text.lower() == 'true'
            else:
                value = kind(text)
        except ValueError:
            raise ValueError(f'--set {name}: {text!r} is not a {kind.__name__}') from None
        if isinstance(value, float) and not math.isfinite(value):
            raise ValueError(f'--set {name}: {text!r} is not finite')
        settings[name] = value
    AlgorithmParameters(**settings)  # its own checks
    return settings


def add_algorithm_argument(parser, scope=''):
    """``--set NAME=VALUE ..`` into ``args.algorithm`` (read it with
    :func:`algorithm_settings`); ``scope`` starts the help (which strategies it is for)."""
    parser.add_argument(
        '--set',
        nargs='+',
        default=[],
        metavar='NAME=VALUE',
        dest='algorithm',
        help=f"{scope}Algorithm 1's parameters (the supervisor's: docs/parameters.md), "
        'e.g. --set torque_threshold=0.001 lever_threshold=0.005',
    )


def main(argv=None):
    from grasp_sim.world_files import DEFAULT_DIR

    parser = argparse.ArgumentParser(prog='./cell eval', description=__doc__.split('\n\n')[0])
    parser.add_argument(
        '--split',
        choices=world_files.SPLIT_NAMES,
        help='the object world split (./cell objects generate, or import: random_urdfs_*)',
    )
    parser.add_argument(
        '--world', default=DEFAULT_DIR, help='the object world directory (default: %(default)s)'
    )
    parser.add_argument(
        '--limit', type=int, default=0, help='only the first N objects of the split'
    )
    parser.add_argument(
        '--objects',
        nargs='+',
        default=DEFAULT_OBJECTS,
        help='catalog names or URDF files (default: %(default)s)',
    )
    parser.add_argument('--strategies', nargs='+', default=list(STRATEGIES), choices=STRATEGIES)
    parser.add_argument(
        '--iterations',
        '--presentations',
        type=int,
        default=3,
        dest='iterations',
        help='presentations of every object per seed',
    )
    parser.add_argument('--budget', type=int, default=5, help='trials per presentation at most')
    parser.add_argument('--seeds', type=int, nargs='+', default=[0])
    parser.add_argument(
        '--gripper-force', type=float, default=20.0, help="N (the cell's default: %(default)s)"
    )
    parser.add_argument(
        '--hand-on',
        choices=HAND_ON,
        default='stable',
        help='zhang: what an episode that misses its goal hands on (last, stable, best)',
    )
    parser.add_argument(
        '--start-at',
        choices=['part', 'centre'],
        default='part',
        help='zhang: the first grasp on the medial axis when the centre of area is off the part, '
        'or always at the centre of area',
    )
    add_algorithm_argument(parser, 'zhang, hybrid: ')
    parser.add_argument(
        '--orientation',
        type=json.loads,
        default=None,
        metavar='JSON',
        help="zhang, hybrid: the new orientation learner's settings over learner_core.DEFAULTS, "
        'e.g. \'{"initial_q": 0.0}\'',
    )
    parser.add_argument(
        '--position',
        type=json.loads,
        default=None,
        metavar='JSON',
        help="zhang, hybrid: new position learners' settings over learner_core.DEFAULTS, "
        'e.g. \'{"initial_q": 0.0}\'',
    )
    parser.add_argument(
        '--rescore',
        nargs='+',
        metavar='DIR',
        help="print the figures of earlier runs' presentations.csv (several: strategies run "
        'apart on the same presentations, compared pairwise); run nothing',
    )
    parser.add_argument('--jobs', type=int, default=2)
    parser.add_argument('--out', default=os.path.join(ROOT, 'docs', 'results', 'eval'))
    args = parser.parse_args(argv)
    if args.rescore:
        try:
            text, _ = rescore(args.rescore)
        except (OSError, ValueError) as error:
            parser.error(str(error))
        print(text, end='')
        return 0
    try:
        args.algorithm = algorithm_settings(args.algorithm)
        for kind, value in ((ORIENTATION, args.orientation), (POSITION, args.position)):
            if value is not None and not isinstance(value, dict):
                raise ValueError(f'--{kind}: a JSON object of learner settings')
            merged_config(kind, value)
    except ValueError as error:
        parser.error(str(error))
    if args.iterations < 1 or args.budget < 1:
        parser.error('--iterations and --budget must be at least 1')
    if not 0 < args.gripper_force <= 70:
        parser.error('--gripper-force must be in (0, 70] N (the Panda hand)')
    objects_of(args, parser)
    args.commit = commit()  # the code that runs, not what HEAD is when the report is written
    started = time.monotonic()
    jobs = [
        (s, seed, args)
        for s in sorted(args.strategies, key=lambda s: s not in LEARNING)
        for seed in args.seeds
    ]
    if args.jobs > 1:
        with multiprocessing.get_context('spawn').Pool(args.jobs) as pool:
            results = pool.map(run_job, jobs, chunksize=1)
    else:
        results = [run_job(j) for j in jobs]
    rows = [r for part in results for r in part]
    strategies = [s for s in STRATEGIES if s in args.strategies]
    print(write_report(rows, args, strategies, time.monotonic() - started))
    print(
        f'wrote {args.out}/report.md, summary.json, presentations.csv, trials.csv and success.png'
    )
    if os.environ.get('CELL_ROOT') and headline.refresh(os.environ['CELL_ROOT']):
        print('README.md headline results updated from it')
    return 0


if __name__ == '__main__':
    sys.exit(main())
