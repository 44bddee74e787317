"""The reference pipeline against independent truth: a calm sea's closed form, the sun's mirror
image, a sine wave's first hit by brute force, and the GLSL surface against its NumPy twin."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from seamirror.camera import pixel_rays
from seamirror.constants import OPTICS
from seamirror.inputs import _ocean, build_inputs
from seamirror.polar.mapping import direction, polar_uv
from seamirror.reference.surface import (
    GEOMETRY_FIELDS,
    Band,
    Surface,
    interpolant_bounds,
    make_band,
    ocean_surface,
    upsampled_fields,
)
from seamirror.reference.tracer import Tracer, strata
from seamirror.scene import Camera, Scene, Sea, Sky, Sun
from seamirror.shading.facets import facet_average
from seamirror.shading.water import water_radiance
from seamirror.testing.fresnel import fresnel_polarised


def bilinear_clamped(img: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Bilinear lookup of an image-order map at (s, t), clamped at the edges (by hand)."""
    n = img.shape[0]
    x = np.clip(uv[..., 0] * n - 0.5, 0, n - 1)
    y = np.clip((1.0 - uv[..., 1]) * n - 0.5, 0, n - 1)
    x0, y0 = np.minimum(np.floor(x).astype(int), n - 2), np.minimum(np.floor(y).astype(int), n - 2)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]
    return (
        (1 - fx) * (1 - fy) * img[y0, x0]
        + fx * (1 - fy) * img[y0, x0 + 1]
        + (1 - fx) * fy * img[y0 + 1, x0]
        + fx * fy * img[y0 + 1, x0 + 1]
    )


def calm_scene(w: int = 64, h: int = 36, **cam) -> Scene:
    camera = Camera(
        eye=(0.0, 0.0, 5.0), look_at=(0.0, 100.0, -12.0), fov_deg=60.0, width=w, height=h
    )
    for k, v in cam.items():
        setattr(camera, k, v)
    return Scene(
        camera=camera,
        sun=Sun(azimuth_deg=20.0, elevation_deg=12.0),
        sky=Sky(map_size=128),
        sea=Sea(calm=True),
    ).validate()


def tracer_for(ctx, scene: Scene) -> tuple[Tracer, object]:
    inputs = build_inputs(scene)
    env = inputs.env
    water = water_radiance(env.radiance, scene.sea.water_albedo, env.k)
    tr = Tracer(
        ctx,
        scene.camera.width,
        scene.camera.height,
        env,
        inputs.sun_direction,
        inputs.sun_radiance,
        water,
    )
    return tr, inputs


def test_strata_cover_the_pixel_evenly():
    assert strata(64) == (8, 8) and strata(128) == (8, 16) and strata(7) == (1, 7)


def test_calm_sea_is_fresnel_mirror_plus_water_body(ctx):
    scene = calm_scene()
    tr, inputs = tracer_for(ctx, scene)
    tr.set_surface(Surface())
    rad, _, _ = tr.render(scene.camera, 1, jitter=False)
    tr.release()
    env = inputs.env.radiance.astype(np.float64)
    d = pixel_rays(scene.camera)
    # W by its own quadrature over the upper hemisphere (not the texel sum the code uses)
    th = (np.arange(180) + 0.5) / 180 * (math.pi / 2)
    ph = (np.arange(360) + 0.5) / 360 * 2 * math.pi
    tt, pp = np.meshgrid(th, ph, indexing="ij")
    dirs = np.stack([np.sin(tt) * np.cos(pp), np.sin(tt) * np.sin(pp), np.cos(tt)], axis=-1)
    wgt = (np.cos(tt) * np.sin(tt))[..., None]
    sky_mean = (bilinear_clamped(env, polar_uv(dirs)) * wgt).sum((0, 1)) / wgt.sum()
    water = np.asarray(scene.sea.water_albedo) * sky_mean
    sea = d[..., 2] < -0.01
    r = d * np.array([1.0, 1.0, -1.0])  # the flat mirror's reflection
    rs, rp = fresnel_polarised(-d[..., 2])
    f = (0.5 * (rs + rp))[..., None]
    expected = np.where(
        sea[..., None],
        f * bilinear_clamped(env, polar_uv(r)) + (1 - f) * water,
        bilinear_clamped(env, polar_uv(d)),
    )
    sun = inputs.sun_direction
    away = np.degrees(np.arccos(np.clip(np.where(sea[..., None], r, d) @ sun, -1, 1))) > 1.0
    near_horizon = np.abs(d[..., 2]) < 0.01
    ok = away & ~near_horizon
    rel = np.abs(rad - expected) / expected
    assert ok.sum() > 0.8 * ok.size
    assert rel[ok].max() < 0.01, rel[ok].max()


