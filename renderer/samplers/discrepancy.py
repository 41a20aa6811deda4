"""How evenly a 2-D point set covers the unit square: the star discrepancy, exactly, and the
t-value of a base-2 net.

The star discrepancy of n points P in [0, 1)² is the largest gap between the share of
points in a box anchored at the origin and the box's area:

    D*(P) = sup over x, y in [0, 1] of | #(P ∩ [0, x) × [0, y)) / n − x·y |.

The supremum is reached at box corners on the points' coordinates (or 1), with the box open
or closed there; Bundschuh and Zhu (1993) give the closed form used here: with the points
sorted by x (x_1 ≤ … ≤ x_n, x_0 = 0, x_(n+1) = 1) and ξ_(j,1) ≤ … ≤ ξ_(j,j) the sorted y of
the first j of them (ξ_(j,0) = 0, ξ_(j,j+1) = 1),

    D* = max over 0 ≤ k ≤ j ≤ n of max(k/n − x_j ξ_(j,k),  x_(j+1) ξ_(j,k+1) − k/n),

the first term a closed box that holds k points, the second an open one. O(n²): exact for
the few thousand points the sampling lab shows (ties between coordinates aside). Koksma and
Hlawka bound the integration error of a function of bounded variation V by V·D*: D* of n
independent points is about 1/√n, of stratified ones about n^(−3/4), of a (0, 2)-sequence
O(log² n / n).
"""
from __future__ import annotations

import numpy as np


def star_discrepancy(points) -> float:
    """D* of an (n, 2) array of points in [0, 1)²."""
    p = np.asarray(points, np.float64).reshape(-1, 2)
    n = len(p)
    if n == 0:
        raise ValueError("the star discrepancy of no points is undefined")
    if not ((p >= 0) & (p <= 1)).all():
        raise ValueError("points must lie in the unit square")
    order = np.argsort(p[:, 0], kind="stable")
    xs = np.concatenate(([0.0], p[order, 0], [1.0]))
    ys = p[order, 1]
    column = np.empty(n + 2)                   # ξ_(j,0..j+1): 0, the sorted y so far, 1
    column[0] = 0.0
    sorted_y = np.empty(0)
    best = 0.0
    for j in range(n + 1):
        if j:
            sorted_y = np.insert(sorted_y, np.searchsorted(sorted_y, ys[j - 1]), ys[j - 1])
        xi = column[: j + 2]
        xi[1: j + 1] = sorted_y
        xi[j + 1] = 1.0
        k = np.arange(j + 1) / n
        best = max(best, float(np.max(k - xs[j] * xi[: j + 1])),
                   float(np.max(xs[j + 1] * xi[1: j + 2] - k)))
    return best


def net_t_value(points, m: int | None = None) -> int:
    """The t of a (t, m, 2)-net in base 2: the smallest t such that every elementary box of
    area 2^(t−m) (2^a × 2^(m−t−a) grids) holds exactly 2^t of the n = 2^m points."""
    p = np.asarray(points, np.float64).reshape(-1, 2)
    n = len(p)
    m = int(np.log2(n)) if m is None else m
    if n != 1 << m:
        raise ValueError("a base-2 net has a power-of-two number of points")
    for t in range(m + 1):
        k = m - t
        if all(np.all(np.bincount((np.floor(p[:, 0] * (1 << a)).astype(np.int64) << (k - a))
                                  + np.floor(p[:, 1] * (1 << (k - a))).astype(np.int64),
                                  minlength=1 << k) == 1 << t) for a in range(k + 1)):
            return t
    return m
