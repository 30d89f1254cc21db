"""Zhang & Roessler's Fig. 5 with catalog objects: which position learner each new
object starts from, by medial-axis tree distance (case A reuse, B copy, C new).

A ledge is learned from scratch; a similar ledge gets case B from it; a very different
aggregate gets case C; a variant of that aggregate gets case B from the aggregate. Each
object is seen by the hand camera at a random pose, learned for ``--steps`` trials by
Algorithm 1, and stored in the library.

Run: ./cell experiment fig5_similarity_sequence [--steps 6] [--seed 0]
"""

import argparse
import os
import sys
import tempfile

from grasp_evaluation.in_process_cell import InProcessCell, grasp_error
from grasp_similarity.library import CASE_NAMES

SEQUENCE = ['ledge_5', 'ledge_3', 't_shape', 't_shape_short']


def run(sequence, steps, seed, report=print):
    rows = []
    with tempfile.TemporaryDirectory(prefix='fig5-') as directory:
        cell = InProcessCell(os.path.join(directory, 'cell.db'), seed=seed)
        try:
            for name in sequence:
                cell.present(name)
                out = cell.learn_grasp(name, steps_max=steps, similarity=True)
                m = out.match
                nearest = (
                    f"'{m.object_name}' at {m.distance * 1000:5.1f} mm"
                    if m.found
                    else 'library empty'
                )
                coa, com = grasp_error(cell, out)
                rows.append(
                    (
                        name,
                        m.found and m.object_name,
                        m.distance if m.found else None,
                        m.decision,
                        out.learner_id,
                        out.success,
                        out.steps,
                    )
                )
                report(
                    f'  {name:14s} nearest {nearest:28s} case {CASE_NAMES[m.decision]:10s} -> '
                    'position learner '
                    f"'{out.learner_id}'; {out.steps} trials, optimal {out.success}, grasp "
                    f'{com * 1000:.1f} mm '
                    'from the centre of mass'
                )
        finally:
            cell.close()
    return rows


def main():
    parser = argparse.ArgumentParser(prog='./cell experiment fig5_similarity_sequence')
    parser.add_argument('--steps', type=int, default=6)
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--objects', nargs='+', default=SEQUENCE)
    args = parser.parse_args()
    print(
        f'Fig. 5 sequence (D_min 15 mm, D_max 75 mm, Zhang-Shasha distance), {args.steps} trials '
        'per object:'
    )
    run(args.objects, args.steps, args.seed)
    return 0


if __name__ == '__main__':
    sys.exit(main())