def test_sun_mirror_image_is_a_disc_of_the_suns_size(ctx):
    # a narrow view onto the sun's reflection: 2 degrees across 96 pixels
    sun_dir = direction(0.0, 8.0)
    mirror = sun_dir * np.array([1.0, 1.0, -1.0])
    eye = np.array([0.0, 0.0, 5.0])
    scene = calm_scene(96, 96, fov_deg=2.0, eye=tuple(eye), look_at=tuple(eye + 100 * mirror))
    scene.sun = Sun(azimuth_deg=0.0, elevation_deg=8.0)
    tr, inputs = tracer_for(ctx, scene)
    tr.set_surface(Surface())
    _, sun, _ = tr.render(scene.camera, 16)
    tr.release()
    f = 0.5 * sum(fresnel_polarised(math.sin(math.radians(8.0))))
    cover = sun[..., 1] / (f * inputs.sun_radiance[1])  # fraction of each pixel in the disc
    px = 2.0 / 96  # degrees a pixel (the narrow field is nearly uniform)
    area_deg2 = cover.sum() * px * px
    radius = OPTICS.sun_diameter_deg / 2
    assert area_deg2 == pytest.approx(math.pi * radius**2, rel=0.03)
    rows, cols = np.nonzero(cover > 0.5)
    assert (rows.mean() - 47.5) ** 2 + (cols.mean() - 47.5) ** 2 < 1.0  # centred on the mirror
    width = (cols.max() - cols.min() + 1) * px
    assert width == pytest.approx(OPTICS.sun_diameter_deg, abs=2 * px)


def sine_surface(a: float, n: tuple[int, int], tile: float, size: int, phase: float) -> Surface:
    c = np.arange(size) * tile / size
    x, y = np.meshgrid(c, c)
    kx, ky = 2 * math.pi * n[0] / tile, 2 * math.pi * n[1] / tile
    arg = kx * x + ky * y + phase
    fields = np.zeros((size, size, len(GEOMETRY_FIELDS)))
    fields[..., 0] = a * np.sin(arg)
    fields[..., 3] = a * kx * np.cos(arg)
    fields[..., 4] = a * ky * np.cos(arg)
    return Surface(geometry=[make_band(tile, fields, True)], choppiness=0.0)


def first_root(eye, d, height, t_max: float, step: float = 2e-3) -> float:
    """Brute force: sample the gap along the ray finely, bisect the first sign change."""
    t = np.arange(0.0, t_max, step)
    p = eye + t[:, None] * d
    gap = p[:, 2] - height(p[:, :2])
    i = int(np.argmax(gap <= 0))
    assert gap[i] <= 0 < gap[0]
    lo, hi = t[i - 1], t[i]
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        q = eye + mid * d
        if q[2] - height(q[None, :2])[0] > 0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def test_first_hit_on_a_sine_wave_is_the_brute_force_root(ctx):
    a, n, tile, phase = 0.6, (0, 2), 16.0, 0.4
    surface = sine_surface(a, n, tile, 512, phase)
    k = 2 * math.pi * n[1] / tile

    def exact(xy):
        return a * np.sin(k * xy[:, 1] + phase)

    # low, grazing rays: many pass over a crest's shoulder before the surface beyond
    scene = calm_scene(12, 8, eye=(0.0, 0.0, 1.2), look_at=(0.3, 40.0, -3.5), fov_deg=12.0)
    tr, _ = tracer_for(ctx, scene)
    tr.set_surface(surface)
    _, _, depth = tr.render(scene.camera, 1, jitter=False)
    tr.release()
    d = pixel_rays(scene.camera)
    eye = np.asarray(scene.camera.eye)
    for j in range(d.shape[0]):
        for i in range(d.shape[1]):
            truth = first_root(eye, d[j, i], exact, 200.0)
            assert depth[j, i] == pytest.approx(truth, abs=0.02), (j, i)


def test_glsl_hits_lie_on_the_numpy_surface(ctx):
    scene = Scene(camera=Camera(width=48, height=27), sky=Sky(map_size=128)).validate()
    tr, inputs = tracer_for(ctx, scene)
    surface = ocean_surface(inputs.waves, 0.7)
    tr.set_surface(surface)
    _, _, depth = tr.render(scene.camera, 1, jitter=False)
    tr.release()
    d = pixel_rays(scene.camera)
    hit = depth > 0
    assert hit.sum() > 0.3 * hit.size
    p = np.asarray(scene.camera.eye) + depth[hit][:, None] * d[hit]
    gap = p[:, 2] - surface.height(p[:, :2])
    assert np.abs(gap).max() < 2e-3, np.abs(gap).max()


