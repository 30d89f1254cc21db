"""Kamon, Flash & Edelman's comparative scheme (1998). No rclpy.

A candidate-generation module and a quality-estimation module work in turn until a
candidate is expected to succeed; the trial's observed grade then updates the knowledge
base. The pieces, each usable alone:

- :class:`RangesFilter`: acceptable ranges of the quality parameters ``(a1, a2, d)`` =
  the stored examples' ranges plus margins that shrink with the number of learned trials
  ``n``: ``margin = (possible_max - example_max) exp(-k n)`` (and likewise below).
- :class:`NearestNeighbour`: a candidate matches an example when it is within that
  example's radius (Euclidean, in the scaled quality space); the estimate is the grade
  of the nearest matching example. A failure that matched an example shrinks its radius.
- :class:`RadialBasis`: Gaussian RBF interpolation of the examples' average grades.
- :class:`KnowledgeBase`: examples (location ``(f1, f2)``, quality, average grade,
  matches, radius); store a trial graded at least ``store_grade`` that is not too close
  to a stored example; update the averages of the examples a trial matches; delete an
  example whose average falls below ``keep_grade`` or that matches a trial graded below
  ``fail_grade``; examples sorted by average grade, then matches.
- :class:`Scheme`: the working system's algorithm (their section IV): the stored
  examples' location parameters on the new object in both axis directions, then S3
  samples; the first candidate the selected estimators accept is performed; None when
  nothing passes ("not graspable").

Grades are in [0, 100]. Angles in radians; ``d`` is dimensionless (per main-axis length).
"""

import dataclasses
import math

import numpy as np

# the quality space's extent: a1, a2 in [0, pi/2] are the meaningful angles (the search
# never goes beyond), d in [0, 0.5] (the line crosses the object)
POSSIBLE_MIN = np.array([0.0, 0.0, 0.0])
POSSIBLE_MAX = np.array([math.pi / 2, math.pi / 2, 0.5])
ESTIMATORS = ('none', 'ranges', 'nn', 'rbf', 'ranges+nn', 'ranges+rbf', 'ranges+nn+rbf')


@dataclasses.dataclass
class SchemeParameters:
    success_grade: float = 80.0  # an estimate at least this is a go
    store_grade: float = 90.0  # store a trial graded at least this (NOTES: reconstruction)
    keep_grade: float = 90.0  # delete an example whose average falls below
    fail_grade: float = 70.0  # delete an example matching a trial graded below
    radius: float = 0.12  # initial matching radius (scaled quality space)
    radius_shrink: float = 0.7  # radius factor after a failure it matched
    min_separation: float = 0.05  # a new example is stored only this far from the others
    location_scale: tuple = (1.0, 1.0)  # weights of (f1, f2) in that separation
    quality_scale: tuple = (1.0, 1.0, 2.0)  # weights of (a1, a2, d) in every quality distance
    margin_rate: float = 0.1  # k of the ranges filter's margins
    rbf_width: float = 0.15  # Gaussian width (scaled quality space)
    rbf_ridge: float = 1e-6  # regularization of the RBF solve
    estimator: str = 'ranges+nn'  # one of ESTIMATORS (the real system's choice)
    f1_sigma: float = 0.15  # S3: f1 ~ N(0, sigma), main-axis lengths
    f2_mean: float = math.radians(5)  # S3: f2 ~ N(mean, sigma), rad, towards the centre of mass
    f2_sigma: float = math.radians(10)
    heuristic_tries: int = 60  # S3 candidates before "not graspable"

    def __post_init__(self):
        if self.estimator not in ESTIMATORS:
            raise ValueError(
                f"unknown estimator '{self.estimator}' (one of {', '.join(ESTIMATORS)})"
            )
        if not 0 < self.radius_shrink <= 1 or self.radius <= 0 or self.rbf_width <= 0:
            raise ValueError('radius and rbf_width must be positive, radius_shrink in (0, 1]')


@dataclasses.dataclass
class Example:
    location: tuple  # (f1, f2)
    quality: tuple  # (a1, a2, d)
    grade: float  # average grade over the matched trials
    matches: int = 1
    radius: float = 0.12

    def to_dict(self):
        return dataclasses.asdict(self)

    @staticmethod
    def from_dict(data):
        e = Example(
            tuple(float(v) for v in data['location']),
            tuple(float(v) for v in data['quality']),
            float(data['grade']),
            int(data['matches']),
            float(data['radius']),
        )
        if (
            len(e.location) != 2
            or len(e.quality) != 3
            or not all(math.isfinite(v) for v in (*e.location, *e.quality, e.grade, e.radius))
            or e.radius <= 0
        ):
            raise ValueError(f'bad knowledge-base example {data!r}')
        return e


