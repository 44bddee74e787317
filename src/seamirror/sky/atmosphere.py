"""A physically based clear sky: Rayleigh + Mie (aerosol) scattering, ozone absorption, a round
Earth and multiple scattering, spectral (16 bins, 400..700 nm), after Hillaire (2020, "A
Scalable and Production Ready Sky and Atmosphere Rendering Technique", EGSR).

Three precomputed tables, as in that paper:
1. **Transmittance** T(r, mu) to the top of the atmosphere, stored as the three optical-depth
   integrals (air, aerosol, ozone densities along the ray; Bruneton & Neyret 2008's
   parameterisation), so every wavelength comes from one table.
2. **Multiple scattering** Psi_ms(r, mu_s): the second-order light an isotropic point receives,
   summed as a geometric series with the transfer factor f_ms (Hillaire's eq. 5-9), spectral;
   its sphere integral uses 64 Fibonacci directions; the sea below reflects ``ground_albedo``.
3. **Sky view** L(elevation, azimuth from the sun) for one sun elevation, ray-marched from the
   observer (single scattering with the Earth's shadow, plus Psi_ms), converted from spectra to
   linear sRGB, then looked up per map texel. Tables 1-2 are cached in memory and on disk
   (``cache_dir()``); table 3 is built per map (a few tenths of a second).

Aerosol from turbidity T, as Preetham et al. (1999) relate them: Angstrom
beta = 0.04608 T - 0.04586 and alpha = 1.3, i.e. a vertical aerosol optical depth
tau_a(lambda) = beta (lambda / 1 um)^-alpha in a layer of scale height 1.2 km.
Units: spectral radiance W m^-2 sr^-1 nm^-1, luminance cd/m^2; the sun's spectrum is ASTM
G-173's, so its luminous irradiance is the solar luminous constant (133 klx on our bins).
Geometric (unrefracted) directions throughout, like ``sunpos``.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import hashlib
import math
import os
from collections import OrderedDict
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ..cache import ArraySpec, load_arrays, save_arrays
from ..constants import OPTICS
from ..progress import Progress
from . import atmosphere_tables as tables

# bump when the tables' meaning changes: old cache files are then ignored
CACHE_VERSION = 2
# Bounds a cache file's values must keep (see Atmosphere._cache_specs): far above what any
# turbidity gives, far below what overflows the float32 work.
MAX_OPTICAL_DEPTH = 1e7  # the table holds ~6.7e5 where a ray grazes the ground
MAX_PSI_MS = 10.0  # real tables peak under 0.1


@dataclass(frozen=True)
class AtmosphereParams:
    earth_radius_m: float = 6_360_000.0  # Bruneton's and Hillaire's planet
    top_radius_m: float = 6_460_000.0  # 100 km of atmosphere (above it: nothing that scatters)
    # Rayleigh scattering: the vertical optical depth of Bodhaine et al. (1999, eq. 30: sea
    # level, 1013.25 hPa; 0.0973 at 550 nm) spread over an exponential layer of this height
    rayleigh_scale_height_m: float = 8000.0
    mie_scale_height_m: float = 1200.0  # continental aerosol in the boundary layer
    # wavelength exponent of the aerosol optical depth: maritime aerosol (sea salt, a coarse
    # mode) is nearly grey, 0.3-0.7 over the open ocean (Smirnov et al. 2002, J. Atmos. Sci.
    # 59, 501); Preetham's continental 1.3 leaves a horizon so opaque that the sun sets into
    # it (an optical depth of 18 at 550 nm along the grazing path, turbidity 3)
    angstrom_alpha: float = 0.5
    mie_single_scattering_albedo: float = 0.9  # scattering / extinction of the aerosol
    # the aerosol phase function, two terms: a broad Cornette-Shanks lobe ...
    mie_g: float = 0.70
    # ... plus this fraction in a narrow forward Henyey-Greenstein lobe, the diffraction peak of
    # the coarse particles that makes the circumsolar aureole (radiance falling roughly as
    # theta^-2 within a few degrees of the sun, as measured clear skies do)
    mie_peak_weight: float = 0.25
    mie_peak_g: float = 0.996
    ozone_column_du: float = 300.0  # total ozone, Dobson units (mid-latitude mean)
    ozone_peak_m: float = 25_000.0  # ozone density: a tent peaking here ...
    ozone_half_width_m: float = 15_000.0  # ... falling to zero this far above and below
    ground_albedo: float = 0.06  # the sea's diffuse reflectance seen by multiple scattering
    observer_height_m: float = 10.0  # eye above sea level (the sky hardly changes below 100 m)

    def angstrom_beta(self, turbidity: float) -> float:
        return max(0.04608365822050 * turbidity - 0.04586025928522, 0.0)


DEFAULT = AtmosphereParams()
# molecules per m^2 in one Dobson unit
DOBSON_M2 = 2.6867e20


@dataclass(frozen=True)
class TableSizes:
    # transmittance table: mu (Bruneton's distance parameter) x r, and samples along each ray
    trans_mu: int = 256
    trans_r: int = 64
    trans_steps: int = 1024
    # multiple scattering table: mu_s x altitude; sphere directions and steps per direction
    ms_mu: int = 64
    ms_r: int = 32
    ms_dirs: int = 64
    ms_steps: int = 24
    # sky view: elevation (denser toward the horizon) x azimuth from the sun (denser toward it)
    view_el: int = 64
    view_az: int = 64
    view_steps: int = 32


SIZES = TableSizes()
# Psi_ms below this is taken as this (for its logarithm): 1e-12 of its daylight value
MS_FLOOR = 1e-14


@dataclass(frozen=True)
class NightSky:
    # natural night-sky luminance at the zenith (airglow, zodiacal light, unresolved stars):
    # about 21.9 V mag/arcsec^2 at a dark site, ~1.7e-4 cd/m^2 (Garstang 1986, Krisciunas 1997)
    zenith_cd_m2: float = 1.7e-4
    airglow_height_m: float = 100_000.0  # the emitting layer: brighter toward the horizon
    max_horizon_gain: float = 3.0  # van Rhijn's factor, capped (extinction dims the horizon)


NIGHT = NightSky()

# The disc's strips for renderers (bottom to top) and the chords each is averaged over: at the
# horizon the transmittance changes ~50x from the lower limb to the upper one (turbidity 3)
DISC_ROWS = 16
DISC_STRIP_SAMPLES = 8


def _density(h: np.ndarray, p: AtmosphereParams) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Relative densities (air, aerosol, ozone) at altitude h (m): 1 at their peaks."""
    h = np.maximum(h, 0.0)
    air = np.exp(-h / p.rayleigh_scale_height_m)
    aerosol = np.exp(-h / p.mie_scale_height_m)
    ozone = np.maximum(0.0, 1.0 - np.abs(h - p.ozone_peak_m) / p.ozone_half_width_m)
    return air, aerosol, ozone