@pytest.mark.slow
def test_choppy_points_land_on_their_heights():
    waves = _ocean(7.0, 200.0, 1)
    s = ocean_surface(waves, 0.3)
    s.bump = None
    rng = np.random.default_rng(3)
    x0 = rng.uniform(-300, 300, (4000, 2))
    from seamirror.reference.surface import _sample

    disp = sum(_sample(b, x0, (1, 2)) for b in s.geometry)
    h = sum(_sample(b, x0, (0,))[:, 0] for b in s.geometry)
    x = x0 + s.choppiness * disp  # where each rest point is carried
    assert np.abs(s.height(x) - h).max() < 3e-3


def test_upsampled_tile_is_the_exact_mode_sum():
    waves = _ocean(7.0, 200.0, 1)
    synth = waves._synths[2]
    t = 1.3
    fine = upsampled_fields(synth, t, ("h", "hx"), 2)
    m = fine.shape[0]
    c = synth.coefficients(t)
    w = np.where(synth._p > 0, 2.0, 1.0)  # each half-plane mode stands for itself and -k
    rng = np.random.default_rng(0)
    for j, i in rng.integers(0, m, (8, 2)):
        x, y = i * synth.tile_m / m, j * synth.tile_m / m
        e = np.exp(1j * (synth.kx * x + synth.ky * y))
        # p = 0 modes come with their own mirror in the set: sum them once, take Re
        h = np.sum(w * (c * e).real)
        hx = np.sum(w * (1j * synth.kx * c * e).real)
        assert fine[j, i, 0] == pytest.approx(h, abs=1e-5)
        assert fine[j, i, 1] == pytest.approx(hx, abs=1e-5)


def test_interpolant_bounds_hold_between_samples():
    rng = np.random.default_rng(1)
    h = rng.standard_normal((32, 32))
    amp, lip = interpolant_bounds(h, 4.0)
    band = make_band(4.0, np.stack([h] + [np.zeros_like(h)] * 7, -1), False)
    s = Surface(geometry=[band])
    xy = rng.uniform(0, 4, (20000, 2))
    hh = s.height(xy)
    assert np.abs(hh).max() <= amp + 1e-6
    d = 1e-4
    g = np.hypot(s.height(xy + [d, 0]) - hh, s.height(xy + [0, d]) - hh) / d
    assert g.max() <= lip * 1.001


@pytest.mark.slow
def test_render_writes_the_linear_image_as_exr(tmp_path, capsys):
    from seamirror.cli import main
    from seamirror.polar.mapfile import read_image
    from seamirror.tonemap import to_uint8, tone_map

    exr, png = tmp_path / "r.exr", tmp_path / "r.png"
    common = ["--pipeline", "reference", "--size", "16x9", "--spp", "2", "--exposure", "12"]
    assert main(["render", *common, "-o", str(exr)]) == 0
    assert main(["render", *common, "-o", str(png)]) == 0
    lin = read_image(exr)
    from PIL import Image

    shown = np.asarray(Image.open(png))[..., :3]
    assert lin.shape == (9, 16, 3) and lin.max() > 1.0  # HDR: the sky's sun side exceeds 1
    # the PNG is the EXR's tone map, the sky's bright part held with its hue
    # (tests/test_sun_display.py); the horizon's mixed rows and the disc left out
    from seamirror import Camera
    from seamirror.camera import pixel_rays
    from seamirror.exposure import multiplier
    from seamirror.polar.mapping import direction
    from seamirror.scene import Sun
    from seamirror.shading.disc import sky_display

    e = multiplier(12.0)
    cam = Camera(width=16, height=9)
    rays = pixel_rays(cam)
    pixel = math.radians(cam.fov_deg) / cam.height
    sky, sea = rays[..., 2] > math.sin(pixel), rays[..., 2] < -math.sin(3 * pixel)
    sun = direction(Sun().azimuth_deg, Sun().elevation_deg)
    off = np.arccos(np.clip(rays @ sun, -1, 1)) > 2 * pixel
    held = np.where(sky[..., None], sky_display(lin, e), lin)
    diff = np.abs(to_uint8(tone_map(held, e)).astype(int) - shown)
    assert diff[off & (sky | sea)].max() <= 1
    assert (
        main(["render", "--size", "16x9", "--pipeline", "classic", "-o", str(tmp_path / "c.exr")])
        == 2
    )
    assert "8-bit" in capsys.readouterr().err and not (tmp_path / "c.exr").exists()