class RangesFilter:
    """Acceptable ranges of the quality parameters."""

    def __init__(self, possible_min=POSSIBLE_MIN, possible_max=POSSIBLE_MAX, rate=0.1):
        self.possible_min, self.possible_max, self.rate = (
            np.asarray(possible_min),
            np.asarray(possible_max),
            rate,
        )

    def ranges(self, examples, trials):
        """``(low, high)`` arrays; everything possible while there is no example."""
        if not examples:
            return self.possible_min.copy(), self.possible_max.copy()
        q = np.array([e.quality for e in examples])
        lo, hi = q.min(axis=0), q.max(axis=0)
        shrink = math.exp(-self.rate * trials)
        return (
            lo - np.maximum(lo - self.possible_min, 0) * shrink,
            hi + np.maximum(self.possible_max - hi, 0) * shrink,
        )

    def accepts(self, quality, examples, trials):
        lo, hi = self.ranges(examples, trials)
        q = np.asarray(quality)
        return bool(np.all((q >= lo) & (q <= hi)))


def _scaled(quality, scale):
    return np.asarray(quality, float) * np.asarray(scale, float)


class NearestNeighbour:
    """Grade of the nearest example whose radius covers the candidate."""

    def __init__(self, scale=(1.0, 1.0, 1.0)):
        self.scale = scale

    def match(self, quality, examples):
        """Index of the nearest matching example, or None."""
        if not examples:
            return None
        q = _scaled(quality, self.scale)
        centres = np.array([_scaled(e.quality, self.scale) for e in examples])
        distances = np.linalg.norm(centres - q, axis=1)
        radii = np.array([e.radius for e in examples])
        inside = distances <= radii
        if not np.any(inside):
            return None
        return int(np.argmin(np.where(inside, distances, np.inf)))

    def estimate(self, quality, examples):
        """The nearest matching example's grade; 0 (a failure) when none matches."""
        k = self.match(quality, examples)
        return 0.0 if k is None else examples[k].grade


class RadialBasis:
    """Gaussian RBF interpolation of the examples' grades (0 far from every example)."""

    def __init__(self, width=0.15, ridge=1e-6, scale=(1.0, 1.0, 1.0)):
        self.width, self.ridge, self.scale = width, ridge, scale
        self._cache = None

    def _weights(self, examples):
        key = tuple((e.quality, e.grade) for e in examples)
        if self._cache is None or self._cache[0] != key:
            centres = np.array([_scaled(e.quality, self.scale) for e in examples])
            gram = self._kernel(centres, centres)
            w = np.linalg.solve(
                gram + self.ridge * np.eye(len(examples)), [e.grade for e in examples]
            )
            self._cache = (key, centres, w)
        return self._cache[1:]

    def _kernel(self, a, b):
        d2 = ((a[:, None, :] - b[None, :, :]) ** 2).sum(axis=2)
        return np.exp(-d2 / (2 * self.width**2))

    def estimate(self, quality, examples):
        if not examples:
            return 0.0
        centres, w = self._weights(examples)
        return float(self._kernel(_scaled(quality, self.scale)[None, :], centres)[0] @ w)


class KnowledgeBase:
    """Stored successful configurations and the rules that keep them."""

    def __init__(self, params=None, examples=None, trials=0):
        self.params = params or SchemeParameters()
        self.examples = list(examples or [])
        self.trials = trials  # learned trials (the ranges filter's n)

    def sorted_examples(self):
        """General examples first: by average grade, then by matches."""
        return sorted(self.examples, key=lambda e: (-e.grade, -e.matches))

    def update(self, location, quality, grade):
        """Learn one performed trial; returns what happened, for logs and tests:
        ``{'matched': [...], 'deleted': [...], 'stored': bool}`` (examples as dicts)."""
        p = self.params
        if not (math.isfinite(grade) and 0 <= grade <= 100):
            raise ValueError(f'grade must be in [0, 100], got {grade!r}')
        q = _scaled(quality, p.quality_scale)
        matched, deleted = [], []
        for e in list(self.examples):
            if np.linalg.norm(_scaled(e.quality, p.quality_scale) - q) > e.radius:
                continue
            e.grade = (e.grade * e.matches + grade) / (e.matches + 1)
            e.matches += 1
            if grade < p.success_grade:
                e.radius *= p.radius_shrink
            matched.append(e.to_dict())
            if e.grade < p.keep_grade or grade < p.fail_grade:
                self.examples.remove(e)
                deleted.append(e.to_dict())
        stored = False
        if grade >= p.store_grade:
            here = np.concatenate([q, _scaled(location, p.location_scale)])
            others = [
                np.concatenate(
                    [_scaled(e.quality, p.quality_scale), _scaled(e.location, p.location_scale)]
                )
                for e in self.examples
            ]
            if all(np.linalg.norm(here - o) >= p.min_separation for o in others):
                self.examples.append(
                    Example(
                        tuple(map(float, location)),
                        tuple(map(float, quality)),
                        float(grade),
                        1,
                        p.radius,
                    )
                )
                stored = True
        self.trials += 1
        return {'matched': matched, 'deleted': deleted, 'stored': stored}

    def to_dict(self):
        return {'trials': self.trials, 'examples': [e.to_dict() for e in self.examples]}

    @staticmethod
    def from_dict(data, params=None):
        if not isinstance(data, dict) or not isinstance(data.get('examples'), list):
            raise ValueError('a knowledge base is a dict with an examples list')
        return KnowledgeBase(
            params, [Example.from_dict(e) for e in data['examples']], int(data.get('trials', 0))
        )


