"""Multiple importance sampling weights (Veach 1997, chapter 9).

n strategies: strategy i takes n_i = c_i·N samples X_ik from its pdf p_i (c_i = n_i / Σ_j n_j).
Their combined density is p̄(x) = Σ_j c_j p_j(x), and the multi-sample estimator

    F = Σ_i (1/n_i) Σ_k w_i(X_ik) f(X_ik) / p_i(X_ik)

is unbiased whenever the weights of every x sum to one over the strategies that could draw it.
The balance heuristic

    w_i = c_i p_i / Σ_j c_j p_j = c_i p_i / p̄

makes F = (1/N) Σ_i Σ_k f(X_ik) / p̄(X_ik): each sample counts as if drawn from the mixture.
The power heuristic (β = 2) sharpens it toward the strategy with the largest density,

    w_i = (n_i p_i)^β / Σ_j (n_j p_j)^β,

each pdf scaled by its sample count as Mitsuba's direct integrator does (Σ n_j cancels from
the ratio, so n_i and c_i give the same weights). A strategy that takes no samples (n_i = 0)
gets weight 0; where no strategy that takes samples could draw x (Σ_j c_j p_j = 0), every
weight is 0.

The path tracer takes n_l light samples and n_b BSDF samples at a vertex (settings
light_samples, bsdf_samples; by default one each: counts (1, 1), c_light = c_bsdf = ½ and
w_light = p_light / (p_light + p_bsdf)). pdfs are given in the order of STRATEGIES:
(p_light, p_bsdf).
"""
from __future__ import annotations

import numpy as np

#: the strategies of the path tracer, in the order their pdfs are given, and their indices
STRATEGIES = ("light", "bsdf")
LIGHT, BSDF = 0, 1
#: one light sample and one BSDF sample per vertex
ONE_EACH = (1, 1)


def fractions(counts, n_strategies):
    """c_i = n_i / Σ_j n_j of the sample counts of n_strategies strategies."""
    if len(counts) != n_strategies:
        raise ValueError(f"{len(counts)} sample counts for {n_strategies} strategies")
    total = sum(counts)
    if any(n < 0 for n in counts) or total <= 0:
        raise ValueError(f"sample counts must be ≥ 0 with a positive sum, not {tuple(counts)}")
    return [n / total for n in counts]


def ratio(i, scaled):
    """scaled_i / Σ_j scaled_j, and 0 where the sum is 0."""
    total = scaled[0]
    for s in scaled[1:]:
        total = total + s
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.divide(scaled[i], total)
    return np.where(total > 0, w, 0)


def balance_heuristic(i, pdfs, counts=ONE_EACH):
    """w_i = c_i p_i / Σ_j c_j p_j: the weight of a sample that strategy i drew, pdfs the
    densities (p_1, ..., p_n) of every strategy at it (arrays or scalars)."""
    c = fractions(counts, len(pdfs))
    return ratio(i, [c_j * p_j for c_j, p_j in zip(c, pdfs)])


def power_heuristic(i, pdfs, counts=ONE_EACH, beta=2):
    """w_i = (n_i p_i)^β / Σ_j (n_j p_j)^β (β = 2: the power heuristic)."""
    fractions(counts, len(pdfs))
    scaled = [n_j * p_j for n_j, p_j in zip(counts, pdfs)]
    return ratio(i, [s * s if beta == 2 else s ** beta for s in scaled])


HEURISTICS = {"balance": balance_heuristic, "power": power_heuristic}