def test_residual_sun_lobe_is_cox_munk_with_smith_shadowing(ctx):
    # a flat sea whose every slope is unresolved: the sun term is the Cox-Munk expectation
    scene = calm_scene(40, 24, fov_deg=40.0, look_at=(0.0, 60.0, -10.0))
    scene.sun = Sun(azimuth_deg=5.0, elevation_deg=8.0)  # low: Smith shadowing matters
    tr, inputs = tracer_for(ctx, scene)
    mss = 0.03
    tr.set_surface(Surface(mss_residual=mss))
    _, sun, _ = tr.render(scene.camera, 1, jitter=False)
    tr.release()
    s = inputs.sun_direction
    radius = math.radians(OPTICS.sun_diameter_deg) / 2
    omega = 2 * math.pi * (1 - math.cos(radius))
    s2 = mss / 2 + (radius / 2) ** 2 / 4
    d = pixel_rays(scene.camera)
    e = -d
    h = s + e
    h /= np.linalg.norm(h, axis=-1, keepdims=True)
    cb, cv = h[..., 2], e[..., 2]
    z2 = (h[..., 0] ** 2 + h[..., 1] ** 2) / cb**2
    p = np.exp(-z2 / (2 * s2)) / (2 * math.pi * s2)

    def smith(mu):
        v = mu / np.sqrt(2 * s2 * (1 - mu**2))
        erfc = np.vectorize(math.erfc)(v)
        return (np.exp(-v * v) - v * math.sqrt(math.pi) * erfc) / (2 * v * math.sqrt(math.pi))

    rs, rp = fresnel_polarised(np.sum(h * s, axis=-1))
    scalar = omega * 0.5 * (rs + rp) * p / (4 * cv * cb**4 * (1 + smith(cv) + smith(s[2])))
    expected = scalar[..., None] * np.asarray(inputs.sun_radiance)
    sea = d[..., 2] < -0.01
    assert np.allclose(sun[sea], expected[sea], rtol=2e-3, atol=1e-6)
    assert sun[sea].max() > 1.0  # the lobe is in view and bright


def test_a_shading_normal_facing_away_shows_only_its_visible_facets(ctx):
    # a flat sea whose shading normal (a constant bump slope, no height) faces away from every
    # ray: the eye sees no facet of it. Under a sky of radiance 1, no water light and no sun, a
    # pixel shows the mean of w F over its residual facets; the facets about the normal bent to
    # the eye's grazing plane, weighted by their projected area (Smith), give shading/facets.py's
    # E[F] at mu = VISIBLE_COS (1e-3). The old mirror treatment gave F = 1 everywhere.
    scene = calm_scene(64, 36, fov_deg=40.0, look_at=(0.0, 60.0, -10.0))
    inputs = build_inputs(scene)
    env = dataclasses.replace(inputs.env, radiance=np.ones_like(inputs.env.radiance))
    tr = Tracer(ctx, 64, 36, env, None, None, np.zeros(3), facets=True)
    mss = 0.04  # a 20 m/s sea's residual, about (sigma 0.14 per axis)
    bump = np.zeros((4, 4, 3), np.float32)
    bump[..., 2] = -1.0  # n = (0, 1, 1) / sqrt 2: tilted away from the eye (+y) by 45 deg
    tr.set_surface(Surface(bump=Band(10.0, bump), mss_residual=mss))
    tr.set_facets({"u_facet": (0.02, 2048.0, -1001.0, -1000.0)})  # 2 cm facets, many a pixel
    rad, _, _ = tr.render(scene.camera, 16)
    tr.release()
    d = pixel_rays(scene.camera)
    n = np.array([0.0, 1.0, 1.0]) / math.sqrt(2.0)
    sea = d[..., 2] < -0.01
    assert (np.sum(-d * n, axis=-1)[sea] < 0).all()  # every hit's normal faces away
    ef, _ = facet_average(1e-3, math.sqrt(mss / 2))
    got = rad[sea].mean()
    # Monte Carlo over ~30k sampled facets (w F: relative deviation ~1.2 a sample): ~0.7 % one
    # sigma; 3 % is over four. The mirror gave 1, 2.6 times this
    assert abs(got / ef - 1.0) < 0.03, (got, float(ef))
    assert np.allclose(rad[sea], rad[sea][:, :1], atol=1e-6)  # grey, as the sky
