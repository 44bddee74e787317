"""The physically based sky against measured and published truth: horizontal illuminance from
noon to nautical twilight (AMS Glossary), the CIE standard clear sky's shape, twilight colours,
the sun's dimming, and the tables' closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seamirror.polar import mapping
from seamirror.polar.below import sample_bilinear
from seamirror.polar.disc import disc_visible_fraction
from seamirror.sky import atmosphere as atm
from seamirror.sky.atmosphere_map import atmosphere_map

LUMA = np.array([0.2126, 0.7152, 0.0722])
CD_PER_UNIT = 20_000.0  # map 1.0 = 20 kcd/m^2
N = 256


@pytest.fixture(scope="module")
def maps():
    return {el: atmosphere_map(0.0, el, 3.0, size=N) for el in (60, 30, 15, 0, -4, -6, -12)}


@pytest.fixture(scope="module")
def clearer():  # turbidity 2.5: CIE type 12 is the clear sky of low turbidity
    return {el: atmosphere_map(0.0, el, 2.5, size=N) for el in (60, 30, 15)}


def horizontal_illuminance(env) -> float:
    """Global horizontal illuminance (lux) of a map: the sky's L cos(theta) over the upper
    hemisphere plus the analytic disc's direct light (radiance x solid angle x sin(el))."""
    n = env.size
    d = mapping.texel_directions(n, env.k)
    w = mapping.texel_solid_angle(n, env.k)
    lum = env.radiance @ LUMA * CD_PER_UNIT
    up = d[..., 2] > 0
    sky = float((lum * d[..., 2] * w)[up].sum())
    s = env.sun_direction
    r = env.disc_radius
    el = math.asin(s[2])
    disc = 2 * math.pi * (1 - math.cos(r)) * disc_visible_fraction(el, r)
    direct = float(env.sun_radiance @ LUMA) * CD_PER_UNIT * disc * max(s[2], 0.0)
    return sky + direct


# (sun elevation, low, high): AMS Glossary of Meteorology clear-sky figures, with the
# tolerances of the issue (x1.5 at 30 and 0 degrees, x2 at -6, x4 at -12)
ILLUMINANCE = [
    (30, 60_000 / 1.5, 60_000 * 1.5),
    (0, 410 / 1.5, 585 * 1.5),
    (-6, 2.0 / 2, 3.5 * 2),
    (-12, 0.008 / 4, 0.008 * 4),
]


@pytest.mark.slow
@pytest.mark.parametrize("el,low,high", ILLUMINANCE)
def test_horizontal_illuminance_from_noon_to_nautical_twilight(maps, el, low, high):
    e = horizontal_illuminance(maps[el])
    assert low < e < high, f"{e:.4g} lx at sun {el} deg"


def cie_clear_sky(zenith, chi, zenith_sun, a=-1.0, b=-0.32, c=10.0, d=-3.0, e=0.45):
    """ISO 15469 / CIE S 011 general sky, type 12 (clear, low turbidity), L / L_zenith."""

    def grad(z):
        return 1 + a * np.exp(b / np.maximum(np.cos(z), 1e-6))

    def ind(x):
        return 1 + c * (np.exp(d * x) - np.exp(d * np.pi / 2)) + e * np.cos(x) ** 2

    return ind(chi) * grad(zenith) / (ind(zenith_sun) * grad(0.0))


@pytest.mark.slow
@pytest.mark.parametrize("turbidity", [2.5, 3.0])
@pytest.mark.parametrize("el", [15, 30, 60])
def test_daylight_shape_follows_the_cie_clear_sky(maps, clearer, el, turbidity):
    env = (maps if turbidity == 3.0 else clearer)[el]
    az, alt = np.meshgrid(np.arange(0, 360, 10.0), np.arange(5, 90, 5.0))
    dirs = mapping.direction(az, alt)
    lum = sample_bilinear(env.radiance, mapping.polar_uv(dirs)) @ LUMA
    zenith = sample_bilinear(env.radiance, mapping.polar_uv(np.array([0.0, 0.0, 1.0]))) @ LUMA
    sun = mapping.direction(0.0, el)
    chi = np.arccos(np.clip(dirs @ sun, -1, 1))
    cie = cie_clear_sky(np.radians(90 - alt), chi, math.radians(90 - el))
    off_sun = chi > math.radians(3)  # the disc is analytic, not in the texels
    err = np.abs(np.log(lum / zenith / cie))[off_sun]
    assert np.median(err) < 0.2