@dataclasses.dataclass
class Candidate:
    location: tuple  # (f1, f2)
    direction: int  # +1 / -1: the main axis's direction taken
    points: object  # contour_search.GraspPoints
    quality: object  # contour_search.Quality
    source: str  # 'knowledge' or 'heuristic'
    estimate: float = 100.0  # the estimators' verdict (100 when none is used)


class Scheme:
    """The working system: candidates from the knowledge base, then S3, through the
    estimators. ``locate(f1, f2, direction)`` and ``quality(points)`` come from the
    object's image (grasp_vision.contour_search)."""

    def __init__(self, knowledge=None, params=None, rng=None):
        self.params = params or (knowledge.params if knowledge else SchemeParameters())
        self.knowledge = knowledge or KnowledgeBase(self.params)
        self.rng = rng or np.random.default_rng()
        self.ranges = RangesFilter(rate=self.params.margin_rate)
        self.nn = NearestNeighbour(self.params.quality_scale)
        self.rbf = RadialBasis(
            self.params.rbf_width, self.params.rbf_ridge, self.params.quality_scale
        )

    def sample_s3(self):
        p = self.params
        return float(self.rng.normal(0.0, p.f1_sigma)), float(
            self.rng.normal(p.f2_mean, p.f2_sigma)
        )

    def estimate(self, quality, estimator=None):
        """``(accepted, estimate)`` of one quality vector under ``estimator`` (a name of
        ESTIMATORS; parts joined by '+' must all accept)."""
        estimator = estimator or self.params.estimator
        q = quality.vector() if hasattr(quality, 'vector') else np.asarray(quality)
        examples = self.knowledge.examples
        value = 100.0
        for part in estimator.split('+'):
            if part == 'none':
                continue
            if part == 'ranges':
                if not self.ranges.accepts(q, examples, self.knowledge.trials):
                    return False, 0.0
            elif part == 'nn':
                # with no example the scheme cannot match anything: the heuristic is tried as is
                if examples:
                    value = self.nn.estimate(q, examples)
                    if value < self.params.success_grade:
                        return False, value
            elif part == 'rbf':
                if examples:
                    value = self.rbf.estimate(q, examples)
                    if value < self.params.success_grade:
                        return False, value
            else:
                raise ValueError(f"unknown estimator part '{part}'")
        return True, value

    def candidates(self, locate, quality):
        """Every candidate in the scheme's order (knowledge base in both directions, then
        ``heuristic_tries`` S3 samples), with the estimators' verdict, valid ones only."""
        for e in self.knowledge.sorted_examples():
            for direction in (1, -1):
                points = locate(e.location[0], e.location[1], direction)
                if points is not None:
                    yield Candidate(e.location, direction, points, quality(points), 'knowledge')
        for _ in range(self.params.heuristic_tries):
            f1, f2 = self.sample_s3()
            direction = 1 if self.rng.random() < 0.5 else -1
            points = locate(f1, f2, direction)
            if points is not None:
                yield Candidate((f1, f2), direction, points, quality(points), 'heuristic')

    def choose(self, locate, quality, estimator=None):
        """The first candidate the estimators accept, or None (not graspable)."""
        for c in self.candidates(locate, quality):
            accepted, c.estimate = self.estimate(c.quality, estimator)
            if accepted:
                return c
        return None

    def learn(self, candidate, grade):
        return self.knowledge.update(candidate.location, candidate.quality.vector(), grade)
