"""The sun at the horizon, the circumsolar aureole and the stars, against independent truth:
the grazing path's optical depths in closed form (Chapman's grazing incidence for the
exponential layers, the ozone tent's exact line integral) and Kasten & Young's (1989) air-mass
table; Buie, Monger & Dey's (2003) measured circumsolar profile; the disc's strips and the
stars' energy read back from rendered pixels."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seamirror import Camera, Scene, Sea, Session
from seamirror.camera import basis, pixel_rays
from seamirror.polar import mapping
from seamirror.polar.below import sample_bilinear
from seamirror.shading.disc import disc_strip
from seamirror.sky import atmosphere as atm
from seamirror.sky.atmosphere_map import atmosphere_map
from seamirror.sky.starlight import ZERO_MAG_LX

LUMA = np.array([0.2126, 0.7152, 0.0722])
CD = 20_000.0  # cd/m^2 per map unit


def kasten_young(elevation_deg):
    """Relative optical air mass of Kasten & Young (1989, Appl. Opt. 28, 4735)."""
    e = np.asarray(elevation_deg, float)
    return 1.0 / (np.sin(np.radians(e)) + 0.50572 * (e + 6.07995) ** -1.6364)


def ozone_column_horizontal(r0: float, p: atm.AtmosphereParams) -> float:
    """The ozone tent's density integral (m) along a horizontal ray from radius r0, exact:
    with r^2 = r0^2 + s^2, ds = r dr / sqrt(r^2 - r0^2), and a density linear in r on each
    side of the peak, both pieces integrate in closed form."""

    def prim(r, a, b):  # integral of (a + b r) r / sqrt(r^2 - r0^2) dr
        q = math.sqrt(r * r - r0 * r0)
        return a * q + b * 0.5 * (r * q + r0 * r0 * math.log(r + q))

    big_r, peak, half = p.earth_radius_m, p.ozone_peak_m, p.ozone_half_width_m
    lo, mid, hi = big_r + peak - half, big_r + peak, big_r + peak + half
    # rising side: (r - lo) / half; falling side: (hi - r) / half
    up = prim(mid, -lo / half, 1 / half) - prim(lo, -lo / half, 1 / half)
    down = prim(hi, hi / half, -1 / half) - prim(mid, hi / half, -1 / half)
    return up + down


def chapman_grazing(r0: float, h: float, big_r: float) -> float:
    """Density integral (m) of an exponential layer (scale height h, 1 at radius big_r) along
    a horizontal ray from r0: sqrt(pi r0 h / 2) (1 + h / (8 r0)) exp(-(r0 - big_r) / h)."""
    return math.sqrt(math.pi * r0 * h / 2) * (1 + h / (8 * r0)) * math.exp(-(r0 - big_r) / h)


def test_grazing_transmittance_is_the_closed_forms():
    a = atm.atmosphere(3.0)
    p = a.p
    r0 = a.r_obs
    tau = (
        a.rayleigh * chapman_grazing(r0, p.rayleigh_scale_height_m, p.earth_radius_m)
        + a.mie_ext * chapman_grazing(r0, p.mie_scale_height_m, p.earth_radius_m)
        + a.ozone * ozone_column_horizontal(r0, p)
    )
    # the table's transmittance along the grazing path, per spectral bin: ~18 optical depths
    # at 400 nm, so 1 % of tau is ~ 17 % of T: compare the optical depths
    got = -np.log(a.direct_transmittance(0.0))
    np.testing.assert_allclose(got, tau, rtol=0.01)
    # the Rayleigh air mass against Kasten & Young's table (a real, refracting atmosphere, not
    # one 8 km exponential layer seen along straight rays: 7 % apart at the horizon, < 2 % at 5)
    els = np.array([0.0, 1.0, 2.0, 5.0, 10.0, 30.0])
    depth = a.optical_depth(np.full(len(els), r0), np.sin(np.radians(els)))[:, 0]
    zenith = a.optical_depth(r0, 1.0)[0]
    np.testing.assert_allclose(depth / zenith, kasten_young(els), rtol=0.08)
    assert depth[0] / zenith < kasten_young(0.0)  # no refraction: the straight path is shorter


def _sky_beside(env, azimuth, elevation, off_deg):
    d = mapping.direction(azimuth + off_deg / math.cos(math.radians(elevation)), elevation)
    return sample_bilinear(env.radiance, mapping.polar_uv(d, env.k)) * CD


@pytest.mark.parametrize("elevation", [0.0, 2.0, 10.0])
def test_the_sun_outshines_the_sky_beside_it_down_to_the_horizon(elevation):
    env = atmosphere_map(0.0, elevation, 3.0, size=512)
    disc = env.sun_radiance * CD
    sky = _sky_beside(env, 0.0, max(elevation, 0.3), 1.0)  # 1 deg along the horizon
    assert disc @ LUMA > 10 * (sky @ LUMA), (disc @ LUMA, sky @ LUMA)


def test_the_setting_sun_is_redder_and_its_lower_limb_redder_still():
    a = atm.atmosphere(3.0)
    rows0, mean0 = a.sun_disc_rows(0.0)
    _, mean2 = a.sun_disc_rows(2.0)
    assert mean0[1] / mean0[0] < 0.5 * mean2[1] / mean2[0]  # redder at 0 than at 2 deg
    assert mean0 @ LUMA < 1e-2 * (mean2 @ LUMA)
    # half the disc is below the sea horizon: those strips are cut, the rest redden downward
    assert np.all(rows0[:8] == 0.0) and np.all(rows0[8:, 0] > 0.0)
    lum = rows0[8:] @ LUMA
    assert np.all(np.diff(lum) > 0.0) and lum[-1] > 5 * lum[0]
    g_over_r = rows0[8:, 1] / rows0[8:, 0]
    assert np.all(np.diff(g_over_r) > 0.0)
    # the mean is the strips' chord-weighted mean (its light over the visible half)
    y = -1 + (np.arange(16) + 0.5) / 8
    w = np.sqrt(1 - y * y) * (rows0[:, 0] > 0)
    np.testing.assert_allclose((rows0 * w[:, None]).sum(0) / w.sum(), mean0, rtol=0.02)


def _looking_at(scene: Scene, azimuth: float, elevation: float, fov: float, n: int) -> Scene:
    eye = np.array([0.0, 0.0, 5.0])
    d = mapping.direction(azimuth, elevation)
    scene.camera = Camera(
        eye=tuple(eye), look_at=tuple(eye + 100 * d), fov_deg=fov, width=n, height=n
    )
    return scene


@pytest.mark.slow
def test_the_setting_disc_is_drawn_by_strips_and_cut_by_the_sea(ctx):
    sc = Scene(sea=Sea(calm=True))
    sc.render.pipeline = "modern"
    sc.sun.azimuth_deg, sc.sun.elevation_deg = 0.0, 0.1
    sc.sky.map_size = 512
    _looking_at(sc, 0.0, 0.1, 1.6, 96)  # 60 px per degree
    with Session(sc, ctx) as s:
        lin = s.frame_linear().astype(np.float64)
        env, cam = s.inputs.env, s.camera
    rays = pixel_rays(cam)
    angle = np.degrees(np.arccos(np.clip(rays @ env.sun_direction, -1, 1)))
    inner = (angle < 0.2) & (rays[..., 2] > math.radians(0.03))  # the disc above the sea
    want = disc_strip(rays, env.sun_direction, env.disc_radius, env.disc_rows)
    np.testing.assert_allclose(lin[inner], want[inner], rtol=1e-3)
    # the upper limb brighter and less red than the lower one
    top = lin[inner & (rays[..., 2] > math.radians(0.25))].mean(0)
    low = lin[inner & (rays[..., 2] < math.radians(0.06))].mean(0)
    assert top @ LUMA > 2 * (low @ LUMA) and top[1] / top[0] > low[1] / low[0]
    # the calm sea mirrors it just below the horizon: the sunset's glitter path
    mirrored = env.sun_direction * np.array([1.0, 1.0, -1.0])
    image = np.degrees(np.arccos(np.clip(rays @ mirrored, -1, 1)))
    sea = rays[..., 2] < -math.radians(0.03)
    glitter = lin[sea & (image < 0.2)] @ LUMA
    beside = lin[sea & (image > 0.6)] @ LUMA
    assert len(glitter) > 20 and glitter.mean() > 5 * np.median(beside)


def buie_profile(theta_mrad, csr):
    """Buie, Monger & Dey (2003, Solar Energy 74, 113) circumsolar radiance relative to the
    disc's centre, for the circumsolar ratio csr, valid from the limb (4.65 mrad) to 43.6."""
    kappa = 0.9 * math.log(13.5 * csr) * csr**-0.3
    gamma = 2.2 * math.log(0.52 * csr) * csr**0.43 - 0.1
    return math.exp(kappa) * np.asarray(theta_mrad, float) ** gamma


