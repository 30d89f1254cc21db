"""``./cell eval``: every grasp strategy on the same objects, poses and seeds, side by side.

Strategies (the supervisor's ``strategy`` parameter names them the same):

- ``zhang``: Zhang & Roessler's two learners (Algorithm 1, one learn_grasp goal of at
  most ``--steps-max`` trials per presentation, the similarity library choosing the
  position learner); the grade reported is that of the goal's last trial, the grasp the
  learners settled on;
- ``kamon``: Kamon, Flash & Edelman's scheme (knowledge base + S3 through the ranges
  filter and NN), one trial per presentation, learning from its grade;
- ``heuristic``: S3 alone, no learning (Kamon's no-learning baseline);
- ``centroid``: close across the centre of area, perpendicular to the least-inertia axis.

Like Kamon's experiment 2, each iteration presents every object once (random order, a
random pose; both the same for every strategy). Every trial runs in the pybullet cell
in-process (``plain_cell.PlainCell``: the same simulator, vision and valuation code as
the node graph) and is graded from the side camera (Kamon's grade:
``grasp_vision.side_view.side_view_grade``, 0..100; success at 80) and the wrist wrench
(stable, hold torque in the object frame). The simulator's ground truth is not used.

Writes OUT/trials.csv (one row per presentation), OUT/report.md and OUT/grades.png.
"""

import argparse
import csv
import math
import multiprocessing
import os
import sys
import tempfile
import time

import numpy as np

from grasp_bringup.plain_cell import PlainCell, TrialSettings
from grasp_learner.strategies import STRATEGIES, SUCCESS_GRADE, ImageSearch, choose_grasp, scheme_for
from grasp_learner.supervisor_core import HAND_ON, AlgorithmParameters

DEFAULT_OBJECTS = ['ledge_3', 'ledge_5', 'ledge_bolt', 'l_shape', 'steel_bar', 'steel_bar_block']
TORQUE_THRESHOLD = 0.002          # N m: Zhang's globally optimal grip (AlgorithmParameters)
ROOT = os.environ.get('CELL_ROOT', os.getcwd())      # ./cell sets it to the repository


def pose_for(cell, seed, iteration, k):
    rng = np.random.default_rng([seed, iteration, k])
    c = cell.sim.config
    return (float(rng.uniform(*c.spawn_x)), float(rng.uniform(*c.spawn_y)), float(rng.uniform(-math.pi, math.pi)))


def run_strategy(job):
    """All iterations of one strategy in its own cell and store; the rows."""
    strategy, args = job
    rows = []
    with tempfile.TemporaryDirectory(prefix=f'eval-{strategy}-') as directory:
        cell = PlainCell(os.path.join(directory, 'cell.db'), seed=args.seed, object_dirs=args.object_dirs,
                         settings=TrialSettings(gripper_force=args.gripper_force),
                         algorithm=AlgorithmParameters(hand_on=args.hand_on, start_on_part=args.start_at == 'part',
                                                       position_unstable=args.position_unstable))
        cell.grade_trials = True
        scheme = scheme_for(strategy, cell.store.load_knowledge('kamon'), rng=np.random.default_rng(args.seed)) \
            if strategy in ('kamon', 'heuristic') else None
        try:
            for iteration in range(args.iterations):
                order = np.random.default_rng([args.seed, iteration]).permutation(len(args.objects))
                for k in order:
                    rows.append(present(cell, scheme, strategy, args, iteration, int(k)))
                    print(f'  {strategy:9s} iteration {iteration + 1:2d} {rows[-1]["object"]:14s} '
                          f'grade {rows[-1]["grade"]:5.1f} in {rows[-1]["trials"]} trial(s) {rows[-1]["note"]}',
                          flush=True)
        finally:
            cell.close()
    return rows


def present(cell, scheme, strategy, args, iteration, k):
    name = args.objects[k]
    cell.present(name, pose_for(cell, args.seed, iteration, k))
    start = len(cell.trial_log)
    row = dict(strategy=strategy, iteration=iteration + 1, object=os.path.basename(name).removesuffix('.urdf'),
               trials=0, grade=0.0, success=False, stable=False, hold_torque=float('nan'), optimal=False,
               steps=0, source='', note='')
    candidate = None
    try:
        obs = cell.first_look()
        if strategy == 'zhang':
            out = cell.learn_grasp(row['object'], args.steps_max, similarity=True)
            row['steps'] = out.steps
            row['note'] = f'similarity case {"ABC"[out.match.decision]}' if out.match and out.match.found else ''
        else:
            s = obs.silhouette
            search = ImageSearch(s.contour, s.centroid, s.axis_angle, s.major_length, cell.settings.max_opening)
            grasp, candidate = choose_grasp(strategy, search, scheme)
            if grasp is None:
                row['note'] = 'not graspable: no candidate passed'
                return row
            row['source'] = candidate.source if candidate else ''
            cell.trial(grasp, obs, strategy, 1, 1)
    except RuntimeError as error:       # the object left the view, or a pose out of reach
        row['note'] = str(error)[:80]
    trials = cell.trial_log[start:]
    if strategy == 'kamon' and candidate is not None and trials:    # graded, even if the look after failed
        scheme.learn(candidate, trials[-1]['grade'])
        cell.store.save_knowledge('kamon', scheme.knowledge.to_dict())
    row['trials'] = len(trials)
    if trials:
        last = trials[-1]
        row.update(grade=last['grade'], success=last['grade'] >= SUCCESS_GRADE, stable=last['stable'],
                   hold_torque=abs(last['torque']),
                   optimal=bool(last['stable'] and abs(last['torque']) < TORQUE_THRESHOLD))
        row['first_success_trial'] = next((n + 1 for n, t in enumerate(trials) if t['grade'] >= SUCCESS_GRADE), 0)
    return row


