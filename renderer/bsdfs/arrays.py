"""Array helpers of the BSDF kernels: speed machinery below the maths.

The kernels run on every path of a bounce, so they reuse their arrays (out=, in place) with
the same operations in the same order as the formulas in their comments, which keeps every
result bit for bit; these helpers are the steps they share.
  keep(x, ok)          np.where(ok, x, 0) in x itself
  select(cond, x, y)   np.where(cond, x, y) by bit masks (no branch per element)
  dot(a, b)            a · b per column (vec.dot's roundings)
  normalized(a)        a / |a| in place (vec.normalize's roundings)
"""
from __future__ import annotations

import numpy as np


def keep(x, ok):
    """np.where(ok, x, 0) in x itself (x broadcast to ok's shape first if it is smaller)."""
    if x.shape != ok.shape:
        shape = np.broadcast_shapes(x.shape, ok.shape)
        if x.shape != shape:
            x = np.array(np.broadcast_to(x, shape))
    np.copyto(x, 0, where=~ok)
    return x


def select(cond, x, y):
    """np.where(cond, x, y) for float32 x and y (arrays or scalars, broadcast) and cond one
    flag per column, by bit masks, row by row: the same bits without a branch per element
    (np.where costs many times a multiply when cond is random, e.g. a lobe chosen per path)."""
    x, y = np.asarray(x), np.asarray(y)
    if x.dtype != np.float32 or y.dtype != np.float32 or np.ndim(cond) != 1:
        return np.where(cond, x, y)
    shape = np.broadcast_shapes(cond.shape, x.shape, y.shape)
    n = shape[-1]
    xs = np.broadcast_to(x, shape).view(np.int32).reshape(-1, n)
    ys = np.broadcast_to(y, shape).view(np.int32).reshape(-1, n)
    take_x = cond.astype(np.int32)
    np.negative(take_x, out=take_x)                  # all 32 bits set where cond
    take_y = np.invert(take_x)
    out = np.empty(shape, np.int32)
    tmp = np.empty(n, np.int32)
    for row, a, b in zip(out.reshape(-1, n), xs, ys):
        np.bitwise_and(a, take_x, out=row)
        row |= np.bitwise_and(b, take_y, out=tmp)
    return out.view(np.float32)


def dot(a, b):
    """a · b = a.x b.x + a.y b.y + a.z b.z for every column (vec.dot's roundings)."""
    d = a[0] * b[0]
    d += a[1] * b[1]
    d += a[2] * b[2]
    return d


def normalized(a):
    """a / |a| for every column, in place in a (columns of length 0 stay as they are):
    vec.normalize's roundings."""
    n = dot(a, a)
    np.sqrt(n, out=n)
    np.copyto(n, 1, where=~(n > 0))
    a /= n
    return a
