"""The progressive film: per-pixel running sums in float64.

Box filter (and filter-sampled positions): each pass adds one sample per pixel. From the
sum S and the sum of squares Q of n samples:
    mean      = S / n
    variance  = (Q − S²/n) / (n − 1)          (the unbiased sample variance of one sample)
    std error = √(variance / n)                (of the mean: it falls as 1/√n)

Splatting filter (the gaussian, filters.py): pass k splats every sample i into the pixels p
its filter covers, giving per pixel a numerator and a denominator
    N_k(p) = Σ_i w(x_i − p) L_i,   D_k(p) = Σ_i w(x_i − p),
and the image is the ratio estimator over the K passes, R = ΣN_k / ΣD_k (Mitsuba's hdrfilm
divides by the summed weights the same way). Its variance, by the delta method:
    Var(R) ≈ (1/K) · Var(N_k − R·D_k) / mean(D_k)²,
    Var(N_k − R·D_k) = (ΣN_k² − 2R·ΣN_k·D_k + R²·ΣD_k²) / (K − 1),
so the film keeps ΣN, ΣN², ΣD, ΣD², ΣN·D: five float64 planes per pixel more than the box
(D, D², and N·D in three channels). `variance` reports K·Var(R) (the variance of one pass),
so that std error = √(variance / K) holds for both films.

Passes are accumulated in pass order, pixel by pixel (a whole pass is splatted at once),
so the result is bit-identical however the work was chunked. Optional named buffers
(emitted / direct / indirect, per bounce, per MIS strategy) keep sums only; a splatting
film splats them with the same weights and divides them by the same ΣD.

A buffer need not exist from the first pass: Film(..., held=()) holds none at first, and
start(names) allocates them when a view first needs them (a `Late` group). From then on
they take every new pass, and the passes before (0 … since − 1) are added to them afterwards
(add_late, splat_late: the same passes traced again give the same samples, as the random
numbers are a function of the seed, the pass and the pixel). Until it has them all, a late
buffer's mean is over the passes it holds: Σ/n of its own count, or for a splatting film
ΣN over its own ΣD of the same passes (kept for it until it is complete).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: the size of the bands of rows that Film.splat works on at once (about a core's L2 cache)
SPLAT_BAND_BYTES = 1 << 19
#: the names under which sums() hands a splatting film's weight sums to another film
WEIGHT_PLANES = ("film.weight", "film.weight_sq", "film.cross")


@dataclass(eq=False)
class Late:
    """Buffers that began at pass `since` (Film.start): they hold passes since … and the
    first `filled` passes, 0 … filled − 1, added since (the rest of 0 … since − 1 to come)."""
    names: tuple
    since: int
    filled: int = 0
    weight: np.ndarray | None = field(default=None, repr=False)   # ΣD of the passes held

    @property
    def missing(self) -> int:
        return self.since - self.filled


class Film:
    def __init__(self, width: int, height: int, buffers: tuple[str, ...] = (), rfilter=None,
                 held=None):
        """rfilter: the splatting filter (filters.py, .splats), or None for one sample per
        pixel. A film made from the buffer names of a splatting film's sums() (which name
        WEIGHT_PLANES) is a splatting film too, ready for add_sums. buffers: the names it may
        record; held: those it holds from the first pass (None: all), the others begin when
        start() names them."""
        self.width, self.height = width, height
        n = width * height
        self.sum = np.zeros((3, n))
        self.sumsq = np.zeros((3, n))
        self.spp = 0
        self.rfilter = rfilter
        self.splats = rfilter is not None or WEIGHT_PLANES[0] in buffers
        self.names = tuple(name for name in buffers if name not in WEIGHT_PLANES)
        held = self.names if held is None else [name for name in self.names if name in held]
        self.buffers = {name: np.zeros((3, n)) for name in held}
        self.late: list[Late] = []             # buffers begun after the first pass, incomplete
        self._pending = None                   # a pass's buffers not splatted yet (flush)
        if self.splats:
            self.weight = np.zeros(n)          # ΣD
            self.weight_sq = np.zeros(n)       # ΣD²
            self.cross = np.zeros((3, n))      # ΣN·D

    def add(self, pixels: slice, radiance, extra: dict | None = None):
        """Add one pass's samples (3, k) for a contiguous pixel range (one sample each)."""
        x = radiance.astype(np.float64, copy=False)
        self.sum[:, pixels] += x
        self.sumsq[:, pixels] += x * x
        if extra:
            for name, value in extra.items():
                if name in self.buffers:
                    self.buffers[name][:, pixels] += value

    def splat(self, radiance, jx, jy, extra: dict | None = None):
        """Add one whole pass of a splatting film: radiance (3, W·H) of the samples of all
        pixels in pixel order, at film positions (col + jx, row + jy). Each sample adds
        w(dx)·w(dy)·L to every pixel within the filter's reach, the offsets (dy, dx) in a
        fixed order: each pixel sums the same products in the same order however the image is
        cut into the bands of splat_band (which keep the work in the processor's cache).

        The buffers of the pass (extra) are splatted later, before anything reads them or the
        next pass is added (flush): a render's last pass is shown (mean, variance) without
        waiting for them, the viewer's 25 buffers being up to ten times the image's work."""
        self.flush()
        H, W = self.height, self.width
        wx = self.rfilter.splat_weights(jx).reshape(-1, H, W)
        wy = self.rfilter.splat_weights(jy).reshape(-1, H, W)
        acc = self._splat_planes([radiance, np.ones((1, H * W))], wx, wy)
        N, D = acc[:3], acc[-1]
        self.sum += N
        self.sumsq += N * N
        self.weight += D
        self.weight_sq += D * D
        self.cross += N * D
        for late in self.late:
            late.weight += D
        if extra:
            self._pending = ({k: v for k, v in extra.items() if k in self.buffers}, wx, wy)

    def flush(self):
        """Splat the buffers of the last pass splatted (Film.splat), if any are waiting."""
        pending, self._pending = self._pending, None
        if pending is not None:
            extra, wx, wy = pending
            names = list(extra)
            acc = self._splat_planes([extra[k] for k in names], wx, wy)
            for i, name in enumerate(names):
                self.buffers[name] += acc[3 * i:3 * i + 3]

    # -- buffers begun late ------------------------------------------------------------------
    def start(self, names) -> Late | None:
        """Hold the buffers among `names` that it records and does not hold yet, from the next
        pass on; the passes before are theirs to fill (add_late / splat_late). Returns their
        Late group (None: nothing new, or no pass yet, so that they are complete already)."""
        self.flush()
        new = tuple(name for name in self.names if name in names and name not in self.buffers)
        n = self.width * self.height
        for name in new:
            self.buffers[name] = np.zeros((3, n))
        if not new or self.spp == 0:
            return None
        late = Late(new, self.spp, weight=np.zeros(n) if self.splats else None)
        self.late.append(late)
        return late

    def add_late(self, late: Late, pixels: slice, extra: dict):
        """Add one earlier pass's buffers (3, k) for a contiguous pixel range to a late group
        (the caller counts the pass, done_late, when every range of it is in)."""
        for name in late.names:
            self.buffers[name][:, pixels] += extra[name]

    def splat_late(self, late: Late, extra: dict, jx, jy):
        """Splat one whole earlier pass's buffers into a late group, with its weights."""
        self.flush()
        H, W = self.height, self.width
        wx = self.rfilter.splat_weights(jx).reshape(-1, H, W)
        wy = self.rfilter.splat_weights(jy).reshape(-1, H, W)
        acc = self._splat_planes([extra[k] for k in late.names] + [np.ones((1, H * W))], wx, wy)
        for i, name in enumerate(late.names):
            self.buffers[name] += acc[3 * i:3 * i + 3]
        late.weight += acc[-1]

    def done_late(self, late: Late, n: int):
        """n more earlier passes are in the late group; complete, it is like any buffer."""
        late.filled += n
        if late.missing <= 0 and late in self.late:
            self.late.remove(late)
            late.weight = None

    def _late_of(self, name) -> Late | None:
        return next((late for late in self.late if name in late.names), None)

    def buffer_spp(self, name) -> int:
        """The passes a buffer holds (spp, or fewer while a late one fills)."""
        late = self._late_of(name)
        return self.spp if late is None else late.filled + self.spp - late.since

    @property
    def nbytes(self) -> int:
        """The bytes of its sums: what it holds now."""
        planes = [self.sum, self.sumsq, *self.buffers.values()]
        if self.splats:
            planes += [self.weight, self.weight_sq, self.cross]
        planes += [late.weight for late in self.late if late.weight is not None]
        return sum(p.nbytes for p in planes)

    def _splat_planes(self, planes, wx, wy):
        """The splat of each plane (rows of planes, each (k, W·H)): (Σk, W·H)."""
        H, W, R = self.height, self.width, self.rfilter.reach
        v = np.concatenate([np.asarray(p, np.float64) for p in planes])
        # a plane of zeros splats to zeros, and a plane equal to another to the same sums: only
        # the distinct ones are splatted (the buffers repeat planes: bounce0 is the emitted
        # light, a weight's three channels are one, the bounces past max_depth are empty)
        keep, source = distinct_planes(v)
        v = v[keep].reshape(-1, H, W)
        acc = np.empty((len(v) + 1, H * W))
        acc[-1] = 0
        out = acc[:-1].reshape(len(v), H, W)
        rows = max(1, SPLAT_BAND_BYTES // (8 * max(1, len(v)) * (W + 2 * R)) - 2 * R)
        for r0 in range(0, H, rows):
            out[:, r0:r0 + rows] = splat_band(v, wx, wy, R, r0, min(H, r0 + rows))
        return np.take(acc, source, axis=0)       # every plane, from its distinct one (or 0)

    def sums(self):
        """(sum, sum of squares, {buffer: sum}, spp), for add_sums of another film; a
        splatting film's weight sums travel among the buffers, as WEIGHT_PLANES (a late
        buffer that does not hold every pass yet stays out)."""
        self.flush()
        buffers = {k: v.copy() for k, v in self.buffers.items() if self._late_of(k) is None}
        if self.splats:
            w = self.weight[None, :]
            buffers.update(zip(WEIGHT_PLANES, (np.repeat(w, 3, 0), np.repeat(self.weight_sq[None, :], 3, 0),
                                               self.cross.copy())))
        return self.sum.copy(), self.sumsq.copy(), buffers, self.spp

    def add_sums(self, total, total_sq, buffers: dict, spp: int):
        """Add the sums of `spp` passes rendered elsewhere (another film's sums(), e.g. a
        chunk of passes with a seed of its own): the mean and variance below then hold for
        all the passes together. Added in a fixed order, the result is bit-identical
        wherever the parts were rendered."""
        if self.splats != (WEIGHT_PLANES[0] in buffers):
            raise ValueError("cannot merge the sums of a splatting (gaussian) film with those "
                             "of a one-sample-per-pixel (box) film")
        self.flush()
        self.sum += total
        self.sumsq += total_sq
        for name, value in buffers.items():
            if name == WEIGHT_PLANES[0]:
                self.weight += value[0]
            elif name == WEIGHT_PLANES[1]:
                self.weight_sq += value[0]
            elif name == WEIGHT_PLANES[2]:
                self.cross += value
            else:
                self.buffers[name] += value
        self.spp += spp

    def _image(self, flat):
        return flat.T.reshape(self.height, self.width, 3)

    def _ratio(self, numerator):
        """numerator / ΣD per pixel (0 where no sample weighted the pixel; with a filter's
        negative lobes ΣD may be negative: Mitsuba's hdrfilm divides then too)."""
        return np.divide(numerator, self.weight, out=np.zeros_like(numerator),
                         where=self.weight != 0)

    def mean(self):
        """(H, W, 3) float32 linear RGB, row 0 at the top."""
        if self.splats:
            return self._image(self._ratio(self.sum)).astype(np.float32, copy=False)
        n = max(self.spp, 1)
        return self._image(self.sum / n).astype(np.float32, copy=False)

    def variance(self):
        """Per-pixel sample variance of one sample (one pass of a splatting film: see the
        module docstring), (H, W, 3) float32 (zero below 2 spp)."""
        n = self.spp
        if n < 2:
            return np.zeros((self.height, self.width, 3), np.float32)
        if self.splats:
            r = self._ratio(self.sum)
            s = self.sumsq - 2 * r * self.cross + r * r * self.weight_sq
            mean_d = self.weight / n
            var = np.divide(np.maximum(s, 0) / (n - 1), mean_d * mean_d,
                            out=np.zeros_like(s), where=mean_d != 0)
        else:
            var = np.maximum(self.sumsq - self.sum * self.sum / n, 0) / (n - 1)
        return self._image(var).astype(np.float32, copy=False)

    def stderr(self):
        """Standard error of the mean, √(variance / n)."""
        return np.sqrt(self.variance() / max(self.spp, 1)).astype(np.float32, copy=False)

    def buffer(self, name):
        """The mean of a named buffer, (H, W, 3) float32 (of the passes it holds: buffer_spp)."""
        self.flush()
        late = self._late_of(name)
        if self.splats:
            weight = self.weight if late is None else late.weight
            b = self.buffers[name]
            mean = np.divide(b, weight, out=np.zeros_like(b), where=weight != 0)
            return self._image(mean).astype(np.float32, copy=False)
        return self._image(self.buffers[name] / max(self.buffer_spp(name), 1)).astype(np.float32, copy=False)


def distinct_planes(v):
    """The rows of v (C, n) to splat, and for each row the index among them of the one it
    equals bit for bit (len(kept) for a row of +0.0 only)."""
    keep, source, seen = [], np.empty(len(v), np.intp), {}
    bits = v.view(np.int64)
    step = max(1, v.shape[1] // 61)
    for i, row in enumerate(bits):
        if not row.any():
            source[i] = -1
            continue
        same = seen.setdefault(row[::step].tobytes(), [])     # (a fingerprint, then compared)
        j = next((j for j in same if np.array_equal(bits[keep[j]], row)), None)
        if j is None:
            j = len(keep)
            same.append(j)
            keep.append(i)
        source[i] = j
    source[source < 0] = len(keep)
    return keep, source


def splat_band(v, wx, wy, R, r0, r1):
    """Rows r0 .. r1 − 1 of a splatted pass: Σ over the offsets (oy, ox) ∈ [0, 2R]², in that
    order, of v·wy[oy]·wx[ox] from the sample R − oy rows above and R − ox columns left
    of each pixel (v, wx, wy (·, H, W): the planes and the weights of each sample)."""
    C, H, W = v.shape
    band = np.zeros((C, r1 - r0, W + 2 * R))
    tmp = np.empty((C, r1 - r0, W))
    for oy in range(2 * R + 1):
        s0, s1 = max(0, r0 + R - oy), min(H, r1 + R - oy)      # the sample rows that reach
        if s1 <= s0:
            continue
        n, at = s1 - s0, s0 - (r0 + R - oy)
        vy = v[:, s0:s1] * wy[oy, s0:s1]
        t = tmp[:, :n]
        for ox in range(2 * R + 1):
            np.multiply(vy, wx[ox, s0:s1], out=t)
            dest = band[:, at:at + n, ox:ox + W]
            np.add(dest, t, out=dest)
    return band[:, :, R:R + W]
