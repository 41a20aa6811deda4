"""The samplers on their own (renderer/samplers): what each promises, number by number.

* independent is rng.py's streams, bit for bit;
* every sample is uniform in each pair and the pairs are independent (χ² over pixels at a
  fixed pass: each pixel's scrambles are its own, so the pixels are independent draws);
* the pairs a bounce uses are not correlated within a pixel across its passes (Pearson r
  and χ² of independence of each pixel's table; the same padding without the index
  shuffle is the negative control);
* stratification: stratified's strata and Sobol's elementary intervals, for prefixes and
  aligned blocks of passes;
* Sobol's matrices are Joe and Kuo's (scipy's unscrambled Sobol as the witness), and dims 0
  and 1 form a (0, 2)-sequence;
* a pass's numbers depend on (seed, pass, pixel, dim) alone;
* the star discrepancy is exact (brute force) and orders the samplers as theory says.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy import stats as sps
from scipy.stats import qmc

from renderer import rng
from renderer.samplers import SAMPLERS, make_sampler, point_set
from renderer.samplers import bits, joe_kuo
from renderer.samplers.discrepancy import net_t_value, star_discrepancy

from stats import check, chi2_counts

DIMS = [rng.PIXEL] + [rng.bounce_dim(d, o) for d in (0, 1, 5) for o in range(rng.DIMS_PER_BOUNCE)]
QMC = ("stratified", "sobol")


def wave(name, passes, pixels, seed=7, n_pixels=4096):
    return make_sampler(name).samples(seed, np.asarray(passes), np.asarray(pixels), n_pixels)


def cells(u, v, nx, ny):
    return np.minimum((u * nx).astype(np.int64), nx - 1) * ny + np.minimum((v * ny).astype(np.int64), ny - 1)


# --------------------------------------------------------------------------------------------
def test_independent_is_rng_bit_for_bit():
    r = np.random.default_rng(0)
    passes, pixels = r.integers(0, 1000, 5000), r.integers(0, 4096, 5000)
    keys = rng.pixel_sample_keys(3, passes, pixels, 4096)
    w = wave("independent", passes, pixels, seed=3)
    sid = r.permutation(5000)[:1200]
    for dim in DIMS[:6]:
        for got, want in zip(w.uniform2(None, dim), rng.uniform2(keys, dim)):
            assert np.array_equal(got, want)
        for got, want in zip(w.uniform2(sid, dim), rng.uniform2(keys[sid], dim)):
            assert np.array_equal(got, want)


@pytest.mark.parametrize("name", SAMPLERS)
def test_a_sample_depends_on_seed_pass_pixel_and_dim_alone(name):
    """The numbers of (pass, pixel) are the same in any wave, order or subset."""
    passes, pixels = np.meshgrid(np.arange(40), np.arange(50), indexing="ij")
    passes, pixels = passes.ravel(), pixels.ravel()
    whole = wave(name, passes, pixels)
    perm = np.random.default_rng(1).permutation(len(passes))
    shuffled = wave(name, passes[perm], pixels[perm])
    part = perm[:300]
    for dim in DIMS[:5]:
        a = np.stack(whole.uniform2(None, dim))
        b = np.stack(shuffled.uniform2(None, dim))
        assert np.array_equal(a[:, perm], b)
        assert np.array_equal(a[:, part], np.stack(whole.uniform2(part, dim)))
        assert a.dtype == np.float32 and (a >= 0).all() and (a < 1).all()
    assert not np.array_equal(np.stack(whole.uniform2(None, 1)), np.stack(wave(name, passes, pixels, seed=8).uniform2(None, 1)))


# -- uniform, and independent between pairs, for one sample ----------------------------------
N_PIX = 8192
PASSES = (0, 1, 2, 3, 5, 17, 64, 1000)


@pytest.mark.parametrize("name", SAMPLERS)
def test_each_pair_is_uniform_at_every_pass(name):
    """Pass k of 8192 pixels: the pair (u1, u2) of each dimension is uniform in [0, 1)²
    (χ² on 8 × 8 cells), and so is each coordinate alone on 64 intervals."""
    tests = len(PASSES) * len(DIMS) * 3
    for k in PASSES:
        w = wave(name, np.full(N_PIX, k), np.arange(N_PIX))
        for dim in DIMS:
            u1, u2 = (np.asarray(u, np.float64) for u in w.uniform2(None, dim))
            for obs, nb in ((np.bincount(cells(u1, u2, 8, 8), minlength=64), 64),
                            (np.bincount(cells(u1, 0 * u1, 64, 1), minlength=64), 64),
                            (np.bincount(cells(u2, 0 * u2, 64, 1), minlength=64), 64)):
                check(chi2_counts(obs, np.full(nb, N_PIX / nb), n_tests=tests,
                                  name=f"{name} pass {k} dim {dim}"))


@pytest.mark.parametrize("name", SAMPLERS)
def test_the_pairs_of_a_sample_are_independent(name):
    """Pass k of 8192 pixels: the first coordinates of two pairs (the pixel jitter and a
    bounce's four pairs, and across bounces) are jointly uniform (χ² on 8 × 8 cells)."""
    pairs = [(a, b) for i, a in enumerate(DIMS[:6]) for b in DIMS[i + 1:6]] + [(DIMS[1], DIMS[5]), (DIMS[3], DIMS[8])]
    tests = 3 * len(pairs) * 2
    for k in (0, 3, 40):
        w = wave(name, np.full(N_PIX, k), np.arange(N_PIX))
        for a, b in pairs:
            ua, ub = w.uniform2(None, a), w.uniform2(None, b)
            for c in (0, 1):
                obs = np.bincount(cells(ua[c].astype(np.float64), ub[1 - c].astype(np.float64), 8, 8), minlength=64)
                check(chi2_counts(obs, np.full(64, N_PIX / 64), n_tests=tests,
                                  name=f"{name} pass {k} dims {a}×{b}"))


# -- no correlation between pairs within a pixel ---------------------------------------------
def pixel_passes(name, dim, n_pix=512, n=64, seed=5):
    passes, pixels = np.meshgrid(np.arange(n), np.arange(n_pix))
    u = wave(name, passes.ravel(), pixels.ravel(), seed=seed).uniform2(None, dim)
    return [np.asarray(c, np.float64).reshape(n_pix, n) for c in u]


def within_pixel_dependence(xa, xb, bins=4):
    """Two measures over the passes of each pixel (rows), averaged over the pixels:
    r: each pixel's Pearson correlation; r2: its mean square × (n − 1), which is 1 for
    independent numbers; chi2: Pearson's χ² of independence of each pixel's bins × bins
    table over its degrees of freedom, 1 for independent numbers."""
    n_pix, n = xa.shape
    da, db = xa - xa.mean(1, keepdims=True), xb - xb.mean(1, keepdims=True)
    r = (da * db).sum(1) / np.sqrt((da ** 2).sum(1) * (db ** 2).sum(1))
    table = np.zeros((n_pix, bins * bins))
    cell = cells(xa.ravel(), xb.ravel(), bins, bins)
    np.add.at(table, (np.repeat(np.arange(n_pix), n), cell), 1)
    table = table.reshape(n_pix, bins, bins)
    expect = table.sum(2, keepdims=True) * table.sum(1, keepdims=True) / n
    with np.errstate(divide="ignore", invalid="ignore"):
        chi2 = np.where(expect > 0, (table - expect) ** 2 / expect, 0).sum((1, 2))
    return r, float((r ** 2).mean() * (n - 1)), float(chi2.mean() / (bins - 1) ** 2)


@pytest.mark.parametrize("name", SAMPLERS)
def test_no_correlation_between_the_pairs_of_a_bounce_within_a_pixel(name):
    """Over the 64 passes of each of 512 pixels, the coordinates of the pixel jitter and of
    one bounce's light selection, light point, BSDF direction and lobe/roulette pairs:
    * no correlation on average: the pixels' Pearson r has mean 0 (z-test on its spread);
    * no strong dependence in any pixel: r² and the χ² of independence of 4 × 4 tables
      stay near their value for independent numbers (1). The stratified and Sobol
      sequences of two pairs both stratify every aligned block of passes, so their strata
      pair up (in each pixel, two passes that split one pair's halves split the other's
      too): that costs up to ~1.8× in r² and ~1.4× in χ² (measured; a bilinear
      interaction between two pairs is estimated that much worse than with independent
      numbers). The same pairs without the index shuffle reach ~37 and ~21 (below)."""
    dims = [rng.PIXEL] + [rng.bounce_dim(1, o) for o in range(rng.DIMS_PER_BOUNCE)]
    u = {d: pixel_passes(name, d) for d in dims}
    combos = [(a, b, ca, cb) for i, a in enumerate(dims) for b in dims[i + 1:] for ca in (0, 1) for cb in (0, 1)]
    r2_bound, chi2_bound = (1.3, 1.2) if name == "independent" else (2.2, 1.6)
    for a, b, ca, cb in combos:
        r, r2, chi2 = within_pixel_dependence(u[a][ca], u[b][cb])
        z = r.mean() / (r.std(ddof=1) / np.sqrt(len(r)))
        assert abs(z) < sps.norm.isf(1e-3 / 2 / len(combos)), (name, a, b, ca, cb, z)
        assert r2 < r2_bound and chi2 < chi2_bound, (name, a, b, ca, cb, r2, chi2)


def test_padding_without_the_shuffle_is_correlated():
    """The negative control: Sobol pairs that share the pass index unshuffled (each pair
    only Owen-scrambled by its own seed) fall into matching halves in every pixel."""
    n_pix, n = 512, 64
    k = np.tile(np.arange(n, dtype=np.uint32), n_pix)
    seeds = bits.hash32(np.repeat(np.arange(n_pix, dtype=np.uint32), n))
    x = [bits.to_unit(bits.owen(bits.reverse(k), bits.hash32(seeds ^ np.uint32(c)))).astype(np.float64).reshape(n_pix, n)
         for c in (11, 12)]
    _, r2, chi2 = within_pixel_dependence(*x)
    assert r2 > 10 and chi2 > 5, (r2, chi2)


# -- stratification ----------------------------------------------------------------------------
def block(name, dim, start, n, pixel=3, seed=2):
    w = wave(name, np.arange(start, start + n), np.full(n, pixel), seed=seed)
    return [np.asarray(c, np.float64) for c in w.uniform2(None, dim)]


@pytest.mark.parametrize("dim", DIMS[:6])
def test_stratified_fills_every_stratum(dim):
    """Passes 0 … 4^m − 1, and every aligned block of 4^m passes, put one sample in each
    cell of the 2^m × 2^m grid; 2·4^m passes two in each cell, diagonally opposite."""
    for pixel in (0, 5, 4095):
        for m in range(0, 5):
            n = 4 ** m
            for start in (0, n, 7 * n):
                x, y = block("stratified", dim, start, n, pixel)
                assert np.array_equal(np.bincount(cells(x, y, 2 ** m, 2 ** m), minlength=n), np.ones(n)), (pixel, m, start)
                x, y = block("stratified", dim, 2 * start, 2 * n, pixel)
                assert np.array_equal(np.bincount(cells(x, y, 2 ** m, 2 ** m), minlength=n), 2 * np.ones(n))
                for c in (x, y):        # each axis into 2^(m+1) intervals
                    assert np.array_equal(np.bincount(cells(c, c, 2 ** (m + 1), 1), minlength=2 * 2 ** m),
                                          (n // 2 ** m) * np.ones(2 ** (m + 1)))


@pytest.mark.parametrize("dim", DIMS[:6])
def test_sobol_blocks_are_0_m_2_nets(dim):
    """Every aligned block of 2^m passes of one pixel is a (0, m, 2)-net: one sample in each
    elementary interval of area 2^−m, in every one of its m + 1 shapes."""
    for pixel in (0, 9):
        for m in range(0, 11):
            n = 2 ** m
            for start in (0, n, 5 * n):
                x, y = block("sobol", dim, start, n, pixel)
                for a in range(m + 1):
                    got = np.bincount(cells(x, y, 2 ** a, 2 ** (m - a)), minlength=n)
                    assert np.array_equal(got, np.ones(n)), (pixel, m, start, a)


# -- Sobol's matrices ---------------------------------------------------------------------------
def test_direction_numbers_are_joe_and_kuos():
    """The points of joe_kuo's generator matrices, in every dimension of the table, are
    scipy's unscrambled Sobol points (scipy visits them in Gray-code order)."""
    n = 4096
    i = np.arange(n)
    mine = joe_kuo.sobol_points(n, range(joe_kuo.DIMENSIONS))[i ^ (i >> 1)]
    assert np.array_equal(mine, qmc.Sobol(joe_kuo.DIMENSIONS, scramble=False).random(n))
    for d in range(1, joe_kuo.DIMENSIONS):
        m = np.array([int(c) for c in joe_kuo.generator_columns(d)], object)
        v = [int(c) >> (32 - k) for k, c in enumerate(m, start=1)]      # m_k
        assert all(mk % 2 == 1 and mk < 2 ** k for k, mk in enumerate(v, start=1))


def test_the_sobol_sampler_is_the_first_two_sobol_dimensions():
    j = np.concatenate([np.arange(5000), np.random.default_rng(0).integers(0, 2 ** 32, 5000)]).astype(np.uint32)
    x, y = make_sampler("sobol").unscrambled(j)
    for got, dim in ((x, 0), (y, 1)):
        cols = joe_kuo.generator_columns(dim)
        want = np.zeros(len(j), np.uint32)
        for b in range(32):
            want ^= np.where((j >> np.uint32(b)) & np.uint32(1), cols[b], np.uint32(0))
        assert np.array_equal(got, want)


def test_the_first_sobol_pair_is_a_0_2_sequence_and_later_pairs_are_not():
    for m in range(1, 13):
        assert net_t_value(joe_kuo.sobol_points(2 ** m, [0, 1])) == 0
    assert max(net_t_value(joe_kuo.sobol_points(2 ** m, [2, 3])) for m in range(1, 11)) >= 1


# -- the bit machinery ----------------------------------------------------------------------
def test_reverse_and_owen():
    x = np.random.default_rng(2).integers(0, 2 ** 32, 2000, dtype=np.uint64).astype(np.uint32)
    assert np.array_equal(bits.reverse(x), [int(f"{int(v):032b}"[::-1], 2) for v in x])
    # Owen's scramble is a nested permutation: the top m bits of the result are a bijection
    # of the top m bits of the input, for every m (so dyadic intervals map onto dyadic ones)
    k = np.arange(1 << 12, dtype=np.uint32) << np.uint32(20)
    seed = np.full(len(k), 0x1234567, np.uint32)
    o = bits.owen(k, seed)
    for m in range(1, 13):
        top = o >> np.uint32(32 - m)
        assert len(np.unique(top)) == 2 ** m
        assert np.array_equal(np.unique(top[k >> np.uint32(32 - m) == 1]).size, 1)


# -- discrepancy ------------------------------------------------------------------------------
def _brute_force_discrepancy(p):
    n = len(p)
    us, vs = np.append(p[:, 0], 1.0), np.append(p[:, 1], 1.0)
    op = ((p[None, None, :, 0] < us[:, None, None]) & (p[None, None, :, 1] < vs[None, :, None])).sum(2) / n
    cl = ((p[None, None, :, 0] <= us[:, None, None]) & (p[None, None, :, 1] <= vs[None, :, None])).sum(2) / n
    area = us[:, None] * vs[None, :]
    return max(np.abs(op - area).max(), np.abs(cl - area).max())


def test_star_discrepancy_is_exact():
    r = np.random.default_rng(4)
    for n in (1, 2, 3, 10, 50, 200):
        p = r.random((n, 2))
        assert star_discrepancy(p) == pytest.approx(_brute_force_discrepancy(p), abs=1e-12)
    a, b = 0.3, 0.8            # one point: D* = max(a, b, 1 − ab)
    assert star_discrepancy([[a, b]]) == pytest.approx(max(a, b, 1 - a * b))


def test_discrepancy_orders_the_samplers():
    """Mean D* of 20 pixels' first 256 passes: Sobol < stratified < independent, each
    near its rate (1/√n: ~0.07; n^−3/4: ~0.03; log²n/n: ~0.013)."""
    d = {name: np.mean([star_discrepancy(point_set(name, 256, pixel=p, dim=3)) for p in range(20)])
         for name in SAMPLERS}
    assert d["sobol"] < 0.6 * d["stratified"] < 0.6 * 0.6 * d["independent"], d
