"""Kamon, Flash & Edelman's simulated experiments, with the project's figures beside the
paper's (their section III-A and V-B, Tables II-V).

1. S0 against S3: 100 grasps on each of 20 random generalized cones per strategy,
   graded by the mechanical model (Appendix A). Paper: mean grade 8 vs 70,
   P(grade > 80) 0.02 vs 0.57.
2. A learning run gathers the knowledge (the paper used the 45 configurations of its
   real experiment 2, graded 93-99): ``--train-iterations`` iterations of one trial on
   each of ``--train-objects`` other random cones, the working system with the ranges
   filter and NN (as the real robot ran), graded by the model.
3. That knowledge judges 2000 S3 grasps on the 20 test cones of (1), a grasp being
   successful when graded at least 80: the ranges filter, NN, RBF and their
   combinations; "ruled out", "false alarm" (successful but ruled out) and "miss"
   (unsuccessful but passed) as fractions of all 2000; and Table V's success rate of the
   grasps that would be performed.

Run: ./cell experiment kamon_reproduction [--seed 0]
Writes OUT/reproduction.md and OUT/judged.csv (default OUT: docs/results/kamon_reproduction).
"""

import argparse
import csv
import os
import sys

import numpy as np

from grasp_learner import kamon
from grasp_learner import mechanical_model as mm
from grasp_vision import contour_search as cs

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
METHODS = ['none', 'ranges', 'nn', 'rbf', 'ranges+nn', 'ranges+rbf', 'ranges+nn+rbf']


class Synthetic:
    """One random cone as the working system sees it: contour, centre of mass, main axis
    (known for the synthetic images, as in the paper)."""

    def __init__(self, cone):
        self.cone = cone
        self.contour = cs.Contour(cone.contour())
        self.com = cone.center_of_mass()

    def locate(self, f1, f2, direction):
        return cs.locate_s3(self.contour, self.com, 0.0, self.cone.length, f1, f2, direction)

    def quality(self, points):
        return cs.quality(points, self.com, self.cone.length)

    def grade(self, points):
        return mm.grade(points, self.cone)


def strategies(objects, rng, per_object, scheme):
    """Grades of ``per_object`` valid S0 and S3 grasps on each object, and the S3 grasps'
    quality vectors."""
    grades = {'S0': [], 'S3': []}
    s3_quality = []
    for obj in objects:
        for name in ('S0', 'S3'):
            n = 0
            while n < per_object:
                if name == 'S0':
                    points = cs.locate_s0(obj.contour, rng)
                else:
                    f1, f2 = scheme.sample_s3()
                    points = obj.locate(f1, f2, 1 if rng.random() < 0.5 else -1)
                if points is None:  # no defined boundary orientation: drawn again
                    continue
                grades[name].append(obj.grade(points))
                if name == 'S3':
                    s3_quality.append(obj.quality(points).vector())
                n += 1
    return {k: np.array(v) for k, v in grades.items()}, np.array(s3_quality)


def learning_run(objects, rng, iterations, params):
    """The working system on ``objects``: per iteration one trial on each (random order);
    returns the scheme and the mean grade of each iteration."""
    scheme = kamon.Scheme(params=params, rng=rng)
    curve = []
    for _ in range(iterations):
        grades = []
        for k in rng.permutation(len(objects)):
            obj = objects[k]
            candidate = scheme.choose(obj.locate, obj.quality)
            if candidate is None:
                grades.append(0.0)
                continue
            grade = obj.grade(candidate.points)
            scheme.learn(candidate, grade)
            grades.append(grade)
        curve.append(float(np.mean(grades)))
    return scheme, curve


def judge(scheme, qualities, grades, success_grade):
    rows = {}
    good = grades >= success_grade
    for method in METHODS:
        passed = np.array([scheme.estimate(q, method)[0] for q in qualities])
        rows[method] = dict(
            ruled_out=float(np.mean(~passed)),
            false_alarm=float(np.mean(good & ~passed)),
            miss=float(np.mean(~good & passed)),
            success=float(np.mean(good[passed])) if passed.any() else float('nan'),
            performed=int(passed.sum()),
        )
    return rows


