"""Kamon, Flash & Edelman's scheme and mechanical model against hand-worked cases."""

import math

import numpy as np
import pytest

from grasp_learner import kamon
from grasp_learner import mechanical_model as mm
from grasp_vision import contour_search as cs


def example(quality, grade, radius=0.12, location=(0.0, 0.0), matches=1):
    return kamon.Example(location, quality, grade, matches, radius)


def test_ranges_filter_margins_shrink_with_trials():
    f = kamon.RangesFilter(rate=0.1)
    examples = [example((0.1, 0.1, 0.05), 95), example((0.2, 0.3, 0.10), 92)]
    assert f.ranges([], 50)[1] == pytest.approx(kamon.POSSIBLE_MAX)  # nothing learned: all
    lo, hi = f.ranges(examples, 0)  # n = 0: all possible
    assert lo == pytest.approx([0, 0, 0]) and hi == pytest.approx(kamon.POSSIBLE_MAX)
    lo, hi = f.ranges(examples, 10)  # exp(-1) = 0.3679
    assert lo[0] == pytest.approx(0.1 - 0.1 * math.exp(-1))
    assert hi[0] == pytest.approx(0.2 + (math.pi / 2 - 0.2) * math.exp(-1))
    assert hi[2] == pytest.approx(0.10 + 0.40 * math.exp(-1))
    assert f.accepts((0.15, 0.2, 0.07), examples, 10)
    assert not f.accepts((0.75, 0.2, 0.07), examples, 10)  # a1 above 0.704
    assert f.accepts((0.75, 0.2, 0.07), examples, 0)
    assert f.ranges(examples, 1000)[1] == pytest.approx([0.2, 0.3, 0.1])  # the examples' ranges


def test_nearest_neighbour_matches_within_each_radius():
    nn = kamon.NearestNeighbour()
    examples = [example((0.0, 0.0, 0.0), 95), example((0.3, 0.0, 0.0), 92, radius=0.12)]
    assert nn.estimate((0.05, 0.0, 0.0), examples) == 95
    assert nn.estimate((0.2, 0.0, 0.0), examples) == 92
    assert nn.match((0.15, 0.0, 0.0), examples) is None  # 0.15 from both
    assert nn.estimate((0.15, 0.0, 0.0), examples) == 0.0
    examples[1].radius = 0.05
    assert nn.match((0.2, 0.0, 0.0), examples) is None


def test_rbf_interpolates_the_examples():
    rbf = kamon.RadialBasis(width=0.1, ridge=1e-9)
    one = [example((0.0, 0.0, 0.0), 90)]
    assert rbf.estimate((0.0, 0.0, 0.0), one) == pytest.approx(90, rel=1e-6)
    assert rbf.estimate((0.1, 0.0, 0.0), one) == pytest.approx(90 * math.exp(-0.5), rel=1e-6)
    two = [example((0.0, 0.0, 0.0), 90), example((0.1, 0.0, 0.0), 60)]
    k = math.exp(-0.5)  # the two centres' kernel: w = solve([[1, k], [k, 1]], g)
    w = np.linalg.solve([[1, k], [k, 1]], [90, 60])
    assert rbf.estimate((0.05, 0.0, 0.0), two) == pytest.approx(
        float(w.sum()) * math.exp(-0.125), rel=1e-6
    )
    assert rbf.estimate((0.1, 0.0, 0.0), two) == pytest.approx(60, rel=1e-6)
    assert rbf.estimate((5.0, 0.0, 0.0), two) == pytest.approx(0.0, abs=1e-9)


def test_knowledge_base_rules():
    kb = kamon.KnowledgeBase()
    assert kb.update((0.0, 0.1), (0.1, 0.1, 0.02), 95)['stored']
    # a close trial graded 85: matched, average 90, kept (not below 90), radius kept (85 >= 80)
    result = kb.update((0.0, 0.1), (0.12, 0.1, 0.02), 85)
    assert len(result['matched']) == 1 and not result['deleted'] and not result['stored']
    e = kb.examples[0]
    assert (e.grade, e.matches, e.radius) == (90.0, 2, 0.12)
    # graded 75: average (2 * 90 + 75) / 3 = 85 < 90: deleted
    result = kb.update((0.0, 0.1), (0.1, 0.1, 0.02), 75)
    assert result['deleted'][0]['grade'] == pytest.approx(85) and not kb.examples
    # a failure below 70 deletes what it matches even when the average stays high
    kb.update((0.0, 0.1), (0.1, 0.1, 0.02), 99)
    kb.examples[0].matches = 50
    assert kb.update((0.0, 0.1), (0.1, 0.1, 0.02), 60)['deleted'] and not kb.examples
    # not stored too close to a stored example; a failure that matched shrinks the radius
    kb.update((0.0, 0.1), (0.1, 0.1, 0.02), 96)
    assert not kb.update((0.0, 0.1), (0.11, 0.1, 0.02), 97)['stored']
    kb.examples[0].matches, kb.examples[0].grade = 50, 99.0
    kb.update((0.0, 0.1), (0.1, 0.1, 0.02), 78)
    assert kb.examples[0].radius == pytest.approx(0.12 * 0.7)
    assert kb.trials == 8
    with pytest.raises(ValueError, match='grade'):
        kb.update((0.0, 0.1), (0.1, 0.1, 0.02), math.nan)