@pytest.mark.slow
def test_the_aureole_falls_off_as_measured_clear_skies_do(ctx):
    sc = Scene(sea=Sea(calm=True))
    sc.render.pipeline = "modern"
    sc.sun.azimuth_deg, sc.sun.elevation_deg = 0.0, 10.0
    _looking_at(sc, 0.0, 15.0, 24.0, 480)  # 20 px per degree, the sun 5 deg below the centre
    with Session(sc, ctx) as s:
        lin = s.frame_linear().astype(np.float64) @ LUMA * CD
        env, cam = s.inputs.env, s.camera
    rays = pixel_rays(cam)
    theta = np.arccos(np.clip(rays @ env.sun_direction, -1.0, 1.0))
    above = rays[..., 2] > math.sin(math.radians(10.0))  # the sky over the sun
    # the profile over the sun, in 0.1 deg rings read back from the pixels
    edges = np.radians(np.arange(0.3, 10.05, 0.1))
    mid = 0.5 * (edges[1:] + edges[:-1])
    rings = zip(edges[:-1], edges[1:], strict=True)
    prof = np.array([np.median(lin[above & (theta >= a) & (theta < b)]) for a, b in rings])
    disc = float(env.sun_radiance @ LUMA) * CD
    # the model's own circumsolar ratio out to 2.5 deg (Buie's definition) ...
    lim = math.radians(2.5)
    ring = mid < lim
    circ = float(np.sum(prof[ring] * 2 * np.pi * np.sin(mid[ring]) * np.radians(0.1)))
    circ += float(prof[0] * 2 * np.pi * (math.cos(atm.SUN_RADIUS) - math.cos(edges[0])))
    csr = circ / (circ + disc * atm.sun_solid_angle())
    assert 0.02 < csr < 0.3  # a clear to hazy sky's (Buie's set: 0 to 0.4)
    # ... gives Buie's measured profile, which the pixels follow within a factor 1.5
    pick = (mid > math.radians(0.5)) & (mid < lim)
    buie = buie_profile(mid[pick] * 1000, csr) * disc
    ratio = prof[pick] / buie
    assert np.all((ratio > 1 / 1.5) & (ratio < 1.5)), ratio.round(2)
    # and it keeps falling to 10 deg: several-fold from 1 to 4 deg (not flat)
    at = {x: prof[np.argmin(np.abs(np.degrees(mid) - x))] for x in (1.0, 4.0, 9.5)}
    assert at[1.0] > 5 * at[4.0] and at[4.0] > 1.5 * at[9.5]


