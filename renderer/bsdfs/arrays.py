"""Array helpers of the BSDF kernels: speed machinery below the maths.

The kernels run on every path of a bounce, so they reuse their arrays (out=, in place) with
the same operations in the same order as the formulas in their comments, which keeps every
result bit for bit; these helpers are the steps they share.
  keep(x, ok)          np.where(ok, x, 0) in x itself
  normalized(a)        a / |a| in place (vec.normalize's roundings)
"""
from __future__ import annotations

import numpy as np

from ..vec import dot


def keep(x, ok):
    """np.where(ok, x, 0) in x itself (x broadcast to ok's shape first if it is smaller)."""
    if x.shape != ok.shape:
        shape = np.broadcast_shapes(x.shape, ok.shape)
        if x.shape != shape:
            x = np.array(np.broadcast_to(x, shape))
    np.copyto(x, 0, where=~ok)
    return x


def normalized(a):
    """a / |a| for every column, in place in a (columns of length 0 stay as they are):
    vec.normalize's roundings."""
    n = dot(a, a)
    np.sqrt(n, out=n)
    np.copyto(n, 1, where=~(n > 0))
    a /= n
    return a