def test_knowledge_base_order_and_persistence():
    kb = kamon.KnowledgeBase(
        examples=[
            example((0.1, 0.1, 0.1), 93, matches=5, location=(0.1, 0.0)),
            example((0.2, 0.1, 0.1), 97, matches=1, location=(0.2, 0.0)),
            example((0.3, 0.1, 0.1), 97, matches=4, location=(0.3, 0.0)),
        ],
        trials=12,
    )
    assert [e.location[0] for e in kb.sorted_examples()] == [0.3, 0.2, 0.1]
    again = kamon.KnowledgeBase.from_dict(kb.to_dict())
    assert again.trials == 12 and [e.to_dict() for e in again.examples] == [
        e.to_dict() for e in kb.examples
    ]
    bad = kb.to_dict()
    bad['examples'][0]['quality'] = [0.1, math.nan, 0.1]
    with pytest.raises(ValueError, match='example'):
        kamon.KnowledgeBase.from_dict(bad)
    with pytest.raises(ValueError, match='estimator'):
        kamon.SchemeParameters(estimator='magic')


def test_scheme_tries_stored_examples_first_in_both_directions():
    contour = cs.Contour([(-0.05, -0.02), (0.05, -0.02), (0.05, 0.02), (-0.05, 0.02)])
    locate = lambda f1, f2, direction: cs.locate_s3(contour, (0, 0), 0.0, 0.1, f1, f2, direction)  # noqa: E731
    quality = lambda points: cs.quality(points, (0, 0), 0.1)  # noqa: E731
    scheme = kamon.Scheme(rng=np.random.default_rng(0))
    first = scheme.choose(locate, quality)  # nothing known: an S3 sample, as it is
    assert first.source == 'heuristic' and first.estimate == 100.0
    scheme.knowledge.examples.append(example((0.0, 0.0, 0.25), 95, location=(0.25, 0.0)))
    listed = list(scheme.candidates(locate, quality))
    assert [(c.source, c.direction) for c in listed[:2]] == [('knowledge', 1), ('knowledge', -1)]
    chosen = scheme.choose(locate, quality, 'ranges+nn')
    assert chosen.source == 'knowledge' and chosen.estimate == 95
    assert chosen.points.p1 == pytest.approx([0.025, 0.02])
    # an estimator that accepts nothing: not graspable
    scheme.knowledge.examples[0].radius = 1e-6
    scheme.knowledge.examples[0].quality = (1.0, 1.0, 0.4)
    assert scheme.choose(locate, quality, 'nn') is None


def test_mechanical_model_by_hand():
    # a cylinder 100 mm long, radius 10 mm, aluminium: M = 2700 pi 1e-4 0.1 = 84.8 g
    x = np.linspace(0.0, 0.1, 101)
    cone = mm.GeneralizedCone(x, np.full_like(x, 0.01))
    assert cone.center_of_mass() == pytest.approx([0.05, 0.0])
    assert cone.mass(2700) == pytest.approx(2700 * math.pi * 1e-4 * 0.1)
    contour = cs.Contour(cone.contour())
    p = mm.ModelParameters(best=0.1, c=0.02)
    resistance = 0.577 * 0.01 * 10.0 * 2  # 0.1154 N m, both normals along the line
    across = cs.locate_s3(contour, (0.05, 0.0), 0.0, 0.1, 0.0, 0.0)
    assert mm.grade(across, cone, p) == 100.0  # no torque: Diff 0.1154 >= Best
    off = cs.locate_s3(contour, (0.05, 0.0), 0.0, 0.1, 0.2, 0.0)  # 20 mm from the centre of mass
    torque = cone.mass(2700) * 9.81 * 0.02
    assert mm.grade(off, cone, p) == pytest.approx(
        100 * math.exp(-(0.1 - (resistance - torque)) / 0.02)
    )
    slanted = cs.locate_s3(contour, (0.05, 0.0), 0.0, 0.1, 0.0, math.radians(35))
    assert mm.grade(slanted, cone, p) == 0.0  # beyond the 30 deg friction cone


def test_random_cones_are_closed_and_seeded():
    a, b = mm.random_cone(np.random.default_rng(3)), mm.random_cone(np.random.default_rng(3))
    assert np.array_equal(a.r, b.r) and 0.08 <= a.length <= 0.20
    assert a.r[0] == 0 and a.r[-1] == 0 and np.all(a.r[1:-1] > 0)
    contour = cs.Contour(a.contour())
    assert contour.contains(a.center_of_mass())