def test_twilight_zenith_blue_and_sunward_horizon_warm(maps):
    env = maps[-4]

    def rgb(az, el):
        return sample_bilinear(env.radiance, mapping.polar_uv(mapping.direction(az, el)))

    zen = rgb(0.0, 90.0)
    assert zen[2] > 1.3 * zen[0]
    # "the horizon under the sun": the glow a few degrees up (the lowest degree is the haze of
    # the air next to the sea, lit by the blue sky, not by the sun)
    glow = np.mean([rgb(0.0, e) for e in (2.0, 3.0, 4.0, 5.0, 6.0)], axis=0)
    assert glow[0] > glow[2]
    anti = np.mean([rgb(180.0, e) for e in (2.0, 3.0, 4.0, 5.0, 6.0)], axis=0)
    assert glow[0] > 2 * anti[0]  # brighter toward the sun


def test_sun_disc_reddens_and_sets():
    a = atm.atmosphere(3.0)
    high, low = a.sun_disc_radiance(60.0), a.sun_disc_radiance(2.0)
    assert high[1] / high[0] > 0.75 and high[2] / high[0] > 0.5  # near white overhead
    assert low[0] > 3 * low[1] > 3 * max(low[2], 0.0)  # orange-red at 2 degrees
    lum = [float(a.sun_disc_radiance(e) @ LUMA) for e in (90, 30, 10, 2, 0)]
    assert all(x > y for x, y in zip(lum, lum[1:], strict=False))
    # overhead, the transmitted luminance is the solar constant's 133 klx over the disc times
    # exp(-tau) with tau ~ 0.1 (Rayleigh) + 0.2 (aerosol, T = 3) + 0.03 (ozone) at 550 nm
    l0 = 133_000 / atm.sun_solid_angle()
    assert 0.6 < lum[0] / l0 < 0.8
    env = atmosphere_map(0.0, -1.0, 3.0, size=64)  # set: nothing of the disc is above the sea
    assert disc_visible_fraction(math.asin(env.sun_direction[2]), env.disc_radius) == 0.0


def test_vertical_optical_depths_match_closed_forms():
    a = atm.atmosphere(3.0)
    p = a.p
    depth = a.optical_depth(p.earth_radius_m, 1.0)
    top = p.top_radius_m - p.earth_radius_m
    # exponential layers truncated at the top, and the ozone tent's area
    assert depth[0] == pytest.approx(
        p.rayleigh_scale_height_m * (1 - math.exp(-top / p.rayleigh_scale_height_m)), rel=2e-3
    )
    # the aerosol column: Bruneton & Neyret (2008)'s boundary-layer scale height, 1.2 km
    assert depth[1] == pytest.approx(1200.0, rel=2e-3)
    assert depth[2] == pytest.approx(p.ozone_half_width_m, rel=2e-3)
    i550 = int(np.argmin(np.abs(atm.tables.WAVELENGTHS_NM - 560)))
    lam = atm.tables.WAVELENGTHS_NM[i550] / 1000
    tau_aerosol = depth[1] * a.mie_ext[i550]
    beta = 0.04608365822050 * 3.0 - 0.04586025928522  # Preetham's Angstrom beta at T = 3
    assert a.p.angstrom_alpha == 0.5  # maritime aerosol (Smirnov et al. 2002: 0.3-0.7)
    assert tau_aerosol == pytest.approx(beta * lam**-0.5, rel=3e-3)
    # Rayleigh optical depth across the spectrum against Hansen & Travis (1974, eq. 2.29),
    # an independent fit (the model uses Bodhaine et al. 1999's)
    for i, lam_nm in enumerate(atm.tables.WAVELENGTHS_NM):
        x = lam_nm / 1000
        tau = 0.008569 * x**-4 * (1 + 0.0113 * x**-2 + 0.00013 * x**-4)
        assert depth[0] * a.rayleigh[i] == pytest.approx(tau, rel=0.03), lam_nm
    # 300 Dobson units of ozone absorb tau ~ 0.03 at 560 nm (Chappuis band)
    assert 0.02 < depth[2] * a.ozone[i550] < 0.04


def test_the_earth_shadows_the_sun_below_the_horizon():
    a = atm.atmosphere(3.0)
    r = a.p.earth_radius_m + 10.0
    t = a.sun_transmittance(np.array([r, r, r + 20_000.0]), np.array([0.1, -0.05, -0.05]))
    assert t[0].min() > 0.0 and t[1].max() == 0.0  # below the horizon at sea level: dark
    assert t[2].max() > 0.05  # 20 km up, that sun is still above the local horizon


def test_tables_are_cached_on_disk_and_rebuilt_when_damaged(tmp_path, monkeypatch):
    monkeypatch.setenv("SEAMIRROR_CACHE_DIR", str(tmp_path))
    sizes = atm.TableSizes(
        trans_mu=16, trans_r=8, trans_steps=32, ms_mu=8, ms_r=4, ms_dirs=16, ms_steps=8
    )
    first = atm.Atmosphere(3.0, sizes=sizes).precompute()
    files = list(tmp_path.glob("atmosphere-v*.npz"))
    assert len(files) == 1
    again = atm.Atmosphere(3.0, sizes=sizes).precompute()
    assert np.array_equal(first.ms_lut, again.ms_lut)
    files[0].write_bytes(b"not a table")
    rebuilt = atm.Atmosphere(3.0, sizes=sizes).precompute()
    assert np.array_equal(first.ms_lut, rebuilt.ms_lut)
    other = atm.Atmosphere(5.0, sizes=sizes)
    assert other.key() != first.key()