def main():
    parser = argparse.ArgumentParser(prog='./cell experiment kamon_reproduction')
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--objects', type=int, default=20)
    parser.add_argument('--per-object', type=int, default=100)
    parser.add_argument('--train-objects', type=int, default=15)
    parser.add_argument('--train-iterations', type=int, default=15)
    parser.add_argument(
        '--out', default=os.path.join(ROOT, 'docs', 'results', 'kamon_reproduction')
    )
    args = parser.parse_args()
    params = kamon.SchemeParameters(estimator='ranges+nn')
    rng = np.random.default_rng(args.seed)
    test_objects = [Synthetic(mm.random_cone(rng)) for _ in range(args.objects)]
    train_objects = [Synthetic(mm.random_cone(rng)) for _ in range(args.train_objects)]

    grades, s3_quality = strategies(
        test_objects, rng, args.per_object, kamon.Scheme(params=params, rng=rng)
    )
    s3 = grades['S3']
    scheme, curve = learning_run(train_objects, rng, args.train_iterations, params)
    kb = scheme.knowledge
    rows = judge(scheme, s3_quality, s3, params.success_grade)

    lines = [
        '# Kamon, Flash & Edelman 1998: the simulated experiments, reproduced',
        '',
        f'Command: `./cell experiment kamon_reproduction --seed {args.seed}` '
        f'({args.objects} test cones x {args.per_object} grasps per strategy; knowledge from '
        f'{args.train_iterations} iterations on {args.train_objects} other cones). Grades by the '
        'mechanical '
        'model (Appendix A; `grasp_learner/mechanical_model.py`).',
        '',
        '## Heuristic strategies (their section III-A)',
        '',
        '| strategy | mean grade | P(grade > 80) | paper: mean | paper: P(grade > 80) |',
        '|---|---|---|---|---|',
        f'| S0 (two random boundary points) | {grades["S0"].mean():.1f} | '
        f'{np.mean(grades["S0"] > 80):.2f} | 8 | 0.02 |',
        f'| S3 (search from the centre of mass) | {s3.mean():.1f} | {np.mean(s3 > 80):.2f} | 70 '
        '| 0.57 |',
        '',
        '## The knowledge of a learning run',
        '',
        f'{kb.trials} trials (ranges filter + NN); {len(kb.examples)} examples stored, average '
        'grades '
        f'{min((e.grade for e in kb.examples), default=0):.0f}-'
        f'{max((e.grade for e in kb.examples), default=0):.0f} '
        '(paper: 45 configurations graded 93-99). Mean grade per iteration: '
        + ', '.join(f'{g:.0f}' for g in curve)
        + '.',
        '',
    ]
    lo, hi = scheme.ranges.ranges(kb.examples, kb.trials)
    lines += [
        "Acceptable ranges learned (paper's Table I is lost in the text): "
        f'a1 {np.degrees(lo[0]):.1f}-{np.degrees(hi[0]):.1f} deg, a2 {np.degrees(lo[1]):.1f}-'
        f'{np.degrees(hi[1]):.1f} deg, d {lo[2]:.3f}-{hi[2]:.3f}.',
        '',
        f'## Judging {len(s3)} S3 grasps (Tables II-V; a grasp succeeds when graded >= '
        f'{params.success_grade:.0f}; '
        'rates are fractions of all grasps)',
        '',
        '| method | ruled out | false alarm | miss | success rate of the performed | performed | '
        'paper |',
        '|---|---|---|---|---|---|---|',
    ]
    paper = {
        'none': 'success 0.57 (S3 alone)',
        'ranges': 'ruled out 0.60, false alarm 0.21, miss 0.04',
        'nn': 'Table III lost',
        'rbf': 'Table IV lost',
        'ranges+nn': 'Table V lost',
        'ranges+rbf': 'Table V lost',
        'ranges+nn+rbf': 'Table V lost; "ranges alone similar"',
    }
    for method, r in rows.items():
        lines.append(
            f'| {method} | {r["ruled_out"]:.2f} | {r["false_alarm"]:.2f} | {r["miss"]:.2f} | '
            f'{r["success"]:.2f} | {r["performed"]} | {paper[method]} |'
        )
    good = s3 >= params.success_grade
    lines += [
        '',
        'The ranges filter with the same examples after fewer learned trials (its margins, '
        '`(possible - example) exp(-0.1 n)`, shrink with n):',
        '',
        '| n | ruled out | false alarm | miss |',
        '|---|---|---|---|',
    ]
    for n in (0, 5, 10, 20, kb.trials):
        passed = np.array([scheme.ranges.accepts(q, kb.examples, n) for q in s3_quality])
        lines.append(
            f'| {n} | {np.mean(~passed):.2f} | {np.mean(good & ~passed):.2f} | '
            f'{np.mean(~good & passed):.2f} |'
        )
    text = '\n'.join(lines) + '\n'
    print(text)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, 'reproduction.md'), 'w') as f:
        f.write(text)
    with open(os.path.join(args.out, 'judged.csv'), 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(['a1_rad', 'a2_rad', 'd', 'grade'] + [f'passed_{m}' for m in METHODS])
        for q, g in zip(s3_quality, s3, strict=True):
            w.writerow(
                [f'{q[0]:.5f}', f'{q[1]:.5f}', f'{q[2]:.5f}', f'{g:.2f}']
                + [int(scheme.estimate(q, m)[0]) for m in METHODS]
            )
    print(f'wrote {args.out}/reproduction.md and judged.csv')
    return 0


if __name__ == '__main__':
    sys.exit(main())
