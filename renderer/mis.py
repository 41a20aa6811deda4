"""Multiple importance sampling weights.

With n strategies taking n_i = c_i·N samples, the combined density is p̄(x) = Σ c_i p_i(x) and
the estimator (1/N) Σ_i Σ_j f(X_ij) / p̄(X_ij) is the balance heuristic (Veach 1997). Here
each vertex takes one light sample and one BSDF sample (c_light = c_bsdf = 1/2, N = 2), so
each sample contributes f / (p_light + p_bsdf): the weight of a sample drawn by strategy i
is w_i = p_i / (p_light + p_bsdf). The power heuristic (β = 2) sharpens it: w_i = p_i² / Σ p_k².
"""
from __future__ import annotations

import numpy as np


def balance_heuristic(p_this, p_other):
    """w = c·p_this / p̄ with p̄ = c·p_this + c·p_other (c = 1/2 for one sample each)."""
    p_bar = 0.5 * p_this + 0.5 * p_other
    with np.errstate(divide="ignore", invalid="ignore"):
        w = 0.5 * p_this / p_bar
    return np.where(p_bar > 0, w, 0)


def power_heuristic(p_this, p_other):
    """w = p_this² / (p_this² + p_other²)."""
    a, b = p_this * p_this, p_other * p_other
    with np.errstate(divide="ignore", invalid="ignore"):
        w = a / (a + b)
    return np.where(a + b > 0, w, 0)


HEURISTICS = {"balance": balance_heuristic, "power": power_heuristic}