@pytest.mark.slow
def test_the_default_image_shows_the_disc_in_an_unclipped_aureole(ctx):
    with Session(Scene(), ctx) as s:
        img = s.frame()[..., :3].astype(int)
        cam, env, exposure = s.camera, s.inputs.env, s.inputs.exposure
    from seamirror.shading.disc import disc_colour

    rays = pixel_rays(cam)
    sky = rays[..., 2] > 0.0
    # no clipped blob: the aureole's core rolls off with its hue held (test_sun_display.py)
    assert not np.any(sky & (img.min(axis=-1) >= 254))
    angle = np.degrees(np.arccos(np.clip(rays @ env.sun_direction, -1, 1)))
    # the disc keeps its hue, held in the shoulder
    colour = np.round(np.array(disc_colour(env.sun_radiance, exposure)) * 255)
    centre = img[angle < 0.15]
    assert len(centre) > 4 and np.all(np.abs(centre - colour).max(axis=-1) <= 2)
    assert colour[2] < colour[0] - 20  # not white


STAR_SCENE = {"time_utc": "2026-01-15T22:00:00Z", "latitude_deg": 40.0, "longitude_deg": 0.0}


def _night(ctx, pipeline: str, stars: bool):
    sc = Scene(sea=Sea(calm=True))
    sc.render.pipeline = pipeline
    sc.render.spp = 4
    sc.sun.elevation_deg = -30.0
    for k, v in STAR_SCENE.items():
        setattr(sc.sky, k, v)
    sc.sky.moon, sc.sky.stars, sc.sky.map_size = False, stars, 512
    eye = (0.0, 0.0, 6.0)
    look = (0.0, -100.0, 6.0 + 100 * math.tan(math.radians(35)))  # south: Sirius, Orion
    sc.camera = Camera(eye=eye, look_at=look, fov_deg=50.0, width=1280, height=720)
    with Session(sc, ctx) as s:
        return s.frame_linear().astype(np.float64), s.inputs.env, s.camera