def distance_to_top(r, mu, p: AtmosphereParams = DEFAULT):
    """Distance along a ray from radius r with cosine mu (to the zenith) to the top sphere."""
    disc = r * r * (mu * mu - 1.0) + p.top_radius_m**2
    return np.maximum(-r * mu + np.sqrt(np.maximum(disc, 0.0)), 0.0)


def distance_to_ground(r, mu, p: AtmosphereParams = DEFAULT):
    """Distance to the Earth's surface, or inf where the ray misses it."""
    disc = r * r * (mu * mu - 1.0) + p.earth_radius_m**2
    d = -r * mu - np.sqrt(np.maximum(disc, 0.0))
    return np.where((disc >= 0.0) & (mu < 0.0) & (d >= 0.0), d, np.inf)


def disc_fraction_above(elevation: np.ndarray, radius: float) -> np.ndarray:
    """Fraction of a disc of angular radius ``radius`` above a horizon, centre at ``elevation``
    (radians; vectorised twin of polar.disc.disc_visible_fraction)."""
    h = np.clip(np.asarray(elevation) / radius, -1.0, 1.0)
    return (np.arccos(-h) + h * np.sqrt(1.0 - h * h)) / np.pi


class Atmosphere:
    """The spectral coefficients of one atmosphere (one turbidity) and its cached tables."""

    def __init__(
        self, turbidity: float, params: AtmosphereParams = DEFAULT, sizes: TableSizes = SIZES
    ):
        self.turbidity = float(turbidity)
        self.p = p = params
        self.sizes = sizes
        lam_um = tables.WAVELENGTHS_NM / 1000.0
        column = p.rayleigh_scale_height_m * (
            1.0 - math.exp(-(p.top_radius_m - p.earth_radius_m) / p.rayleigh_scale_height_m)
        )
        self.rayleigh = rayleigh_optical_depth(lam_um) / column  # sea level, /m (no absorption)
        tau_a = p.angstrom_beta(turbidity) * lam_um**-p.angstrom_alpha
        self.mie_ext = tau_a / p.mie_scale_height_m  # sea-level aerosol extinction, /m
        self.mie_sca = self.mie_ext * p.mie_single_scattering_albedo
        peak = p.ozone_column_du * DOBSON_M2 / p.ozone_half_width_m  # molecules / m^3
        self.ozone = tables.OZONE_CROSS_SECTION * peak  # absorption at the ozone peak, /m
        self.solar = tables.SOLAR_IRRADIANCE  # W m^-2 nm^-1
        self.h_top = math.sqrt(p.top_radius_m**2 - p.earth_radius_m**2)
        self.r_obs = p.earth_radius_m + p.observer_height_m
        # the tables (empty until precompute): optical depths, Psi_ms, and their float32 forms
        self.depth_lut = self.depth32 = np.zeros((0, 0, 3))
        self.ms_lut = self.log_ms = np.zeros((0, 0, tables.BIN_COUNT))
        self._aureole_source: dict[float, np.ndarray] = {}  # per sun elevation (sky_view's)

    # ---- keys and caching -------------------------------------------------------------------
    def key(self) -> str:
        text = repr((CACHE_VERSION, round(self.turbidity, 9), asdict(self.p), asdict(self.sizes)))
        return hashlib.sha1(text.encode()).hexdigest()[:16]

    def precompute(self, use_disk: bool = True) -> Atmosphere:
        """Build (or read from the disk cache) the transmittance and multiple-scattering
        tables."""
        if self.depth_lut.size:
            return self
        folder = cache_dir() if use_disk else None
        path = folder / f"atmosphere-v{CACHE_VERSION}-{self.key()}.npz" if folder else None
        if path is not None:  # untrusted: every check before use (seamirror.cache)
            arrays = load_arrays(path, self._cache_specs())
            if arrays is not None:
                self.depth_lut, self.ms_lut = arrays["depth"], arrays["ms"]
                self._finish()
                return self
        # a few seconds, once per turbidity and machine: say so on a terminal
        with Progress(self.sizes.ms_r + 1, "rows", label="atmosphere tables (once)") as bar:
            self.depth_lut = self._build_depth_lut()
            self.depth32 = self.depth_lut.astype(np.float32)
            bar.advance()
            self.ms_lut = self._build_ms_lut(bar.advance)
        if path is not None:
            save_arrays(path, {"depth": self.depth_lut, "ms": self.ms_lut})
        self._finish()
        return self

    def _cache_specs(self) -> dict[str, ArraySpec]:
        """What a cache file of these tables must hold: shapes, float64, and the values'
        possible range (optical depths and Psi_ms are >= 0; an optical depth past
        MAX_OPTICAL_DEPTH or a Psi_ms past MAX_PSI_MS is no real atmosphere's)."""
        s = self.sizes
        return {
            "depth": ArraySpec((s.trans_r, s.trans_mu, 3), "<f8", 0.0, MAX_OPTICAL_DEPTH),
            "ms": ArraySpec((s.ms_r, s.ms_mu, tables.BIN_COUNT), "<f8", 0.0, MAX_PSI_MS),
        }

    def _finish(self) -> None:
        # float32 copies for the per-map work (the tables' own error is far larger)
        self.depth32 = self.depth_lut.astype(np.float32)
        self.log_ms = np.log(np.maximum(self.ms_lut, MS_FLOOR)).astype(np.float32)

    # ---- optical depth and transmittance -----------------------------------------------------
    def _depth_coords(self, r, mu):
        """Bruneton's (x_mu, x_r) in [0, 1] of rays that do not hit the ground; rays below
        the horizon are clamped to the grazing ray."""
        return self._depth_coords_at(self._radial(r), mu)

    def _radial(self, r) -> tuple:
        """What ``_depth_coords`` computes from r alone: (r clamped, mu_h the horizon's
        cosine, d_min, d_max - d_min (at least 1e-9), x_r). Sample points that every light
        meets (``_ViewPoints``) keep it."""
        p = self.p
        r = np.clip(r, p.earth_radius_m, p.top_radius_m)
        rho = np.sqrt(np.maximum(r * r - p.earth_radius_m**2, 0.0))
        mu_h = -rho / r
        d_min, d_max = p.top_radius_m - r, rho + self.h_top
        return r, mu_h, d_min, np.maximum(d_max - d_min, 1e-9), rho / self.h_top

    def _depth_coords_at(self, radial: tuple, mu):
        r, mu_h, d_min, span, x_r = radial
        d = distance_to_top(r, np.maximum(mu, mu_h), self.p)
        x_mu = (d - d_min) / span
        return np.clip(x_mu, 0.0, 1.0), x_r

    def _build_depth_lut(self) -> np.ndarray:
        p, s = self.p, self.sizes
        x_mu = np.linspace(0.0, 1.0, s.trans_mu)
        x_r = np.linspace(0.0, 1.0, s.trans_r)
        rho = self.h_top * x_r[:, None]
        r = np.sqrt(rho * rho + p.earth_radius_m**2)
        d_min, d_max = p.top_radius_m - r, rho + self.h_top
        d = d_min + x_mu[None, :] * (d_max - d_min)
        mu = np.where(d > 0, (self.h_top**2 - rho * rho - d * d) / np.maximum(2 * r * d, 1e-9), 1.0)
        mu = np.clip(mu, -1.0, 1.0)
        out = np.zeros((s.trans_r, s.trans_mu, 3))
        dt = d / s.trans_steps
        for i in range(s.trans_steps):  # midpoint rule along each ray
            t = (i + 0.5) * dt
            h = np.sqrt(r * r + t * t + 2 * r * mu * t) - p.earth_radius_m
            for c, rho_c in enumerate(_density(h, p)):
                out[..., c] += rho_c * dt
        return out

    def optical_depth(self, r, mu) -> np.ndarray:
        """(..., 3) density integrals (air, aerosol, ozone), metres, from (r, mu) to the top."""
        x_mu, x_r = self._depth_coords(np.asarray(r, float), np.asarray(mu, float))
        return _bilinear(self.depth32, x_r, x_mu)

    def extinction(self, depth: np.ndarray) -> np.ndarray:
        """Spectral optical thickness (..., BIN_COUNT) of density integrals (..., 3): air,
        then aerosol, then ozone summed in that order (in place, the float32 tables' depths
        taken as float64 first, exactly as the products with the float64 coefficients
        promote them, so that no product casts as it broadcasts)."""
        depth = np.asarray(depth).astype(np.float64, copy=False)
        out = depth[..., 0:1] * self.rayleigh
        part = depth[..., 1:2] * self.mie_ext
        out += part
        np.multiply(depth[..., 2:3], self.ozone, out=part)
        out += part
        return out

    def _transmittance(self, depth: np.ndarray) -> np.ndarray:
        """exp(-extinction(depth)), in place."""
        t = self.extinction(depth)
        np.negative(t, out=t)
        return np.exp(t, out=t)

    def _dip(self, r) -> np.ndarray:
        """The dip of the horizon seen from radius r (radians)."""
        return np.arccos(
            np.clip(self.p.earth_radius_m / np.maximum(r, self.p.earth_radius_m), -1.0, 1.0)
        )

    def sun_transmittance(self, r, mu_s) -> np.ndarray:
        """Spectral transmittance (..., BIN_COUNT) toward the sun from (r, mu_s), times the
        fraction of the disc above that point's horizon (the Earth's shadow, no refraction)."""
        r, mu_s = np.asarray(r, float), np.asarray(mu_s, float)
        return self._sun_transmittance_at(mu_s, self._radial(r), self._dip(r))

    def _sun_transmittance_at(self, mu_s, radial: tuple, dip: np.ndarray, rows=None):
        """``sun_transmittance`` from what depends on r alone: ``_radial(r)``, ``_dip(r)`` and
        (if given) the depth table's ``_bilinear_rows`` at x_r."""
        x_mu, x_r = self._depth_coords_at(radial, mu_s)
        if rows is None:
            rows = _bilinear_rows(self.depth32, x_r)
        t = self._transmittance(_bilinear_at(self.depth32, rows, x_mu))
        elev = np.arcsin(np.clip(mu_s, -1.0, 1.0)) + dip
        return t * disc_fraction_above(elev, SUN_RADIUS)[..., None]

    # ---- multiple scattering ----------------------------------------------------------------
    def _ms_coords(self, r, mu_s):
        p = self.p
        x_r = (np.clip(r, p.earth_radius_m, p.top_radius_m) - p.earth_radius_m) / (
            p.top_radius_m - p.earth_radius_m
        )
        return 0.5 * (np.clip(mu_s, -1.0, 1.0) + 1.0), x_r

    def _build_ms_lut(self, on_row=None) -> np.ndarray:
        p, s = self.p, self.sizes
        dirs = fibonacci_sphere(s.ms_dirs)  # (D, 3)
        mu_s = np.linspace(-1.0, 1.0, s.ms_mu)
        alt = np.linspace(0.0, p.top_radius_m - p.earth_radius_m, s.ms_r)
        alt[0] = 1.0  # just above the ground
        out = np.zeros((s.ms_r, s.ms_mu, tables.BIN_COUNT))
        for ir, h0 in enumerate(alt):
            r0 = p.earth_radius_m + h0
            mu = dirs[:, 2]
            t_max = np.minimum(distance_to_ground(r0, mu, p), distance_to_top(r0, mu, p))
            hits = np.isfinite(distance_to_ground(r0, mu, p))
            dt = t_max / s.ms_steps  # (D,)
            t = (np.arange(s.ms_steps) + 0.5)[None, :] * dt[:, None]  # (D, S)
            # sample positions with the observer at (0, 0, r0): sun in the x-z plane
            px, py, pz = t * dirs[:, 0:1], t * dirs[:, 1:2], r0 + t * dirs[:, 2:3]
            rs = np.sqrt(px * px + py * py + pz * pz)
            air, aer, oz = _density(rs - p.earth_radius_m, p)
            dens = np.stack([air, aer, oz], axis=-1) * dt[:, None, None]
            # optical depth from the observer to each midpoint (cumulative minus half a step)
            depth = np.cumsum(dens, axis=1) - 0.5 * dens
            t_view = np.exp(-self.extinction(depth))  # (D, S, L)
            sca = air[..., None] * self.rayleigh + aer[..., None] * self.mie_sca  # (D, S, L)
            # ground point of the rays that hit the sea
            tg = np.where(hits, t_max, 0.0)
            gx, gy, gz = tg * dirs[:, 0], tg * dirs[:, 1], r0 + tg * dirs[:, 2]
            gr = np.sqrt(gx * gx + gy * gy + gz * gz)
            dens_all = dens.sum(axis=1)
            t_ground = np.exp(-self.extinction(dens_all))  # (D, L)
            f_ms = (sca * t_view * dt[:, None, None]).sum(axis=1).mean(axis=0)  # (L,)
            for im, m in enumerate(mu_s):
                sun = np.array([math.sqrt(max(0.0, 1 - m * m)), 0.0, m])
                mu_at = (px * sun[0] + pz * sun[2]) / rs
                t_sun = self.sun_transmittance(rs, mu_at)  # (D, S, L)
                scattered = (sca * t_view * t_sun * dt[:, None, None]).sum(axis=1) / (4 * np.pi)
                mu_g = (gx * sun[0] + gz * sun[2]) / gr
                ground = (
                    t_ground
                    * self.sun_transmittance(gr, mu_g)
                    * (np.maximum(mu_g, 0.0) * p.ground_albedo / np.pi)[:, None]
                )
                ground = np.where(hits[:, None], ground, 0.0)
                l2 = (scattered + ground).mean(axis=0)  # (L,)
                out[ir, im] = l2 / (1.0 - f_ms)
            if on_row is not None:
                on_row()
        return out

    def multiple_scattering(self, r, mu_s) -> np.ndarray:
        """Psi_ms (..., BIN_COUNT): multiply by the scattering coefficient and the sun's
        irradiance to get the radiance scattered two or more times toward any direction."""
        x_mu, x_r = self._ms_coords(np.asarray(r, float), np.asarray(mu_s, float))
        # in log space: in twilight Psi falls by decades between neighbouring mu_s rows, where
        # a linear blend would let the brighter row dominate
        return np.exp(_bilinear(self.log_ms, x_r, x_mu))

    def _multiple_scattering_at(self, mu_s, rows) -> np.ndarray:
        """``multiple_scattering`` from the Psi table's ``_bilinear_rows`` at the points' r."""
        return np.exp(_bilinear_at(self.log_ms, rows, 0.5 * (np.clip(mu_s, -1.0, 1.0) + 1.0)))

    # ---- the sky seen from the observer -----------------------------------------------------
    def sky_view(self, sun_elevation_deg: float) -> np.ndarray:
        """Sky radiance as linear sRGB cd/m^2 (view_el, view_az, 3) lit by the sun (its top-of-
        atmosphere spectrum) at this elevation: row i at elevation 90 deg * (i / (N-1))^2,
        column j at azimuth 180 deg * (j / (N-1))^2 from the sun's. Scale it for another light
        of the sun's colour (the moon). Night-sky glow not included."""
        self.precompute()
        p, s = self.p, self.sizes
        geo = self._view_geometry()
        es = math.radians(sun_elevation_deg)
        sun = np.array([math.cos(es), 0.0, math.sin(es)])
        cos_gamma = geo.dx * sun[0] + geo.dz * sun[2]  # scattering angle cosine
        rs = geo.rs
        mu_s = (geo.px * sun[0] + geo.pz * sun[2]) / rs
        cg = cos_gamma[..., None, None]
        # the aerosol's forward peak is held flat inside AUREOLE_CONE: the table's rows are too
        # far apart there (0.9 deg at 10 deg up); aureole_view's source adds the rest per texel
        mie_phase = aerosol_phase(cg, p, cone=AUREOLE_CONE)
        ray_phase = rayleigh_phase(cg)
        # the aerosol's single scattering without its phase (cd/m^2 per sr^-1 of phase), in
        # the columns the aureole reads (within AUREOLE_CONE of the sun, and a margin)
        nc = min(int(math.ceil((s.view_az - 1) * math.sqrt(AUREOLE_CONE / math.pi))) + 2, s.view_az)
        spectrum = np.zeros((*rs.shape[:2], self.solar.shape[-1]))
        source = np.zeros(spectrum.shape)
        # the spectral work (elevation x azimuth x step x wavelength) a few elevation rows at a
        # time, so that each step's arrays stay in the cache: every value is computed by the
        # same operations as on the whole table (the sums run along the steps either way)
        # (what depends on the points' r alone comes from their _ViewPoints, any turbidity's)
        pts = geo.points
        for r, (tv, ray_sca, mie_sca), radial, dip, depth_rows, ms_rows in zip(
            geo.rows, geo.passes, pts.radial, pts.dip, pts.depth_rows, pts.ms_rows, strict=True
        ):
            mu_r = mu_s[r]
            t_sun = self._sun_transmittance_at(mu_r, radial, dip, depth_rows)
            # (single + multi) * tv, in place: single = (ray_sca * phase_R + mie_sca *
            # phase_M) * t_sun, multi = (ray_sca + mie_sca) * Psi_ms, tv = t_view * dt
            lit = ray_sca * ray_phase[r]
            lit += mie_sca * mie_phase[r]
            lit *= t_sun
            multi = ray_sca + mie_sca
            multi *= self._multiple_scattering_at(mu_r, ms_rows)
            lit += multi
            lit *= tv
            spectrum[r] = lit.sum(axis=-2) * self.solar
            source[r, :nc] = (mie_sca[:, :nc] * t_sun[:, :nc] * tv[:, :nc]).sum(
                axis=-2
            ) * self.solar
        if len(self._aureole_source) >= AUREOLE_SOURCES_KEPT:  # a dataset's many suns
            self._aureole_source.pop(next(iter(self._aureole_source)))
        self._aureole_source[round(float(sun_elevation_deg), 6)] = tables.spectrum_to_srgb(source)
        return tables.spectrum_to_srgb(spectrum)

    def _view_geometry(self) -> _ViewGeometry:
        """What sky_view needs that no light changes: the rays, their sample points, the air
        and aerosol there and the transmittance back to the eye (times each step), for this
        atmosphere's observer and table size. Kept for the last few atmospheres
        (``_VIEW_GEOMETRY``): a sample's sun and moon tables, seen from the same height, share
        it."""
        key = (self.turbidity, self.r_obs, self.p, self.sizes)
        geo = _VIEW_GEOMETRY.get(key)
        if geo is not None:
            _VIEW_GEOMETRY.move_to_end(key)
            return geo
        pts = self._view_points()
        passes = []
        for r in pts.rows:
            tv = self._transmittance(pts.depth[r])  # (e, A, S, L): t_view ...
            tv *= pts.dt[r][..., None]  # ... times the step
            passes.append(
                (tv, pts.air[r][..., None] * self.rayleigh, pts.aer[r][..., None] * self.mie_sca)
            )
        geo = _ViewGeometry(pts.dx, pts.dz, pts.px, pts.pz, pts.rs, pts.rows, passes, pts)
        _VIEW_GEOMETRY[key] = geo
        _trim(_VIEW_GEOMETRY, VIEW_GEOMETRIES_KEPT, VIEW_GEOMETRY_BYTES)
        return geo

    def _view_points(self) -> _ViewPoints:
        """What sky_view needs that neither a light nor the turbidity changes: the rays'
        sample points, the air, aerosol and ozone integrals from the eye to each, and per pass
        what the sun's transmittance and Psi_ms take from the points' r alone. Kept per
        observer height and table size (``_VIEW_POINTS``): a dataset's eyes sit on the few
        heights of the eye-sky grid, every turbidity's."""
        key = (self.r_obs, self.p, self.sizes)
        pts = _VIEW_POINTS.get(key)
        if pts is not None:
            _VIEW_POINTS.move_to_end(key)
            return pts
        p, s = self.p, self.sizes
        el = 0.5 * np.pi * np.linspace(0.0, 1.0, s.view_el) ** 2
        az = np.pi * np.linspace(0.0, 1.0, s.view_az) ** 2
        ce, se = np.cos(el)[:, None], np.sin(el)[:, None]
        dx, dy = ce * np.cos(az)[None, :], ce * np.sin(az)[None, :]
        dz = np.broadcast_to(se, dx.shape)
        r0 = self.r_obs
        t_max = distance_to_top(r0, dz, p)
        edge = (np.arange(s.view_steps + 1) / s.view_steps) ** 2  # denser near the eye
        seg = t_max[..., None] * edge  # (E, A, S+1)
        dt = np.diff(seg, axis=-1)
        t = 0.5 * (seg[..., 1:] + seg[..., :-1])
        px, py, pz = t * dx[..., None], t * dy[..., None], r0 + t * dz[..., None]
        rs = np.sqrt(px * px + py * py + pz * pz)
        air, aer, oz = _density(rs - p.earth_radius_m, p)
        dens = np.stack([air, aer, oz], axis=-1) * dt[..., None]
        depth = np.cumsum(dens, axis=-2) - 0.5 * dens
        step = VIEW_ROWS_PER_PASS
        rows = [slice(e0, e0 + step) for e0 in range(0, s.view_el, step)]
        radial = [self._radial(rs[r]) for r in rows]
        ms_r = [self._ms_coords(rs[r], 0.0)[1] for r in rows]
        pts = _ViewPoints(
            dx=dx,
            dz=dz,
            px=px,
            pz=pz,
            rs=rs,
            dt=dt,
            air=air,
            aer=aer,
            depth=depth,
            rows=rows,
            radial=radial,
            dip=[self._dip(rs[r]) for r in rows],
            depth_rows=[_bilinear_rows(self.depth32, rad[-1]) for rad in radial],
            ms_rows=[_bilinear_rows(self.log_ms, x) for x in ms_r],
        )
        _VIEW_POINTS[key] = pts
        _trim(_VIEW_POINTS, VIEW_POINTS_KEPT, VIEW_POINTS_BYTES)
        return pts

    def aureole_source(self, sun_elevation_deg: float) -> np.ndarray:
        """The aerosol's single scattering without its phase function, linear sRGB cd/m^2 per
        sr^-1 (view_el, view_az, 3), on sky_view's grid: times aerosol_peak_excess(angle from
        the sun) it is the aureole the sky-view table leaves out (smooth: no phase in it)."""
        key = round(float(sun_elevation_deg), 6)
        if key not in self._aureole_source:
            self.sky_view(sun_elevation_deg)
        return self._aureole_source[key]

    def night_glow(self) -> np.ndarray:
        """Natural night-sky radiance, linear sRGB cd/m^2 (view_el, 3): a flat (sun-coloured)
        glow of NIGHT.zenith_cd_m2 at the zenith, brighter toward the horizon by van Rhijn's
        factor for an emitting layer (capped), dimmed by the air below it."""
        self.precompute()
        s, p = self.sizes, self.p
        el = 0.5 * np.pi * np.linspace(0.0, 1.0, s.view_el) ** 2
        ratio = p.earth_radius_m / (p.earth_radius_m + NIGHT.airglow_height_m)
        gain = np.minimum(1.0 / np.sqrt(1.0 - (ratio * np.cos(el)) ** 2), NIGHT.max_horizon_gain)
        t = np.exp(-self.extinction(self.optical_depth(self.r_obs, np.sin(el))))
        t_zen = np.exp(-self.extinction(self.optical_depth(self.r_obs, 1.0)))
        colour = tables.spectrum_to_srgb(self.solar * t / t_zen)  # (E, 3)
        lum = tables.spectrum_luminance(self.solar)
        return NIGHT.zenith_cd_m2 * gain[:, None] * colour / lum

    def direct_transmittance(self, elevation_deg) -> np.ndarray:
        """Spectral transmittance (..., BIN_COUNT) from the observer to space along geometric
        elevations (degrees): the Rayleigh, aerosol and ozone optical depths of the straight
        path through the spherical atmosphere (at 0 deg the grazing path, ~35 air masses)."""
        self.precompute()
        mu = np.sin(np.radians(np.asarray(elevation_deg, float)))
        return np.exp(-self.extinction(self.optical_depth(np.full(mu.shape, self.r_obs), mu)))

    def sun_disc_rows(
        self, elevation_deg: float, rows: int = DISC_ROWS
    ) -> tuple[np.ndarray, np.ndarray]:
        """The sun's disc near the horizon, where the transmittance changes across it: linear
        sRGB radiance (rows, 3), cd/m^2, of horizontal strips of equal height from the lower
        limb up (each strip's mean over its part above the sea horizon, 0 for a strip wholly
        below), and the mean radiance (3,) of the visible part (its light: times the disc's
        solid angle and disc_fraction_above). Each strip is DISC_STRIP_SAMPLES chords."""
        m = DISC_STRIP_SAMPLES
        y = -1.0 + (np.arange(rows * m) + 0.5) * (2.0 / (rows * m))  # chord heights, radii
        el = elevation_deg + math.degrees(SUN_RADIUS) * y
        w = np.sqrt(1.0 - y * y) * (el > 0.0)  # chord lengths above the sea horizon
        spec = self.solar * self.direct_transmittance(el)  # (rows * m, bins)
        strip_w = w.reshape(rows, m).sum(axis=1)
        strip = (spec * w[:, None]).reshape(rows, m, -1).sum(axis=1)
        strip = strip / np.maximum(strip_w, 1e-300)[:, None]
        total = float(strip_w.sum())
        mean = (spec * w[:, None]).sum(axis=0) / total if total > 0 else spec[0] * 0.0
        omega = sun_solid_angle()
        return tables.spectrum_to_srgb(strip) / omega, tables.spectrum_to_srgb(mean) / omega

    def sun_disc_radiance(self, elevation_deg: float) -> np.ndarray:
        """Linear sRGB mean radiance (3,), cd/m^2, of the part of the sun's disc above the sea
        horizon seen from the observer: the top-of-atmosphere spectrum over the disc's solid
        angle, times the transmittance of each chord's grazing path (sun_disc_rows)."""
        return self.sun_disc_rows(elevation_deg)[1]

    def transmittance_rgb(self, elevation_deg: float) -> np.ndarray:
        """Transmittance of a white source at that elevation, in linear sRGB terms (3,)."""
        self.precompute()
        mu = math.sin(math.radians(elevation_deg))
        t = np.exp(-self.extinction(self.optical_depth(self.r_obs, mu)))
        return tables.spectrum_to_srgb(self.solar * t) / tables.spectrum_to_srgb(self.solar)


