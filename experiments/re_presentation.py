"""Does a learned grasp carried in the object's frame stay right when the object is turned,
by 180 deg above all, where the silhouette's axis has no sign of its own (issue 43, item 3)?
And when the known grasp fails at the new pose, does the cell go on learning from it?

Per object (in-process, ``./cell eval``'s cell, a fresh store per seed): presented at a
random pose A, one Algorithm 1 goal of at most ``--budget`` trials, its learned grasp tried
once more at A. Then the object is put at the same place turned by each of ``--turns``
(deg) about the vertical, and at each pose B:
- the grasp the cell derives from its object frame (``ObjectGrasp.in_table`` on the new
  silhouette) beside where the grasp learned at A truly lies after the turn (A's grasp moved
  with the object's true motion, from the simulator's poses): the point's error in mm and
  the line's in deg (modulo 180). An error near twice the grasp's offset from the centre
  of area means the frame's sense flipped;
- the known grasp tried once (graded; success: graded 80 or more and truly held);
- then one Algorithm 1 goal, which starts from the known grasp: trials, and whether it
  ended with a success although the known grasp failed (learning went on from there).

Run: ./cell experiment re_presentation --split random_urdfs_train --limit 40 --seeds 0 1
Writes OUT/re_presentation.csv (one row per object, seed and turn).
"""

import argparse
import contextlib
import csv
import math
import multiprocessing
import os
import sys
import tempfile

import numpy as np
from scipy.spatial.transform import Rotation

from grasp_evaluation.evaluation import is_success
from grasp_evaluation.in_process_cell import InProcessCell
from grasp_learner.supervisor_core import distance_from_line
from grasp_sim import world_files
from grasp_sim.world_files import DEFAULT_DIR


def motion(qa, qb):
    """The body's rotation from orientation ``qa`` to ``qb`` (quaternions x, y, z, w):
    ``(turn about the vertical, rad; tilt between its up axes, deg)``. A part that came to
    rest on another face (tilt) is not the same part turned about the vertical."""
    ra, rb = Rotation.from_quat(qa), Rotation.from_quat(qb)
    turn = float((rb * ra.inv()).as_euler('zyx')[0])
    up_a, up_b = ra.apply([0.0, 0.0, 1.0]), rb.apply([0.0, 0.0, 1.0])
    tilt = math.degrees(math.acos(float(np.clip(up_a @ up_b, -1.0, 1.0))))
    return turn, tilt


def wrap(angle, period=2 * math.pi):
    return (angle + period / 2) % period - period / 2


def one_trial(cell, grasp, obs):
    """The grasp once, graded: ``(success, grade)`` (0 when the trial failed to run)."""
    before = len(cell.trial_log)
    with contextlib.suppress(RuntimeError):  # a view or a pose out of reach: no trial
        cell.trial(grasp, obs, 'final', 0, 0)
    if len(cell.trial_log) == before:
        return False, 0.0
    t = cell.trial_log[-1]
    return is_success(t), float(t['grade'])


