"""The MIS weights (renderer/mis.py): for n strategies with sample counts n_i, the weights of
every heuristic sum to one over the strategies that take samples wherever one of them could
draw the point, whatever the counts; zero pdfs and zero counts give zero weights; the
path tracer's case (one light and one BSDF sample) is the textbook formula bit for bit; and
the multi-sample estimator with unequal counts is unbiased (a t-test against a closed form),
while weights that do not sum to one are rejected; and the path tracer's own light and BSDF
weights of a point sum to one at every vertex under every split (settings.light_samples,
bsdf_samples)."""
from __future__ import annotations

import numpy as np
import pytest

from renderer.mis import BSDF, HEURISTICS, LIGHT, ONE_EACH, balance_heuristic, power_heuristic

try:
    from . import stats
except ImportError:            # tests/ is not a package: pytest puts it on sys.path
    import stats

ALPHA = 0.01
N_TESTS = 9            # the statistical tests of this module (Bonferroni)
LEVEL = dict(alpha=ALPHA, n_tests=N_TESTS)

COUNTS = [(1, 1), (1, 3), (5, 2), (2, 0), (0, 4), (1, 1, 1), (1, 2, 5), (3, 0, 1), (1, 4, 0, 2)]


def random_pdfs(n_strategies, n, seed):
    """pdfs over six decades, each strategy zero at a random tenth of the points, and every
    strategy zero at some points (the sample could not have been drawn at all)."""
    g = np.random.default_rng(seed)
    pdfs = 10.0 ** g.uniform(-3, 3, (n_strategies, n))
    pdfs[g.random((n_strategies, n)) < 0.1] = 0
    pdfs[:, :n // 20] = 0
    return list(pdfs)


@pytest.mark.parametrize("name", sorted(HEURISTICS))
@pytest.mark.parametrize("counts", COUNTS)
def test_weights_sum_to_one(name, counts):
    h = HEURISTICS[name]
    pdfs = random_pdfs(len(counts), 20_000, seed=len(counts) * 10 + sum(counts))
    w = np.array([h(i, pdfs, counts) for i in range(len(counts))])
    assert np.all((w >= 0) & (w <= 1))
    drawable = sum(p for n, p in zip(counts, pdfs) if n > 0) > 0
    assert 0 < drawable.sum() < len(drawable)          # both cases occur
    np.testing.assert_allclose(w.sum(axis=0)[drawable], 1, rtol=1e-12)
    assert np.all(w[:, ~drawable] == 0)
    for i, n in enumerate(counts):
        if n == 0:                          # a strategy without samples weighs nothing
            assert np.all(w[i] == 0)
        # where only strategy i could draw x, it takes all of it
        alone = (pdfs[i] > 0) & (sum(p for j, p in enumerate(pdfs) if j != i and counts[j]) == 0)
        if n > 0:
            assert np.all(w[i][alone] == 1)


@pytest.mark.parametrize("counts", COUNTS)
def test_weights_closed_form(counts):
    """balance: n_i p_i / Σ n_j p_j; power: (n_i p_i)² / Σ (n_j p_j)²."""
    pdfs = random_pdfs(len(counts), 1000, seed=7)
    n = np.array(counts, np.float64)[:, None]
    scaled = n * np.array(pdfs)
    for i in range(len(counts)):
        for h, s in ((balance_heuristic, scaled), (power_heuristic, scaled ** 2)):
            total = s.sum(axis=0)
            want = np.divide(s[i], total, out=np.zeros_like(total), where=total > 0)
            np.testing.assert_allclose(h(i, pdfs, counts), want, rtol=1e-13, atol=0)


def test_one_light_one_bsdf_sample_is_the_textbook_formula():
    """counts (1, 1): w_light = p_light / (p_light + p_bsdf) as ½ p / (½ p_light + ½ p_bsdf),
    and p_light² / (p_light² + p_bsdf²), bit for bit (the images rely on it)."""
    p_light, p_bsdf = random_pdfs(2, 10_000, seed=3)
    for this, other, i in ((p_light, p_bsdf, LIGHT), (p_bsdf, p_light, BSDF)):
        p_bar = 0.5 * this + 0.5 * other
        with np.errstate(divide="ignore", invalid="ignore"):
            balance = np.where(p_bar > 0, 0.5 * this / p_bar, 0)
            power = np.where(this ** 2 + other ** 2 > 0, this * this / (this * this + other * other), 0)
        np.testing.assert_array_equal(balance_heuristic(i, (p_light, p_bsdf)), balance)
        np.testing.assert_array_equal(balance_heuristic(i, (p_light, p_bsdf), ONE_EACH), balance)
        np.testing.assert_array_equal(power_heuristic(i, (p_light, p_bsdf)), power)
    # scalars too
    assert balance_heuristic(LIGHT, (3.0, 1.0)) == 0.75
    assert power_heuristic(BSDF, (3.0, 1.0)) == 0.1
    assert balance_heuristic(LIGHT, (0.0, 0.0)) == 0


def test_bad_counts_are_refused():
    for counts in ((1,), (1, 1, 1), (0, 0), (-1, 2)):
        with pytest.raises(ValueError):
            balance_heuristic(0, (np.ones(3), np.ones(3)), counts)
        with pytest.raises(ValueError):
            power_heuristic(0, (np.ones(3), np.ones(3)), counts)


# -- the estimator: ∫₀¹ f with a uniform and a 3x² strategy ---------------------------------
def f(x):
    return x * x + 0.1 * (x < 0.5)            # ∫₀¹ f = 1/3 + 0.05


EXACT = 1 / 3 + 0.05
PDFS = (lambda x: np.ones_like(x), lambda x: 3 * x * x)
WARPS = (lambda u: u, lambda u: np.cbrt(u))


def multi_sample(weight, counts, replicates, seed):
    """F = Σ_i (1/n_i) Σ_k w_i(X_ik) f(X_ik) / p_i(X_ik), once per replicate; the balance
    heuristic's per-sample terms also as (1/N) f / p̄, which they must equal."""
    g = np.random.default_rng(seed)
    est = np.zeros(replicates)
    N = sum(counts)
    for i, n_i in enumerate(counts):
        for _ in range(n_i):
            x = WARPS[i](g.random(replicates))
            pdfs = [p(x) for p in PDFS]
            w = weight(i, pdfs, counts)
            term = np.where(pdfs[i] > 0, w * f(x) / np.where(pdfs[i] > 0, pdfs[i], 1), 0) / n_i
            if weight is balance_heuristic:
                p_bar = sum(n / N * p for n, p in zip(counts, pdfs))
                np.testing.assert_allclose(term, f(x) / p_bar / N, rtol=1e-12)
            est += term
    return est


@pytest.mark.parametrize("name", sorted(HEURISTICS))
@pytest.mark.parametrize("counts", [(3, 1), (1, 4), (2, 0), (1, 1)])
def test_multi_sample_estimator_is_unbiased(name, counts):
    est = multi_sample(HEURISTICS[name], counts, 200_000, seed=sum(counts) * 7 + len(name))
    stats.check(stats.t_test_mean(est, EXACT, name=f"MIS {name} counts {counts}", **LEVEL))


def test_negative_control_weights_of_one():
    """Both strategies weighted 1 (the 'no-mis-weights' mistake) count f twice: rejected."""
    est = multi_sample(lambda i, pdfs, counts: np.ones_like(pdfs[0]), (3, 1), 200_000, seed=11)
    stats.check_rejects(stats.t_test_mean(est, EXACT, name="NEGATIVE CONTROL weights of one",
                                          **LEVEL))


# -- the path tracer's split: a light sample's and a BSDF sample's weights of one point -----
@pytest.mark.parametrize("name", sorted(HEURISTICS))
@pytest.mark.parametrize("split", [(1, 3), (3, 1), (4, 4), (2, 5), (1, 0), (0, 1)])
def test_the_path_tracers_weights_of_a_point_sum_to_one(name, split):
    """At every vertex the weight the integrator gives a light sample at x (light_weight)
    and the one it gives a BSDF sample that finds the same x (emission_weight, for the ray
    leaving that vertex) sum to one with the split's counts: (n_l, n_b) at the first vertex,
    (n_l, 1) after it (n_b = 0: (n_l, 0)); the balance weights are c_i p_i / p̄."""
    from renderer import Settings
    from renderer.integrator import PathTracer
    from common import builtin_scene
    n_l, n_b = split
    tracer = PathTracer(builtin_scene("veach_mis"),
                        Settings(heuristic=name, light_samples=n_l, bsdf_samples=n_b))
    p_light, p_bsdf = random_pdfs(2, 20_000, seed=n_l * 10 + n_b)
    off = np.zeros(len(p_light), bool)
    for depth in (0, 1, 3):
        counts = (n_l, n_b if depth == 0 else min(n_b, 1))
        assert tracer.split_at(depth) == counts
        w_light = tracer.light_weight(off, p_light, p_bsdf, depth) if n_l else np.zeros(len(off))
        w_bsdf = tracer.emission_weight(off, p_bsdf, lambda: p_light, depth + 1)
        drawable = (p_light > 0) & (n_l > 0) | (p_bsdf > 0) & (counts[1] > 0)
        np.testing.assert_allclose((w_light + w_bsdf)[drawable], 1, rtol=1e-12)
        if name == "balance" and n_l and counts[1]:
            c_l, c_b = n_l / sum(counts), counts[1] / sum(counts)
            p_bar = c_l * p_light + c_b * p_bsdf
            some = p_bar > 0
            np.testing.assert_allclose(w_light[some], c_l * p_light[some] / p_bar[some], rtol=1e-12)
    # a delta light: light sampling alone
    assert tracer.light_weight(np.array([True]), np.array([2.0]), np.array([0.0]), 0)[0] == 1