@dataclass(frozen=True)
class _ViewGeometry:
    """Atmosphere._view_geometry's arrays: ray directions (x, z) per table cell, the sample
    points' x, z and radius, and per pass of VIEW_ROWS_PER_PASS rows (its slice) the
    transmittance to the eye times the step, and the Rayleigh and aerosol scattering."""

    dx: np.ndarray
    dz: np.ndarray
    px: np.ndarray
    pz: np.ndarray
    rs: np.ndarray
    rows: list
    passes: list
    points: _ViewPoints

    @property
    def nbytes(self) -> int:  # the passes' (the points are _VIEW_POINTS')
        return sum(a.nbytes for p in self.passes for a in p)


@dataclass(frozen=True)
class _ViewPoints:
    """Atmosphere._view_points' arrays: ray directions (x, z) per table cell, the sample
    points' x, z and radius, each step's length, the relative air and aerosol densities and
    the density integrals (air, aerosol, ozone) from the eye; per pass of VIEW_ROWS_PER_PASS
    rows (``rows``), its points' ``Atmosphere._radial``, horizon dip, and the transmittance
    and Psi_ms tables' ``_bilinear_rows`` at their r."""

    dx: np.ndarray
    dz: np.ndarray
    px: np.ndarray
    pz: np.ndarray
    rs: np.ndarray
    dt: np.ndarray
    air: np.ndarray
    aer: np.ndarray
    depth: np.ndarray
    rows: list
    radial: list
    dip: list
    depth_rows: list
    ms_rows: list

    @property
    def nbytes(self) -> int:
        arrays = [self.dx, self.dz, self.px, self.pz, self.rs, self.dt, self.air, self.aer]
        arrays += [self.depth, *self.dip]
        groups = (self.radial, self.depth_rows, self.ms_rows)
        arrays += [a for group in groups for t in group for a in t]
        return sum(a.nbytes for a in arrays)