def run_object(job):
    name, seed, k, args = job
    label = os.path.basename(name).removesuffix('.urdf')
    rows = []
    with tempfile.TemporaryDirectory(prefix='re-presentation-') as directory:
        cell = InProcessCell(
            os.path.join(directory, 'cell.db'), seed=seed, object_dirs=args.object_dirs
        )
        cell.grade_trials = True
        try:
            rng = np.random.default_rng([seed, k])
            c = cell.sim.config
            pose_a = (
                float(rng.uniform(*c.spawn_x)),
                float(rng.uniform(*c.spawn_y)),
                float(rng.uniform(-math.pi, math.pi)),
            )
            cell.present(name, pose_a)
            obs = cell.first_look()
            out = cell.learn_grasp(label, args.budget, similarity=True, obs=obs)
            grasp = out.grasp
            offset = math.hypot(grasp.u, grasp.v)
            # the trials moved it: A's grasp and truth once it is back at A, settled
            cell.place_at(pose_a)
            truth_a = cell.truth()
            obs_a = cell.first_look()
            x, y, yaw = grasp.in_table((obs_a.centroid.x, obs_a.centroid.y), obs_a.axis_angle)
            success_a, grade_a = one_trial(cell, grasp, obs_a)
            learned_at_a = bool(out.success)
            for turn in args.turns:
                pose_b = (pose_a[0], pose_a[1], wrap(pose_a[2] + math.radians(turn)))
                cell.place_at(pose_b)
                truth_b = cell.truth()
                turned, tilt = motion(truth_a['orientation'], truth_b['orientation'])
                ca, cb = truth_a['center_of_mass'][:2], truth_b['center_of_mass'][:2]
                cos, sin = math.cos(turned), math.sin(turned)
                dx, dy = x - ca[0], y - ca[1]
                true_x, true_y = cb[0] + cos * dx - sin * dy, cb[1] + sin * dx + cos * dy
                obs_b = cell.first_look()
                bx, by, byaw = grasp.in_table(
                    (obs_b.centroid.x, obs_b.centroid.y), obs_b.axis_angle
                )
                row = dict(
                    object=label,
                    tilt_change_deg=tilt,
                    seed=seed,
                    turn_deg=turn,
                    learned_optimal_at_a=learned_at_a,
                    grasp_offset_mm=1000 * offset,
                    success_at_a=success_a,
                    grade_at_a=grade_a,
                    point_error_mm=1000 * math.hypot(bx - true_x, by - true_y),
                    line_error_deg=abs(math.degrees(wrap(byaw - (yaw + turned), math.pi))),
                    com_line_mm_at_a=1000 * distance_from_line(ca, x, y, yaw),
                    com_line_mm_at_b=1000 * distance_from_line(cb, bx, by, byaw),
                )
                row['success_at_b'], row['grade_at_b'] = one_trial(cell, grasp, obs_b)
                cell.place_at(pose_b)
                start = len(cell.trial_log)
                relearn = cell.learn_grasp(label, args.budget, similarity=True)
                trials = cell.trial_log[start:]
                row.update(
                    relearn_known=bool(relearn.known),
                    relearn_trials=len(trials),
                    relearn_success=any(is_success(t) for t in trials),
                )
                rows.append(row)
                print(
                    f'  {label:10s} seed {seed} turn {turn:4.0f}: point off '
                    f'{row["point_error_mm"]:5.1f} mm, line off {row["line_error_deg"]:4.1f} deg; '
                    'at A '
                    f'{"held" if success_a else "failed"}, at B '
                    f'{"held" if row["success_at_b"] else "failed"}; relearn '
                    f'{len(trials)} trial(s) {"held" if row["relearn_success"] else "failed"}',
                    flush=True,
                )
        except RuntimeError as error:  # a pose out of reach, the part out of view
            print(f'  {label}: {error}', flush=True)
        finally:
            cell.close()
    return rows


def main():
    parser = argparse.ArgumentParser(prog='./cell experiment re_presentation')
    parser.add_argument('--split', default='random_urdfs_train', choices=world_files.SPLIT_NAMES)
    parser.add_argument('--world', default=DEFAULT_DIR)
    parser.add_argument('--limit', type=int, default=40)
    parser.add_argument('--objects', nargs='*', default=[], help='catalog names besides the split')
    parser.add_argument('--seeds', type=int, nargs='+', default=[0])
    parser.add_argument('--turns', type=float, nargs='+', default=[180.0, 90.0])
    parser.add_argument('--budget', type=int, default=5)
    parser.add_argument('--jobs', type=int, default=2)
    parser.add_argument('--out', default='/tmp/re_presentation')
    args = parser.parse_args()
    manifest = world_files.ensure_split(args.world, args.split, log=print)[: args.limit]
    objects = [os.path.abspath(r['urdf']) for r in manifest] + list(args.objects)
    args.object_dirs = sorted({os.path.dirname(n) for n in objects if n.endswith('.urdf')})
    jobs = [(name, seed, k, args) for seed in args.seeds for k, name in enumerate(objects)]
    with multiprocessing.get_context('spawn').Pool(args.jobs) as pool:
        rows = [r for rs in pool.imap(run_object, jobs) for r in rs]
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, 're_presentation.csv')
    with open(path, 'w', newline='') as out:
        writer = csv.DictWriter(out, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print(f'\n{len(rows)} rows in {path}')
    for turn in args.turns:
        at = [r for r in rows if r['turn_deg'] == turn]
        if not at:
            continue
        errors = np.array([r['point_error_mm'] for r in at])
        flipped = [r for r in at if r['point_error_mm'] > 3.0 and r['grasp_offset_mm'] > 3.0]
        failed = [r for r in at if not r['success_at_b']]
        went_on = [r for r in failed if r['relearn_success']]
        print(
            f'turn {turn:.0f} deg, {len(at)} presentations: grasp point off by median '
            f'{np.median(errors):.1f} mm, 90th percentile {np.percentile(errors, 90):.1f} mm; '
            f'{len(flipped)} off by more than 3 mm (of a grasp more than 3 mm off centre); '
            f'known grasp held at A {sum(r["success_at_a"] for r in at)}, at B '
            f'{len(at) - len(failed)}; where it failed at B, the next goal held in '
            f'{len(went_on)} of {len(failed)}'
        )
    return 0


if __name__ == '__main__':
    sys.exit(main())