# ------------------------------------------------------------------ the report
def summarize(rows, strategies):
    table = {}
    for s in strategies:
        mine = [r for r in rows if r['strategy'] == s]
        grades = np.array([r['grade'] for r in mine])
        last_iteration = max(r['iteration'] for r in mine)
        torques = np.array([r['hold_torque'] for r in mine if r['stable']])
        first = trials_to_first_success(mine)
        table[s] = dict(mean_grade=grades.mean(), last_grade=np.mean([r['grade'] for r in mine
                                                                      if r['iteration'] == last_iteration]),
                        success=np.mean([r['success'] for r in mine]), trials=np.mean([r['trials'] for r in mine]),
                        first_success=first, optimal=np.mean([r['optimal'] for r in mine]),
                        torque=float(np.median(torques)) if len(torques) else float('nan'),
                        steps=np.mean([r['steps'] for r in mine if r['optimal']]) if s == 'zhang' and any(
                            r['optimal'] for r in mine) else float('nan'))
    return table


def trials_to_first_success(rows):
    """Mean over objects of the trials spent until the first trial graded a success
    (objects never successful count all their trials plus one)."""
    counts = []
    for name in sorted({r['object'] for r in rows}):
        spent, found = 0, False
        for r in sorted((r for r in rows if r['object'] == name), key=lambda r: r['iteration']):
            if r.get('first_success_trial'):
                spent += r['first_success_trial']
                found = True
                break
            spent += r['trials']
        counts.append(spent if found else spent + 1)
    return float(np.mean(counts))


def pairwise(rows, strategies):
    from scipy.stats import wilcoxon
    key = lambda r: (r['iteration'], r['object'])  # noqa: E731
    by = {s: {key(r): r['grade'] for r in rows if r['strategy'] == s} for s in strategies}
    result = []
    for i, a in enumerate(strategies):
        for b in strategies[i + 1:]:
            common = sorted(set(by[a]) & set(by[b]))
            diff = np.array([by[a][k] - by[b][k] for k in common])
            try:
                p = float(wilcoxon(diff, zero_method='zsplit').pvalue) if np.any(diff) else 1.0
            except ValueError:
                p = float('nan')
            result.append((a, b, len(common), float(diff.mean()), int((diff > 0).sum()), int((diff < 0).sum()), p))
    return result