def _trim(kept: OrderedDict, most: int, most_bytes: int) -> None:
    """Drop the oldest entries past ``most`` or ``most_bytes`` (the newest always stays)."""
    while len(kept) > 1 and (len(kept) > most or sum(v.nbytes for v in kept.values()) > most_bytes):
        kept.popitem(last=False)


# sky_view geometries kept: the sea level's and the two grid heights' of a sample's eye sky,
# so each sample's moon table reuses its sun table's (13 MB each at 32 rows, 50 MB at 64, the
# points apart),
# within VIEW_GEOMETRY_BYTES (the newest is always kept)
VIEW_GEOMETRIES_KEPT = 3
VIEW_GEOMETRY_BYTES = 64 * 2**20
_VIEW_GEOMETRY: OrderedDict = OrderedDict()
# sky_view sample points kept, per observer height and table size (any turbidity): the sea
# level's and every eye-sky grid height a dataset's cameras meet (deck to drone: 16 heights,
# 5 MB each at 32 rows, 20 MB at 64), within VIEW_POINTS_BYTES
VIEW_POINTS_KEPT = 24
VIEW_POINTS_BYTES = 96 * 2**20
_VIEW_POINTS: OrderedDict = OrderedDict()


# ---- helpers ----------------------------------------------------------------------------------
SUN_RADIUS = math.radians(0.5 * OPTICS.sun_diameter_deg)


