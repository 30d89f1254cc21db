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
presentation), OUT/summary.json, OUT/report.md and OUT/success.png (:mod:`report`, from
the figures of :mod:`figures`).
"""

import argparse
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
from grasp_evaluation.figures import LEARNING
from grasp_evaluation.in_process_cell import InProcessCell
from grasp_evaluation.report import rescore, write_report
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


def described(args, strategies):
    """The run's command line as the report names it, and the settings it ran with."""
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
    settings = dict(
        algorithm=dataclasses.asdict(algorithm_of(args)),
        orientation_learner=merged_config(ORIENTATION, args.orientation),
        position_learner=merged_config(POSITION, args.position),
    )
    return command, settings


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
    command, settings = described(args, strategies)
    print(write_report(rows, args, strategies, time.monotonic() - started, command, settings))
    print(
        f'wrote {args.out}/report.md, summary.json, presentations.csv, trials.csv and success.png'
    )
    if os.environ.get('CELL_ROOT') and headline.refresh(os.environ['CELL_ROOT']):
        print('README.md headline results updated from it')
    return 0


if __name__ == '__main__':
    sys.exit(main())