@pytest.mark.slow
@pytest.mark.parametrize("pipeline", ["modern", "reference"])
def test_stars_are_points_that_keep_their_energy(ctx, pipeline):
    lit, env, cam = _night(ctx, pipeline, True)
    dark, _, _ = _night(ctx, pipeline, False)
    diff = lit - dark
    stars = env.stars
    f, r, u = basis(cam)
    ty = math.tan(math.radians(cam.fov_deg) / 2)
    tx = ty * cam.width / cam.height
    d = stars[:, :3].astype(np.float64)
    z = d @ f
    x, y = (d @ r) / z / tx, (d @ u) / z / ty
    col = np.floor((x + 1) * 0.5 * cam.width).astype(int)
    row = np.floor((1 - y) * 0.5 * cam.height).astype(int)
    ok = (z > 0) & (col >= 2) & (col < cam.width - 2) & (row >= 2) & (row < cam.height - 2)
    ok &= d[:, 2] > math.sin(math.radians(3.0))  # clear of the horizon rows
    assert ok.sum() > 100
    pitch = 2 * ty / cam.height
    omega = pitch**2 * (pixel_rays(cam) @ f) ** 3
    # every star: one pixel holding its whole energy (E / pixel solid angle)
    counts = np.zeros(diff.shape[:2], int)
    np.add.at(counts, (row[ok], col[ok]), 1)
    pick = ok.copy()
    pick[ok] = counts[row[ok], col[ok]] == 1
    energy = diff[row[pick], col[pick]] * omega[row[pick], col[pick]][:, None]
    np.testing.assert_allclose(energy, stars[pick, 3:6], rtol=2e-3, atol=1e-12)
    # nothing else in the sky changed: the pixels around the stars hold none of their light
    sky = pixel_rays(cam)[..., 2] > math.sin(math.radians(3.0))
    total_sky = (diff * omega[..., None])[sky].sum(0)
    inframe = (z > 0) & (col >= 0) & (col < cam.width) & (row >= 0) & (row < cam.height)
    inframe[inframe] = sky[row[inframe], col[inframe]]
    np.testing.assert_allclose(total_sky, stars[inframe, 3:6].sum(0), rtol=2e-3)
    # among them stars of magnitude 2 and brighter (estimated from their light, ignoring the
    # few tenths of a magnitude of extinction) down to the catalogue's faintest
    mag = -2.5 * np.log10(stars[pick, 3:6] @ LUMA * CD / ZERO_MAG_LX)
    assert mag.min() < 2.2 and mag.max() > 4.5