def sun_solid_angle(radius: float = SUN_RADIUS) -> float:
    return 2.0 * math.pi * (1.0 - math.cos(radius))


def rayleigh_optical_depth(lam_um):
    """Vertical Rayleigh optical depth of the standard atmosphere at sea level (Bodhaine, Wood,
    Dutton & Slusser 1999, eq. 30), wavelength in micrometres."""
    x2 = np.asarray(lam_um, float) ** 2
    return (
        0.0021520
        * (1.0455996 - 341.29061 / x2 - 0.90230850 * x2)
        / (1.0 + 0.0027059889 / x2 - 85.968563 * x2)
    )


def rayleigh_phase(cos_gamma):
    return 3.0 / (16.0 * np.pi) * (1.0 + cos_gamma * cos_gamma)


def cornette_shanks(cos_gamma, g: float):
    """Cornette & Shanks (1992) phase function (normalised over the sphere)."""
    k = 3.0 / (8.0 * np.pi) * (1.0 - g * g) / (2.0 + g * g)
    return k * (1.0 + cos_gamma * cos_gamma) / (1.0 + g * g - 2.0 * g * cos_gamma) ** 1.5


# Inside this angle from the sun the sky-view table holds the aerosol's forward lobe flat at
# its value here; the aureole (polar map texels, renderers) adds the excess exactly.
AUREOLE_CONE = math.radians(15.0)
VIEW_ROWS_PER_PASS = 2  # sky_view's elevation rows per pass of its spectral work
AUREOLE_SOURCES_KEPT = 16  # aureole sources an Atmosphere keeps (one per sun elevation)


