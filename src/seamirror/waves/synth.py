"""FFT synthesis of one periodic tile from the lattice modes of a wavenumber annulus
(Tessendorf 2001), with mip levels that drop the shortest waves.

Tile of edge L, n samples: array [j, i] at x = i L/n, y = j L/n (row 0 south). Lattice modes
k = 2 pi (p, q) / L whose cells overlap k_lo <= |k| < k_hi (never the mean), each carrying the
spectrum's variance in its share of the annulus (``cell_power``).
Each mode carries c(k, t) = h0(k) e^{-i w t} + conj(h0(-k)) e^{+i w t}, so c(-k) = conj(c(k))
and heights are real; a component with h0(k) alone travels along +k. E|h0|^2 = P(k) / 2 with
P the cell's integral of psi, so the expected height variance is the annulus's integral.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import numpy as np

from .spectrum import WindSea

# Spectral multiplier of each field for mode k (D: horizontal displacement, i k/|k| h, so that a
# crest gathers points toward it as a Gerstner wave does; hx = dh/dx; dxx = dDx/dx, ...).
FIELDS = ("h", "hx", "hy", "dx", "dy", "dxx", "dyy", "dxy")


def _multipliers(
    names: tuple[str, ...], kx: np.ndarray, ky: np.ndarray, k: np.ndarray
) -> np.ndarray:
    table = {
        "h": np.ones_like(k) + 0j,
        "hx": 1j * kx,
        "hy": 1j * ky,
        "dx": 1j * kx / k,
        "dy": 1j * ky / k,
        "dxx": -kx * kx / k + 0j,
        "dyy": -ky * ky / k + 0j,
        "dxy": -kx * ky / k + 0j,
    }
    return np.stack([table[n] for n in names])


CELL_SUBSAMPLES = 4  # per axis: psi is integrated over each lattice cell on a 4 x 4 grid
# a swell's share of psi smaller than this fraction of the sum it is added to changes no bit of
# it (under half its last place: 2^-54 of a double is below half an ulp of any normal one)
NO_BIT = 2.0**-54


class CellGeometry:
    """What ``cell_power`` needs of a lattice and an annulus, whatever the sea: the cells near
    the annulus, every subsample's coordinates, |k| and whether it lies inside, and the index
    structure of the per-|k| table (``_RadialTable``). A tile's lattice is fixed by its size
    and edge, so a dataset's every sample meets the same bump-band lattice: ``lattice_geometry``
    keeps it (the same numbers as building it afresh)."""

    def __init__(self, kx: np.ndarray, ky: np.ndarray, dk: float, k_lo: float, k_hi: float):
        kk = np.hypot(kx, ky)
        reach = dk / math.sqrt(2.0)
        self.shape = kx.shape
        self.near = near = (kk >= k_lo - reach) & (kk < k_hi + reach) & (kk > 0)
        self.empty = k_hi <= k_lo or not near.any()
        if self.empty:
            return
        self.cx, self.cy = cx, cy = kx[near], ky[near]
        self.offsets = offsets = ((np.arange(CELL_SUBSAMPLES) + 0.5) / CELL_SUBSAMPLES - 0.5) * dk
        # subsample (a, b) at (cx + offsets[a], cy + offsets[b]), as the loop adds them
        self.sx = cx[None, :] + offsets[:, None]
        self.sy = cy[None, :] + offsets[:, None]
        self.ks = np.hypot(self.sx[:, None, :], self.sy[None, :, :])  # (S, S, N)
        self.inside = (self.ks >= k_lo) & (self.ks < k_hi) & (self.ks > 0)
        # the per-|k| table's index: each subsample's coordinate along x (and y) is
        # X = c + offsets[a]; number the distinct |X| (a few hundred) and give every point
        # its index
        ux, inv_x = np.unique(cx, return_inverse=True)  # the lattice columns met
        uy, inv_y = np.unique(cy, return_inverse=True)
        fx, fy = np.abs(ux[:, None] + offsets), np.abs(uy[:, None] + offsets)
        values, inverse = np.unique(np.concatenate([fx.ravel(), fy.ravel()]), return_inverse=True)
        m = len(values)
        ix = inverse[: fx.size].reshape(fx.shape)[inv_x].T  # (S, N): |X| index at offset a
        iy = inverse[fx.size :].reshape(fy.shape)[inv_y].T
        # the distinct unordered pairs met by any subsample: the radial factors once for each
        ix, iy = ix[:, None, :], iy[None, :, :]
        pair = np.minimum(ix, iy) * m + np.maximum(ix, iy)  # (S, S, N): offsets (a, b)
        needed = np.zeros(m * m, bool)
        needed[pair] = True
        ids = np.flatnonzero(needed)
        # each point's place among the distinct pairs (a running count: no sort)
        self.where = (np.cumsum(needed) - 1)[pair]
        self.pair_k = np.hypot(values[ids // m], values[ids % m])
        for a in (self.near, cx, cy, self.sx, self.sy, self.ks, self.inside, self.where):
            a.flags.writeable = False
        self.pair_k.flags.writeable = False


@functools.lru_cache(maxsize=8)
def lattice_geometry(n: int, tile_m: float, k_lo: float, k_hi: float) -> CellGeometry:
    """The ``CellGeometry`` of a TileSynth's lattice (n x n modes of a tile_m tile, fft
    order) and its annulus, kept (read-only) for the next sea with the same tile."""
    dk = 2 * math.pi / tile_m
    q = np.fft.fftfreq(n, 1.0 / n).astype(int)
    kx, ky = np.meshgrid(q * dk, q * dk)
    return CellGeometry(kx, ky, dk, k_lo, k_hi)


def cell_power(
    sea: WindSea,
    kx: np.ndarray,
    ky: np.ndarray,
    dk: float,
    k_lo: float,
    k_hi: float,
    radial_table: bool = True,
    geometry: CellGeometry | None = None,
) -> np.ndarray:
    """The spectrum's variance in each lattice cell's share of the annulus k_lo <= |k| < k_hi.

    Integrating psi over cell ∩ annulus (rather than sampling it at cell centres) makes each
    band hold exactly its annulus, so bands that share edges add up to the whole spectrum:
    none counted twice, none lost. A cell straddling an edge is split between the bands on
    either side; its mode sits at the cell centre, at most dk / sqrt(2) outside the annulus.
    ``radial_table=False`` calls ``sea.psi`` at every subsample: the same bits, slower (what
    the table is tested and timed against). ``geometry``: this lattice's and annulus's
    ``CellGeometry`` if one was kept (``lattice_geometry``).
    """
    g = CellGeometry(kx, ky, dk, k_lo, k_hi) if geometry is None else geometry
    power = np.zeros(g.shape)
    if g.empty:
        return power
    psi: Callable[[np.ndarray, np.ndarray, np.ndarray, int, int], np.ndarray]
    if radial_table:
        psi = _RadialTable(sea, g).psi
    else:

        def psi(sx: np.ndarray, sy: np.ndarray, ks: np.ndarray, a: int, b: int) -> np.ndarray:
            return sea.psi(sx, sy)

    total = np.zeros(g.cx.shape)
    for a in range(CELL_SUBSAMPLES):
        for b in range(CELL_SUBSAMPLES):
            sx, sy = g.sx[a], g.sy[b]
            share = psi(sx, sy, g.ks[a, b], a, b)
            if radial_table:
                # adding only inside the annulus: elsewhere total + 0.0 == total (total is
                # never -0.0), the same bits as the reference's np.where, one temporary less
                np.add(total, share, out=total, where=g.inside[a, b])
            else:
                total += np.where(g.inside[a, b], share, 0.0)
    power[g.near] = total * (dk / CELL_SUBSAMPLES) ** 2
    return power


class _RadialTable:
    """``sea.psi`` at the cells' subsamples with everything that depends on |k| alone computed
    once per distinct |k|, the same bits as ``WindSea.psi``.

    Every subsample coordinate is a lattice value plus an offset, q dk + o, and the lattice and
    the offsets are symmetric about 0, so |k| = hypot(|x|, |y|) takes each value at up to 8
    points (hypot ignores signs and order, exactly): the wind sea's F(|k|), its spreading's
    normalisation and exponent (``WindSea.spreading_factors``: Mitsuyasu's and Elfouhaily's s,
    two lgammas) and each swell's F(|k|), four fifths of psi's cost, are evaluated on the
    distinct (|x|, |y|) pairs only (``CellGeometry``). What depends on the direction (the
    angle from the wind and from each swell, the cos-2s power) runs per point as in
    ``WindSea.psi``, except a swell whose whole share is too small to change any bit of the
    sum it is added to (a long swell's far tail in the bump band): it is left out, the same
    bits. ``tests/test_waves_synth_lattice.py`` holds the two to the same bits, so a change to
    one must reach the other.
    """

    def __init__(self, sea: WindSea, geometry: CellGeometry) -> None:
        self.sea = sea
        k = geometry.pair_k
        w = sea.omega(k)  # once for F and both spreading laws (each would compute it)
        with np.errstate(divide="ignore", invalid="ignore"):
            norm, exponent = sea.spreading_factors(k, w)
        radial = [sea.f_wind(k, w), norm, exponent] + [sw.f(k) for sw in sea.swells]
        # per distinct |k|: F, the spreading's norm and 2 s, the swells' F; psi gathers them
        # for the points of offsets (a, b) as it meets them (a point's value either way, and
        # the gathered arrays stay in the cache)
        self.where = geometry.where
        self.f, self.norm, self.exponent, *self.swell_f = radial
        # the factors of each |k| side by side in one row (2 s, norm, F, each swell's F,
        # padded to whole 16-byte pairs): psi gathers a point's in one row, one cache line,
        # instead of one gather per factor, each missing the cache (the table holds ~1e5
        # |k|, the gathers were a quarter of psi's time)
        columns = [self.exponent, self.norm, self.f, *self.swell_f]
        table = np.zeros((len(k), len(columns) + len(columns) % 2))
        for i, column in enumerate(columns):
            table[:, i] = column
        self.rows = table.view(np.complex128)  # (|k|, pairs): a row one item of take

    def psi(self, kx: np.ndarray, ky: np.ndarray, k: np.ndarray, a: int, b: int) -> np.ndarray:
        """``sea.psi(kx, ky)`` for the subsamples of offsets (a, b), k = hypot(kx, ky), the
        radial factors from the table (the same operations in the same order as
        ``WindSea.psi``)."""
        sea = self.sea
        d = sea.downwind
        at_ab = self.where[a, b]
        # each point's row of factors: 2 s, norm, F, the swells' F
        factors = np.take(self.rows, at_ab, axis=0).view(np.float64)
        # norm * |cos(theta / 2)|^(2 s), in place (the same operations, fewer temporaries)
        c = np.arctan2(d[0] * ky - d[1] * kx, d[0] * kx + d[1] * ky)
        c *= 0.5
        np.cos(c, out=c)
        np.abs(c, out=c)
        np.power(c, factors[:, 0], out=c)
        c *= factors[:, 1]  # spreading (a product: the order of its factors is exact)
        with np.errstate(divide="ignore", invalid="ignore"):
            c *= factors[:, 2]
            c /= k
        # WindSea.psi's k > 0 guard is c itself here: a subsample at k = 0 would need its cell
        # at the origin, which is never near (the mean), so the test is left out (same bits)
        out = c
        for i, sw in enumerate(sea.swells):
            # SwellSpectrum.psi with its F(|k|) from the table; its spreading is at most its
            # norm (|cos| <= 1), so f * norm / k bounds its share, rounding included
            fs = factors[:, 3 + i]
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                bound = fs * (math.exp(sw._log_norm) / math.pi) / k
            # only where the share can change a bit (out + share == out elsewhere): each of
            # those points gets the very operations WindSea.psi does
            at = np.flatnonzero((bound >= out * NO_BIT) & (k > 0))
            if not len(at):
                continue
            ds = sw.travel
            px, py, pk = kx[at], ky[at], k[at]
            theta_s = np.arctan2(ds[0] * py - ds[1] * px, ds[0] * px + ds[1] * py)
            part = fs[at] * sw.spreading(theta_s) / pk
            out[at] = out[at] + part
        return out


class TileSynth:
    """One periodic tile of the spectrum ``sea`` restricted to k_lo <= |k| < k_hi."""

    def __init__(
        self,
        sea: WindSea,
        tile_m: float,
        size: int,
        k_lo: float,
        k_hi: float,
        seed: tuple[int, ...],
        period: float | None = None,
    ) -> None:
        self.tile_m, self.size, self.period = float(tile_m), int(size), period
        n, dk = self.size, 2 * math.pi / tile_m
        self.k_lo, self.k_hi = float(k_lo), float(min(k_hi, math.pi * n / tile_m))
        q = np.fft.fftfreq(n, 1.0 / n).astype(int)  # row index -> ky units, fft order
        kx_full, ky_full = np.meshgrid(q * dk, q * dk)  # [j, i] = [ky, kx]
        # deterministic from the seed: the same unit normals at every lattice site
        rng = np.random.default_rng(list(seed))
        xi = (rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))) / math.sqrt(2)
        geometry = lattice_geometry(n, self.tile_m, self.k_lo, self.k_hi)
        power = cell_power(sea, kx_full, ky_full, dk, self.k_lo, self.k_hi, geometry=geometry)
        amp = np.sqrt(power / 2)
        # the Nyquist row and column alias +k onto -k: they never carry a mode (what the cells
        # there would hold of the annulus, a sliver at the band's top, is left out)
        amp[np.abs(q) == n // 2, :] = 0.0
        amp[:, np.abs(q) == n // 2] = 0.0
        active = amp > 0
        h0 = xi * amp
        jq, ip = np.nonzero(active & (q[None, :] >= 0))  # half plane p >= 0 (rfft layout)
        self._q, self._p = q[jq], q[ip]
        self.kx, self.ky = self._p * dk, self._q * dk
        self.k = np.hypot(self.kx, self.ky)
        self._h0 = h0[jq, ip]
        self._h0m = np.conj(h0[(-jq) % n, (-ip) % n])  # conj(h0(-k))
        w = sea.omega(self.k)
        if period is not None:  # w on multiples of 2 pi / T (never frozen): loops in T
            w0 = 2 * math.pi / period
            w = np.maximum(1.0, np.round(w / w0)) * w0
        self.omega = w
        # expected moments of what the tile holds: each half-plane mode and its mirror
        power = amp[jq, ip] ** 2 + amp[(-jq) % n, (-ip) % n] ** 2  # E|c(k)|^2
        weight = np.where(self._p > 0, 2.0, 1.0)  # p = 0 column holds both k and -k itself
        expected = weight * power
        self.variance = float(np.sum(expected))
        self.mss = float(np.sum(expected * self.k**2))
        self.modes = int(np.sum(active))
        self._cache: dict = {}
        self._setup: dict = {}

    def levels(self, min_size: int = 8) -> int:
        """Mip levels with any mode: level m keeps |k| < k_hi / 2^m on an (n / 2^m)^2 grid."""
        m = 0
        while (self.size >> (m + 1)) >= min_size and np.any(self.k < self.k_hi / 2 ** (m + 1)):
            m += 1
        return m + 1

    def coefficients(self, t: float) -> np.ndarray:
        """c(k, t) of the half-plane modes (complex128)."""
        if self.period is not None:
            t = t % self.period  # t = T gives exactly the phases of t = 0
        phase = np.exp(-1j * self.omega * t)
        return self._h0 * phase + self._h0m * np.conj(phase)

    def _level_setup(self, names: tuple[str, ...], level: int):
        key = ("setup", names, level)
        if key not in self._setup:
            nm = self.size >> level
            # level 0 holds every mode (edge cells may sit just past k_hi); level m keeps the
            # modes below k_hi / 2^m, which its (n / 2^m)^2 grid can represent
            keep = self.k < self.k_hi / 2**level if level else np.ones(self.k.shape, bool)
            mult = _multipliers(names, self.kx[keep], self.ky[keep], self.k[keep]) * nm * nm
            self._setup[key] = keep, self._q[keep] % nm, mult
        return self._setup[key]

    def fields(self, t: float, names: tuple[str, ...] = ("h",), level: int = 0) -> np.ndarray:
        """(len(names), n_m, n_m) float32 tiles at time t, mip level ``level``."""
        key = (t, names, level)
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        if len(self._cache) > 16:
            self._cache.clear()
        nm = self.size >> level
        keep, rows, mult = self._level_setup(names, level)
        spec = np.zeros((len(names), nm, nm // 2 + 1), np.complex64)
        spec[:, rows, self._p[keep]] = mult * self.coefficients(t)[keep]
        # numpy's default backward norm is the fast path; n^2 is folded into ``mult``
        out = np.fft.irfft2(spec, s=(nm, nm)).astype(np.float32, copy=False)
        self._cache[key] = out
        return out
