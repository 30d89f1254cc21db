"""B-spline approximator: partition of unity, polynomial reproduction, gradient."""

import numpy as np
import pytest

from grasp_learner.bspline import BSplineApproximator, Dimension


@pytest.mark.parametrize('order', [1, 2, 3, 4])
def test_partition_of_unity_and_locality(order):
    d = Dimension(-1.0, 2.0, 5, order)
    for x in np.linspace(-1.0, 2.0, 101):
        first, values = d.active(x)
        assert len(values) == order
        assert values.sum() == pytest.approx(1.0, abs=1e-12)
        assert np.all(values >= -1e-12)
        assert 0 <= first <= d.count - order


def dense_basis(d, x):
    first, values = d.active(x)
    row = np.zeros(d.count)
    row[first : first + d.order] = values
    return row


@pytest.mark.parametrize('order', [2, 3, 4])
def test_reproduces_polynomials_up_to_degree_order_minus_one(order):
    d = Dimension(0.0, 1.0, 6, order)
    xs = np.linspace(0.0, 1.0, 200)
    design = np.array([dense_basis(d, x) for x in xs])
    for degree in range(order):
        y = xs**degree
        c, *_ = np.linalg.lstsq(design, y, rcond=None)
        assert np.max(np.abs(design @ c - y)) < 1e-9, degree
    y = xs**order  # one degree more is no longer exact
    c, *_ = np.linalg.lstsq(design, y, rcond=None)
    assert np.max(np.abs(design @ c - y)) > 1e-6


def test_tensor_product_gradient_equals_the_basis_products():
    dims = [Dimension(0.0, 1.0, 4, 3), Dimension(-1.0, 1.0, 3, 2)]
    q = BSplineApproximator(dims, np.random.default_rng(0).normal(size=6 * 4))
    x = np.array([0.37, 0.21])
    grad = q.gradient(x)
    (f0, v0), (f1, v1) = dims[0].active(x[0]), dims[1].active(x[1])
    expected = np.zeros((6, 4))
    expected[f0 : f0 + 3, f1 : f1 + 2] = np.outer(v0, v1)
    assert grad == pytest.approx(expected.ravel())
    assert q.value(x) == pytest.approx(grad @ q.weights)
    # and it is the derivative: Q is linear in the weights
    step = np.zeros_like(q.weights)
    step[5] = 1e-3
    shifted = BSplineApproximator(dims, q.weights + step)
    assert (shifted.value(x) - q.value(x)) / 1e-3 == pytest.approx(grad[5])
    assert np.count_nonzero(grad) == 3 * 2  # only the active functions


def test_inputs_outside_the_box_are_clipped_and_bad_inputs_rejected():
    q = BSplineApproximator([Dimension(0.0, 1.0, 2, 2)], np.array([0.0, 1.0, 2.0]))
    assert q.value([5.0]) == pytest.approx(2.0)
    assert q.value([-5.0]) == pytest.approx(0.0)
    with pytest.raises(ValueError):
        q.value([float('nan')])
    with pytest.raises(ValueError):
        Dimension(1.0, 0.0, 2)


@pytest.mark.parametrize('order', [2, 3])
def test_the_mirror_permutation_mirrors_q_in_the_flipped_dimensions(order):
    dims = [
        Dimension(0.0, 0.06, 3, order),
        Dimension(-0.01, 0.01, 4, order),
        Dimension(-0.03, 0.03, 6, order),
    ]
    q = BSplineApproximator(
        dims, np.random.default_rng(3).normal(size=int(np.prod([d.count for d in dims])))
    )
    mirrored = BSplineApproximator(dims, q.weights[q.mirror([1, 2])])
    for x in np.random.default_rng(4).uniform(
        [0.0, -0.012, -0.03], [0.06, 0.012, 0.03], size=(50, 3)
    ):
        assert mirrored.value(x) == pytest.approx(q.value([x[0], -x[1], -x[2]]), abs=1e-12)
    with pytest.raises(ValueError, match='not symmetric about 0'):
        q.mirror([0])