def henyey_greenstein(cos_gamma, g: float):
    """Henyey & Greenstein (1941) phase function (normalised over the sphere)."""
    return (1.0 - g * g) / (4.0 * np.pi * (1.0 + g * g - 2.0 * g * cos_gamma) ** 1.5)


def aerosol_phase(cos_gamma, p: AtmosphereParams = DEFAULT, cone: float = 0.0):
    """The aerosol's two-term phase function (sr^-1, normalised): (1 - w) Cornette-Shanks(g)
    + w Henyey-Greenstein(g_peak); with ``cone`` (radians) the peak is held at its value at
    that angle for scattering angles inside it (see AUREOLE_CONE)."""
    c = np.asarray(cos_gamma, float)
    w = p.mie_peak_weight
    peak = henyey_greenstein(np.minimum(c, math.cos(cone)), p.mie_peak_g)
    return (1.0 - w) * cornette_shanks(c, p.mie_g) + w * peak


def aerosol_peak_excess(cos_gamma, p: AtmosphereParams = DEFAULT, cone: float = AUREOLE_CONE):
    """What aerosol_phase(cone=cone) leaves out: w (HG(gamma) - HG(cone)) inside the cone, 0
    outside (continuous at its edge)."""
    c = np.maximum(np.asarray(cos_gamma, float), math.cos(cone))
    g = p.mie_peak_g
    return p.mie_peak_weight * (henyey_greenstein(c, g) - henyey_greenstein(math.cos(cone), g))


