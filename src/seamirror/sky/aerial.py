"""Aerial perspective: the air between the eye and the sea, from the physical atmosphere's own
coefficients and tables (``atmosphere``), in the manner of Hillaire's (2020) aerial-perspective
volume.

Every sea point lies on the sea's mean surface (waves are metres against kilometres of air), so
for one eye height and one sun the light the air adds and removes depends on two numbers only:
the point's horizontal distance q from the eye and its azimuth from the sun's. One small table
over (q, azimuth) per scene holds, per entry, the transmittance T of the straight path from the
eye to the sea point and the radiance L_in the air scatters into it toward the eye (single
scattering with the sun's transmittance and the Earth's shadow, plus the multiple-scattering
table Psi_ms, exactly as the sky-view table is marched); a renderer applies
L_eye = T L_sea + L_in per pixel with one bilinear lookup (``gl/shaders/aerial.glsl``, whose
NumPy twin is :meth:`AerialTable.apply`).

Geometry: the eye h above the sea; the sea point at distance q, at z = -c q^2 (c = 1 / 2R on a
round Earth, 0 on a flat one, ``sea.earth``); along the path the altitude above the sphere is
z + c d^2 (d the horizontal distance from the eye's foot) and the local vertical tilts by 2 c d,
which sets the sun's elevation there. On a flat Earth the air is plane-parallel (altitude = z).
Spectral on the atmosphere's 16 bins, converted once per table: L_in to linear sRGB (map units),
T as the sRGB transmittance of white light (``Atmosphere.transmittance_rgb``'s convention).
Light of the moon and the night glow scattered in the path is not included (at night the air
still dims the sea).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..polar.envmap import CD_PER_UNIT
from . import atmosphere_tables as tables
from .atmosphere import AUREOLE_CONE, Atmosphere, aerosol_phase, rayleigh_phase

# Below this sun elevation its scattered light is negligible (as the sky map's): no in-scatter.
SUN_NEGLIGIBLE_DEG = -20.0


@dataclass(frozen=True)
class AerialSizes:
    distance: int = 32  # rows: q = q_max x^2 (dense near the eye, where the path turns steep)
    azimuth: int = 16  # columns: azimuth from the sun's = pi x^2 (dense toward the sun's glow)
    steps: int = 16  # segments along each path (each integrated exactly as uniform air)
    # segments of the transmittance's own march (per distance only: cheap), so a path's T is
    # exact to 0.1 % even from 10 km, where the air's density changes e-fold 8 times along it
    transmittance_steps: int = 256
    # how far the table reaches: on a round Earth past the horizon by this fraction (crests
    # beyond it), on a flat one this many eye heights, at least FLAT_MIN_M
    past_horizon: float = 0.05
    flat_heights: float = 2.0e4
    flat_min_m: float = 2.0e5


AERIAL = AerialSizes()


@dataclass(frozen=True)
class AerialTable:
    """T and L_in of the air between one eye and the sea, over (q, azimuth from the sun)."""

    transmittance: np.ndarray  # (rows, cols, 3) float32, linear sRGB of white light
    inscatter: np.ndarray  # (rows, cols, 3) float32 radiance, map units
    q_max: float  # metres: row x covers q = q_max x^2
    sun_xy: tuple[float, float]  # unit horizontal direction to the sun ((0, 0): overhead)

    def coords(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(row, column) fractions in [0, 1] of sea points at horizontal offsets xy (..., 2)
        from the eye (twin of aerial.glsl's air_uv)."""
        xy = np.asarray(xy, np.float64)
        q = np.hypot(xy[..., 0], xy[..., 1])
        s = np.asarray(self.sun_xy, np.float64)
        with np.errstate(divide="ignore", invalid="ignore"):
            c = np.where(q > 0.0, (xy @ s) / q, 1.0) if s @ s > 0.0 else np.ones_like(q)
        az = np.arccos(np.clip(c, -1.0, 1.0)) / math.pi
        return np.sqrt(np.minimum(q / self.q_max, 1.0)), np.sqrt(az)

    def lookup(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(T, L_in), each (..., 3), at horizontal offsets xy (..., 2), bilinear."""
        row, col = self.coords(xy)
        return _bilinear(self.transmittance, row, col), _bilinear(self.inscatter, row, col)

    def apply(self, radiance: np.ndarray, xy: np.ndarray) -> np.ndarray:
        """T L + L_in: the radiance (..., 3) of sea points as the eye sees it through the air."""
        t, add = self.lookup(xy)
        return np.asarray(radiance) * t + add


def table_reach(eye_height_m: float, curv: float, sizes: AerialSizes = AERIAL) -> float:
    """q_max: metres the table covers (round: past the horizon; flat: far enough to saturate)."""
    if curv > 0.0:
        return (1.0 + sizes.past_horizon) * math.sqrt(eye_height_m / curv) + 100.0
    return max(sizes.flat_min_m, sizes.flat_heights * eye_height_m)


def path_samples(
    eye_height_m: float, q: np.ndarray, curv: float, steps: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Midpoints of ``steps`` segments along the paths from the eye to the sea points at
    distances q (Q,): (horizontal distance d (Q, S), altitude (Q, S), segment lengths (Q, S),
    path lengths (Q,)). Segments shrink 3:1 toward the sea point (the air is densest there)."""
    q = np.asarray(q, np.float64)
    drop = eye_height_m + curv * q * q  # the eye's height above the sea point
    length = np.hypot(q, drop)
    u = np.linspace(0.0, 1.0, steps + 1)
    edge = 0.5 * (u + 1.0 - (1.0 - u) ** 2)  # slope 1.5 at the eye, 0.5 at the sea point
    seg = length[:, None] * edge[None, :]
    ds = np.diff(seg, axis=1)
    frac = 0.5 * (seg[:, 1:] + seg[:, :-1]) / np.maximum(length, 1e-9)[:, None]
    d = frac * q[:, None]
    z = eye_height_m - frac * drop[:, None]
    return d, z + curv * d * d, ds, length


def optical_depth_along(
    atm: Atmosphere, altitude: np.ndarray, ds: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Spectral optical depth (..., S, L) from the eye to the start of each segment, and of
    whole paths (..., L), for segments ds whose midpoints lie at these altitudes (m)."""
    p = atm.p
    h = np.maximum(altitude, 0.0)
    air = np.exp(-h / p.rayleigh_scale_height_m)
    aer = np.exp(-h / p.mie_scale_height_m)
    oz = np.maximum(0.0, 1.0 - np.abs(h - p.ozone_peak_m) / p.ozone_half_width_m)
    dens = np.stack([air, aer, oz], axis=-1) * ds[..., None]
    cum = np.cumsum(dens, axis=-2)
    return atm.extinction(cum - dens), atm.extinction(cum[..., -1, :])


def path_depth(atm: Atmosphere, altitude: np.ndarray, ds: np.ndarray) -> np.ndarray:
    """Spectral optical depth (..., L) of whole paths (samples over the last axis)."""
    p = atm.p
    h = np.maximum(altitude, 0.0)
    column = np.stack(
        [
            (np.exp(-h / p.rayleigh_scale_height_m) * ds).sum(axis=-1),
            (np.exp(-h / p.mie_scale_height_m) * ds).sum(axis=-1),
            (np.maximum(0.0, 1.0 - np.abs(h - p.ozone_peak_m) / p.ozone_half_width_m) * ds).sum(
                axis=-1
            ),
        ],
        axis=-1,
    )
    return atm.extinction(column)


def build_aerial(
    atm: Atmosphere,
    eye_height_m: float,
    sun_direction: np.ndarray | None,
    curv: float,
    sizes: AerialSizes = AERIAL,
) -> AerialTable:
    """The table for an eye this high over the sea, this sun (unit vector, or None: no sun)."""
    atm.precompute()
    h = float(eye_height_m)
    q_max = table_reach(h, curv, sizes)
    nq, na = sizes.distance, sizes.azimuth
    q = q_max * np.linspace(0.0, 1.0, nq) ** 2
    d, alt, ds, length = path_samples(h, q, curv, sizes.steps)  # (Q, S)
    tau_in, tau_path = optical_depth_along(atm, alt, ds)  # (Q, S, L), (Q, L)
    _, fine_alt, fine_ds, _ = path_samples(h, q, curv, sizes.transmittance_steps)
    tau_fine = path_depth(atm, fine_alt, fine_ds)
    solar = atm.solar
    white = tables.spectrum_to_srgb(solar)
    trans = tables.spectrum_to_srgb(solar * np.exp(-tau_fine)) / white  # (Q, 3)
    trans = np.broadcast_to(trans[:, None, :], (nq, na, 3))
    inscatter = np.zeros((nq, na, 3))
    sun_xy = (0.0, 0.0)
    if sun_direction is not None:
        s = np.asarray(sun_direction, np.float64)
        s = s / np.linalg.norm(s)
        horiz = math.hypot(s[0], s[1])
        if horiz > 1e-9:
            sun_xy = (float(s[0] / horiz), float(s[1] / horiz))
        el = math.asin(max(-1.0, min(1.0, s[2])))
        if math.degrees(el) > SUN_NEGLIGIBLE_DEG:
            inscatter = _inscatter(atm, q, d, alt, ds, tau_in, tau_path, length, el, curv, na)
    return AerialTable(
        np.ascontiguousarray(trans, np.float32),
        np.ascontiguousarray(inscatter / CD_PER_UNIT, np.float32),
        q_max,
        sun_xy,
    )


def _inscatter(atm, q, d, alt, ds, tau_in, tau_path, length, sun_el, curv, na) -> np.ndarray:
    """L_in (Q, A, 3) cd/m^2: the sky-view integrand (single + multiple scattering) marched
    along every path, for paths at azimuth pi x^2 from the sun."""
    p = atm.p
    az = math.pi * np.linspace(0.0, 1.0, na) ** 2  # (A,)
    ce, se = math.cos(sun_el), math.sin(sun_el)
    # the path's direction: horizontal q / length along the azimuth, down drop / length
    cos_h = (q / np.maximum(length, 1e-9))[:, None]  # (Q, 1)
    sin_down = np.sqrt(np.maximum(1.0 - cos_h * cos_h, 0.0))
    cos_gamma = cos_h * np.cos(az)[None, :] * ce - sin_down * se  # (Q, A)
    # the sun's elevation at each sample, from the local vertical tilted by 2 c d
    tilt = 2.0 * curv * d  # (Q, S)
    mu_s = (tilt[:, None, :] * np.cos(az)[None, :, None] * ce + se) / np.sqrt(1.0 + tilt * tilt)[
        :, None, :
    ]  # (Q, A, S)
    r = np.broadcast_to((p.earth_radius_m + np.maximum(alt, 0.0))[:, None, :], mu_s.shape)
    t_sun = atm.sun_transmittance(r, mu_s)  # (Q, A, S, L)
    psi = atm.multiple_scattering(r, mu_s)
    hh = np.maximum(alt, 0.0)
    ray_sca = np.exp(-hh / p.rayleigh_scale_height_m)[..., None] * atm.rayleigh  # (Q, S, L)
    mie_sca = np.exp(-hh / p.mie_scale_height_m)[..., None] * atm.mie_sca
    # each segment's light as if its air were uniform: e^-tau_start (1 - e^-dtau) / sigma_t,
    # exact however thick the segment (a midpoint rule loses 9 % where a segment is 1.5 thick)
    dtau = np.diff(tau_in, axis=1, append=tau_path[:, None, :])  # (Q, S, L)
    gain = np.where(dtau > 1e-6, -np.expm1(-dtau) / np.maximum(dtau, 1e-6), 1.0 - 0.5 * dtau)
    weight = np.exp(-tau_in) * gain * ds[..., None]  # (Q, S, L)
    # the phase functions depend on the path alone: sum the samples first, then weigh
    ray_w, mie_w = ray_sca * weight, mie_sca * weight
    spectrum = (
        rayleigh_phase(cos_gamma)[..., None] * np.einsum("qsl,qasl->qal", ray_w, t_sun)
        + aerosol_phase(cos_gamma, p, cone=AUREOLE_CONE)[..., None]
        * np.einsum("qsl,qasl->qal", mie_w, t_sun)
        + np.einsum("qsl,qasl->qal", ray_w + mie_w, psi)
    ) * atm.solar  # (Q, A, L)
    return tables.spectrum_to_srgb(spectrum)


def _bilinear(table: np.ndarray, x_row, x_col) -> np.ndarray:
    """Bilinear samples (..., K) of table (R, C, K) at fractions in [0, 1], grid points at the
    ends: what GL's linear filter gives at (x (N - 1) + 0.5) / N texel coordinates."""
    nr, nc = table.shape[:2]
    fr = np.clip(np.asarray(x_row, float), 0.0, 1.0) * (nr - 1)
    fc = np.clip(np.asarray(x_col, float), 0.0, 1.0) * (nc - 1)
    r0 = np.minimum(fr.astype(np.intp), nr - 2)
    c0 = np.minimum(fc.astype(np.intp), nc - 2)
    wr, wc = (fr - r0)[..., None], (fc - c0)[..., None]
    t = table.astype(np.float64)
    top = t[r0, c0] * (1 - wc) + t[r0, c0 + 1] * wc
    bottom = t[r0 + 1, c0] * (1 - wc) + t[r0 + 1, c0 + 1] * wc
    return top * (1 - wr) + bottom * wr
