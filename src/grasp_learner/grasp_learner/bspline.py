"""B-spline function approximation of Q(s, a) (Zhang & Roessler).

Each input dimension j has uniform knots over [low_j, high_j] and B-spline basis
functions N_j,i of order k_j (degree k_j - 1). The approximation is the tensor product

    Q(x) = sum_i c_i * prod_j N_j,i_j(x_j)

whose weights c are the control vertices. Only the k_j basis functions of each dimension
that are non-zero at x_j are evaluated (so a query costs prod_j k_j products, not the
number of weights), and the products are normalized to sum to one. The gradient of Q
with respect to c is the vector of those basis products, so a TD step is
``c += alpha * delta * basis``. No rclpy.
"""

import dataclasses
import math

import numpy as np


@dataclasses.dataclass
class Dimension:
    low: float
    high: float
    intervals: int  # knot intervals over [low, high]
    order: int = 2  # k: 2 = piecewise linear, 3 = quadratic, 4 = cubic

    def __post_init__(self):
        if not (np.isfinite(self.low) and np.isfinite(self.high) and self.high > self.low):
            raise ValueError(f'dimension needs low < high, got [{self.low}, {self.high}]')
        if self.intervals < 1 or self.order < 1:
            raise ValueError('dimension needs intervals >= 1 and order >= 1')

    @property
    def count(self):
        """Number of basis functions: intervals + order - 1."""
        return self.intervals + self.order - 1

    def knots(self):
        h = (self.high - self.low) / self.intervals
        return self.low + h * np.arange(-(self.order - 1), self.intervals + self.order)

    def active(self, x):
        """``(first index, values)`` of the ``order`` basis functions non-zero at x
        (x is clipped into [low, high]); Cox-de Boor recursion on uniform knots."""
        k = self.order
        h = (self.high - self.low) / self.intervals
        x = min(max(float(x), self.low), self.high)
        span = min(int((x - self.low) / h), self.intervals - 1)  # interval index
        t = self.knots()
        i = span + k - 1  # knot index of the span
        values = np.zeros(k)
        values[0] = 1.0
        for degree in range(1, k):  # de Boor, local
            new = np.zeros(k)
            for r in range(degree + 1):
                j = i - degree + r  # basis index
                left = 0.0
                if r > 0:
                    left = (x - t[j]) / (t[j + degree] - t[j]) * values[r - 1]
                right = 0.0
                if r < degree:
                    right = (t[j + degree + 1] - x) / (t[j + degree + 1] - t[j + 1]) * values[r]
                new[r] = left + right
            values = new
        return span, values


class BSplineApproximator:
    """Q over a box of dimensions, weights in one flat array."""

    def __init__(self, dimensions, weights=None):
        self.dimensions = list(dimensions)
        self.shape = tuple(d.count for d in self.dimensions)
        size = int(np.prod(self.shape))
        if weights is None:
            weights = np.zeros(size)
        weights = np.asarray(weights, dtype=float)
        if weights.shape != (size,):
            raise ValueError(f'{size} weights expected, got {weights.shape}')
        self.weights = weights.copy()
        self._strides = np.array(
            [int(np.prod(self.shape[j + 1 :])) for j in range(len(self.shape))]
        )

    def basis(self, x):
        """``(indices, values)`` of the active tensor-product basis functions at x,
        normalized to sum to one."""
        x = np.asarray(x, dtype=float)
        if x.shape != (len(self.dimensions),) or not np.all(np.isfinite(x)):
            raise ValueError(f'input must be {len(self.dimensions)} finite numbers, got {x}')
        indices = np.zeros(1, dtype=np.int64)
        values = np.ones(1)
        for j, (dimension, stride) in enumerate(zip(self.dimensions, self._strides, strict=True)):
            first, local = dimension.active(x[j])
            idx = (first + np.arange(dimension.order)) * stride
            indices = (indices[:, None] + idx[None, :]).ravel()
            values = (values[:, None] * local[None, :]).ravel()
        total = values.sum()
        return indices, values / total if total > 0 else values

    def mirror(self, flipped):
        """The weight permutation that mirrors Q in the dimensions ``flipped`` together
        (x_j -> -x_j for each; each must span a range symmetric about 0): on uniform knots
        basis function i of such a dimension mirrors to basis function count - 1 - i."""
        index = np.arange(len(self.weights)).reshape(self.shape)
        for j in flipped:
            d = self.dimensions[j]
            if not math.isclose(d.low, -d.high):
                raise ValueError(
                    f'dimension {j} [{d.low}, {d.high}] is not symmetric about 0: it cannot mirror'
                )
            index = np.flip(index, axis=j)
        return index.ravel().copy()

    def value(self, x):
        indices, values = self.basis(x)
        return float(values @ self.weights[indices])

    def gradient(self, x):
        """dQ/dc: dense vector of the basis products at x."""
        indices, values = self.basis(x)
        grad = np.zeros_like(self.weights)
        np.add.at(grad, indices, values)
        return grad