def fibonacci_sphere(n: int) -> np.ndarray:
    """n nearly uniform unit vectors (the golden-angle spiral), each standing for 4 pi / n sr."""
    i = np.arange(n) + 0.5
    z = 1.0 - 2.0 * i / n
    phi = np.pi * (3.0 - math.sqrt(5.0)) * i
    rr = np.sqrt(1.0 - z * z)
    return np.stack([rr * np.cos(phi), rr * np.sin(phi), z], axis=-1)


def _bilinear(table: np.ndarray, x_row, x_col) -> np.ndarray:
    """Bilinear samples of table (R, C, K) at fractional coordinates in [0, 1] (grid points at
    the ends), returned as (..., K)."""
    return _bilinear_at(table, _bilinear_rows(table, x_row), x_col)


def _bilinear_rows(table: np.ndarray, x_row) -> tuple:
    """What ``_bilinear`` computes from the row coordinate alone: (r0 * C, wr, 1 - wr), wr in
    the table's dtype (points met by many lights keep it: ``_ViewPoints``)."""
    nr, nc = table.shape[:2]
    fr = np.clip(np.asarray(x_row, float), 0.0, 1.0) * (nr - 1)
    r0 = np.minimum(fr.astype(np.intp), nr - 2)
    wr = (fr - r0)[..., None].astype(table.dtype)
    return r0 * nc, wr, 1 - wr


