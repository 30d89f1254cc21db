"""``./cell eval``'s report: OUT/report.md and OUT/summary.json from the rows and the
figures (:mod:`figures`), and ``--rescore``, the same figures again from earlier runs'
CSVs. No simulator, no rclpy.
"""

import csv
import json
import os

import numpy as np

from grasp_common.truth import TRUE_LINE, TRUE_MOVE, TRUE_TILT
from grasp_evaluation.figures import (
    by_group,
    com_line_by_family,
    final_truth,
    first_trial_by_presentation,
    learning_test,
    pairwise,
    read_presentations,
    similarity_decisions,
    summarize,
    truth_agreement,
    valuation_errors,
)
from grasp_learner.strategies import STRATEGIES, SUCCESS_GRADE


def write_csv(path, fields, rows):
    with open(path, 'w', newline='') as f:
        writer = csv.DictWriter(f, fields, extrasaction='ignore')
        writer.writeheader()
        writer.writerows(rows)


def write_report(rows, args, strategies, seconds, command, settings):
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
    summary = dict(
        command=command,
        commit=args.commit,
        minutes=round(seconds / 60, 1),
        budget=args.budget,
        **settings,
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


def _family_table(title, strategies, families, values, number):
    """A report's lines: ``title`` and a table of ``values[strategy][family]``."""
    lines = ['', title, '', '| strategy | ' + ' | '.join(families) + ' |']
    lines.append('|---|' + '---|' * len(families))
    for s in strategies:
        cells = ' | '.join(format(values[s].get(f, float('nan')), number) for f in families)
        lines.append(f'| {s} | {cells} |')
    return lines