def write_report(rows, args, strategies, seconds):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    os.makedirs(args.out, exist_ok=True)
    fields = ['strategy', 'iteration', 'object', 'trials', 'grade', 'success', 'stable', 'hold_torque', 'optimal',
              'steps', 'first_success_trial', 'source', 'note']
    with open(os.path.join(args.out, 'trials.csv'), 'w', newline='') as f:
        w = csv.DictWriter(f, fields, extrasaction='ignore')
        w.writeheader()
        for r in rows:
            w.writerow({**r, 'first_success_trial': r.get('first_success_trial', '')})
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    iterations = range(1, args.iterations + 1)
    baseline = np.mean([r['grade'] for r in rows if r['strategy'] == 'heuristic']) if 'heuristic' in strategies \
        else None
    for s in strategies:
        mine = [r for r in rows if r['strategy'] == s]
        axes[0].plot(iterations, [np.mean([r['grade'] for r in mine if r['iteration'] == i]) for i in iterations],
                     marker='o', label=s)
        axes[1].plot(iterations, [np.mean([r['success'] for r in mine if r['iteration'] == i]) for i in iterations],
                     marker='o', label=s)
    if baseline is not None:
        axes[0].axhline(baseline, color='gray', linestyle='--', label='baseline (heuristic, no learning)')
    axes[0].set(xlabel='iteration (one presentation of every object)', ylabel='average grade', ylim=(-5, 105))
    axes[1].set(xlabel='iteration', ylabel=f'success rate (grade >= {SUCCESS_GRADE:.0f})', ylim=(-0.05, 1.05))
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, 'grades.png'), dpi=110)
    table = summarize(rows, strategies)
    command = ('./cell eval' + (f' --objects {" ".join(args.objects)}' if args.objects != DEFAULT_OBJECTS else '')
               + f' --iterations {args.iterations} --seed {args.seed} --steps-max {args.steps_max}'
               + f' --gripper-force {args.gripper_force:g}' + (f' --hand-on {args.hand_on}' if args.hand_on != 'stable' else '')
               + (' --start-at centre' if args.start_at == 'centre' else '')
               + (f' --position-unstable {args.position_unstable}' if args.position_unstable else ''))
    lines = ['# Every strategy on the same objects, poses and seed', '',
             f'Command: `{command}` ({seconds / 60:.1f} min). Objects: {", ".join(sorted({r["object"] for r in rows}))}; '
             f'{args.iterations} iterations, each presenting every object once at a random pose (the same poses '
             f'for every strategy); gripper force {args.gripper_force:g} N. Grade: the side camera\'s minimal height of the held object against a firm '
             f'grip (0-100, success at {SUCCESS_GRADE:.0f}), 0 when the wrist wrench says the object is not held. '
             '`zhang` runs one learn_grasp goal per presentation and is graded on its last trial; the others '
             'make one trial per presentation.', '',
             '![grades](grades.png)', '',
             '| strategy | mean grade | grade, last iteration | success rate | trials per presentation | '
             'trials to first success | optimal (stable, abs(T) < 2 mN m) | median abs(T) when stable | '
             'steps to the optimal grasp |', '|---|---|---|---|---|---|---|---|---|']
    for s, t in table.items():
        lines.append(f'| {s} | {t["mean_grade"]:.1f} | {t["last_grade"]:.1f} | {t["success"]:.2f} | '
                     f'{t["trials"]:.1f} | {t["first_success"]:.1f} | {t["optimal"]:.2f} | '
                     f'{t["torque"] * 1000:.1f} mN m | {"" if math.isnan(t["steps"]) else format(t["steps"], ".1f")} |')
    lines += ['', 'Pairwise: grade differences on the same presentation (iteration, object); Wilcoxon signed-rank '
              'test (zero differences split).', '',
              '| A | B | presentations | mean grade A - B | A better | B better | p |', '|---|---|---|---|---|---|---|']
    for a, b, n, mean, better, worse, p in pairwise(rows, strategies):
        lines.append(f'| {a} | {b} | {n} | {mean:+.1f} | {better} | {worse} | {p:.3f} |')
    notes = [r for r in rows if r['note'] and not r['note'].startswith('similarity')]
    if notes:
        lines += ['', 'Presentations that ended early:', '']
        lines += [f'- {r["strategy"]}, iteration {r["iteration"]}, {r["object"]}: {r["note"]}' for r in notes]
    text = '\n'.join(lines) + '\n'
    with open(os.path.join(args.out, 'report.md'), 'w') as f:
        f.write(text)
    return text


def main(argv=None):
    parser = argparse.ArgumentParser(prog='./cell eval', description=__doc__.split('\n\n')[0])
    parser.add_argument('--objects', nargs='+', default=DEFAULT_OBJECTS,
                        help='catalog names or URDF files (default: %(default)s)')
    parser.add_argument('--strategies', nargs='+', default=list(STRATEGIES), choices=STRATEGIES)
    parser.add_argument('--iterations', type=int, default=6)
    parser.add_argument('--steps-max', type=int, default=8, help="zhang: trials per learn_grasp goal")
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--gripper-force', type=float, default=20.0, help="N (the cell's default: %(default)s)")
    parser.add_argument('--hand-on', choices=HAND_ON, default='stable',
                        help="zhang: what an episode that misses its goal hands on (last, stable, best)")
    parser.add_argument('--start-at', choices=['part', 'centre'], default='part',
                        help="zhang: the first grasp on the medial axis when the centre of area is off the part, "
                             "or always at the centre of area")
    parser.add_argument('--position-unstable', type=int, default=AlgorithmParameters.position_unstable,
                        help='zhang: a position episode ends after this many grips in a row that did not hold (0: never)')
    parser.add_argument('--jobs', type=int, default=2)
    parser.add_argument('--out', default=os.path.join(ROOT, 'docs', 'results', 'eval'))
    args = parser.parse_args(argv)
    if args.iterations < 1 or args.steps_max < 1:
        parser.error('--iterations and --steps-max must be at least 1')
    if not 0 < args.gripper_force <= 70:
        parser.error('--gripper-force must be in (0, 70] N (the Panda hand)')
    args.object_dirs = []
    for name in args.objects:
        if name.endswith('.urdf'):
            if not os.path.isfile(name):
                parser.error(f'no URDF file {name}')
            args.object_dirs.append(os.path.dirname(os.path.abspath(name)))
    args.objects = [os.path.abspath(n) if n.endswith('.urdf') else n for n in args.objects]
    started = time.monotonic()
    jobs = [(s, args) for s in sorted(args.strategies, key=lambda s: s != 'zhang')]   # the longest first
    if args.jobs > 1:
        with multiprocessing.get_context('spawn').Pool(args.jobs) as pool:
            results = pool.map(run_strategy, jobs, chunksize=1)
    else:
        results = [run_strategy(j) for j in jobs]
    rows = [r for part in results for r in part]
    strategies = [s for s in STRATEGIES if s in args.strategies]
    print(write_report(rows, args, strategies, time.monotonic() - started))
    print(f'wrote {args.out}/report.md, trials.csv and grades.png')
    return 0


if __name__ == '__main__':
    sys.exit(main())