def _bilinear_at(table: np.ndarray, rows: tuple, x_col) -> np.ndarray:
    nr, nc = table.shape[:2]
    row0, wr, wr1 = rows
    fc = np.clip(np.asarray(x_col, float), 0.0, 1.0) * (nc - 1)
    c0 = np.minimum(fc.astype(np.intp), nc - 2)
    wc = (fc - c0)[..., None].astype(table.dtype)
    wc1 = 1 - wc
    # the four neighbours by one flat index each (``take`` gathers rows several times faster
    # than indexing with a pair of arrays; the same values)
    flat = table.reshape(nr * nc, *table.shape[2:])
    i = row0 + c0
    top = flat.take(i, axis=0)
    top *= wc1
    part = flat.take(i + 1, axis=0)
    part *= wc
    top += part
    bottom = flat.take(i + nc, axis=0)
    bottom *= wc1
    np.take(flat, i + (nc + 1), axis=0, out=part)
    part *= wc
    bottom += part
    top *= wr1
    bottom *= wr
    top += bottom
    return top


def cache_dir() -> Path | None:
    """Where precomputed tables live: $SEAMIRROR_CACHE_DIR, else the user's cache folder
    ($XDG_CACHE_HOME or ~/.cache) / seamirror; None without a home (then memory only)."""
    env = os.environ.get("SEAMIRROR_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME")
    if not base:
        try:
            base = str(Path.home() / ".cache")
        except (RuntimeError, KeyError):
            return None
    return Path(base) / "seamirror"


@functools.lru_cache(maxsize=8)
def atmosphere(turbidity: float) -> Atmosphere:
    """The atmosphere of this turbidity with its tables built or read from the cache."""
    return Atmosphere(turbidity).precompute()


def observed_from(atm: Atmosphere, height_m: float) -> Atmosphere:
    """``atm`` seen from an observer ``height_m`` above the sea: its transmittance and
    multiple-scattering tables (which hold every altitude) shared, not rebuilt; what is seen
    from the observer (sky view, direct transmittance, the disc, the night glow) from there."""
    h = float(height_m)
    if not (0.0 <= h < atm.p.top_radius_m - atm.p.earth_radius_m):
        raise ValueError(f"observer height must lie inside the atmosphere, not {h!r} m")
    atm.precompute()
    other = copy.copy(atm)
    other.p = dataclasses.replace(atm.p, observer_height_m=h)
    other.r_obs = other.p.earth_radius_m + h
    other._aureole_source = {}  # per observer: sky_view fills it
    return other


@functools.lru_cache(maxsize=8)
def atmosphere_at(turbidity: float, height_m: float) -> Atmosphere:
    """The atmosphere of this turbidity seen from ``height_m`` above the sea (see
    :func:`observed_from`; ``atmosphere(t)`` is the one seen from the default 10 m)."""
    return observed_from(atmosphere(turbidity), height_m)