def test_map_is_finite_nonnegative_and_continuous_at_the_horizon(maps):
    for env in maps.values():
        assert np.all(np.isfinite(env.radiance)) and env.radiance.min() >= 0.0
    env = maps[-4]
    above = sample_bilinear(env.radiance, mapping.polar_uv(mapping.direction(90.0, 0.5)))
    below = sample_bilinear(env.radiance, mapping.polar_uv(mapping.direction(90.0, -0.5)))
    assert np.allclose(above, below, rtol=0.25)


def test_bad_input_names_the_value():
    from seamirror.errors import SeamirrorError

    with pytest.raises(SeamirrorError, match="elevation"):
        atmosphere_map(0.0, 95.0)
    with pytest.raises(SeamirrorError, match="turbidity"):
        atmosphere_map(0.0, 30.0, turbidity=50.0)


def test_grazing_optical_depth_is_chapmans():
    # a horizontal ray from sea level through an exponential layer: H sqrt(pi x / 2)
    # (1 + 1 / (8 x)) with x = R / H (Chapman's grazing incidence, asymptotic in x)
    a = atm.atmosphere(3.0)
    p = a.p
    depth = a.optical_depth(p.earth_radius_m, 0.0)
    for c, h in ((0, p.rayleigh_scale_height_m), (1, p.mie_scale_height_m)):
        x = p.earth_radius_m / h
        assert depth[c] == pytest.approx(
            h * math.sqrt(math.pi * x / 2) * (1 + 1 / (8 * x)), rel=0.01
        )
    # and at 60 degrees from the zenith the flat-Earth secant law holds to ~0.2 %
    slant = a.optical_depth(p.earth_radius_m, 0.5)
    assert slant[0] == pytest.approx(2 * p.rayleigh_scale_height_m, rel=0.005)


def test_the_sky_turns_with_the_sun():
    # the same sun elevation at azimuths 0 and 250: the second map is the first turned by 250
    # degrees clockwise (the sky is symmetric about the sun's vertical plane, but not about
    # any other)
    a = atmosphere_map(0.0, 8.0, 3.0, size=128)
    b = atmosphere_map(250.0, 8.0, 3.0, size=128)
    az, el = np.meshgrid(np.arange(0.0, 360.0, 30.0) + 7.0, [3.0, 20.0, 50.0])
    sa = sample_bilinear(a.radiance, mapping.polar_uv(mapping.direction(az, el)))
    sb = sample_bilinear(b.radiance, mapping.polar_uv(mapping.direction(az + 250.0, el)))
    assert np.allclose(sa, sb, rtol=0.05)
    assert np.allclose(b.sun_direction, mapping.direction(250.0, 8.0))


def test_the_low_sun_is_drawn_orange_red(ctx):
    # classic pipeline, looking at the sun at 0.5 degree through a 2-degree field: the disc's
    # pixels show the transmitted hue, not white (through maritime aerosol the sun is still
    # orange-yellow at 1-2 degrees)
    from seamirror import Camera, Scene, Sea, Session

    el = math.radians(0.5)
    cam = Camera(
        eye=(0, 0, 5.0),
        look_at=(0.0, 1000.0, 5.0 + 1000 * math.tan(el)),
        fov_deg=2.0,
        width=96,
        height=96,
    )
    scene = Scene(camera=cam, sea=Sea(calm=True))
    scene.sun.azimuth_deg, scene.sun.elevation_deg = 0.0, 0.5
    scene.sky.map_size = 256
    scene.render.pipeline = "classic"  # its disc keeps the hue through the tone curve
    with Session(scene, ctx) as s:
        centre = s.frame()[46:50, 46:50, :3].reshape(-1, 3).mean(axis=0)
    r, g, b = centre
    assert r > 240 and g < 0.8 * r and b < 0.5 * g  # orange-red


def test_luminance_weights_integrate_683_lm_per_w_times_ybar():
    # a flat spectrum of 1 W m^-2 nm^-1 over 390..710 nm: 683 lm/W times the integral of the
    # CIE 1931 ybar over that range (106.86 nm over the whole visible; ~0.1 nm lies outside)
    flat = np.ones(atm.tables.BIN_COUNT)
    assert atm.tables.spectrum_luminance(flat) == pytest.approx(683.0 * 106.86, rel=0.01)
