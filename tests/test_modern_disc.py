"""The modern pipeline's sky disc: the display image keeps its hue through the tone curve (a
low sun orange-red, a high one near white) while the linear image keeps its exact radiance
(energy over the disc = radiance x solid angle); at night the disc is the moon, at its own
size, shaded by its phase, its crescent carrying the whole disc's energy, its glitter on the
sea. Small narrow views on the disc; expectations from the sky model and the tone curve."""

from __future__ import annotations

import math
from datetime import UTC, datetime

import numpy as np
import pytest

from seamirror import Camera, RenderSettings, Scene, Session
from seamirror.astro.moon import moon_position
from seamirror.astro.sun import dated, sun_position
from seamirror.camera import basis, pixel_rays
from seamirror.polar import mapping
from seamirror.shading.disc import disc_strip
from seamirror.sky.atmosphere import atmosphere, sun_solid_angle
from seamirror.tonemap import filmic, srgb_encode

N = 64  # pixels across the view
PX_PER_DEG = 40.0  # the sun's disc is ~21 px across
# an evening crescent (lit 0.25) near apogee: the moon's 0.247 deg radius is not the sun's 0.267
CRESCENT = (datetime(2026, 11, 14, 18, 0, tzinfo=UTC), 43.3, 5.4)


def _on(scene: Scene, d: np.ndarray, n: int = N, px_per_deg: float = PX_PER_DEG) -> Scene:
    eye = np.array([0.0, 0.0, 5.0])
    scene.camera = Camera(
        eye=tuple(eye), look_at=tuple(eye + 100 * d), fov_deg=n / px_per_deg, width=n, height=n
    )
    scene.sky.map_size = 256
    scene.render.pipeline = "modern"
    return scene


def _sun_scene(elevation: float) -> Scene:
    sc = Scene(render=RenderSettings(pipeline="modern"))
    sc.sun.elevation_deg = elevation
    # fixed: a view metered on the disc would not saturate it; the bright sky around a high
    # sun stays below the shoulder (where it passes it, the held disc shows the sky's white)
    sc.sky.exposure = 18.0
    return _on(sc, mapping.direction(sc.sun.azimuth_deg, elevation))


def _pixel_solid_angle(cam: Camera) -> np.ndarray:
    """Solid angle of each pixel of a pinhole camera: (pixel pitch on the unit-focal plane)^2
    x cos^3 of the ray's angle off the axis."""
    pitch = 2 * math.tan(math.radians(cam.fov_deg) / 2) / cam.height
    forward = basis(cam)[0]
    return pitch**2 * (pixel_rays(cam) @ forward) ** 3


def _centre(img: np.ndarray, half: int = 4) -> np.ndarray:
    c = img.shape[0] // 2
    return img[c - half : c + half, c - half : c + half].reshape(-1, img.shape[-1])


@pytest.mark.slow
@pytest.mark.parametrize("elevation", [2.0, 60.0])
def test_the_displayed_sun_keeps_the_atmospheres_hue(ctx, elevation):
    with Session(_sun_scene(elevation), ctx) as s:
        shown = _centre(s.frame()[..., :3]).astype(int)
        exposure, env = s.inputs.exposure, s.inputs.env
    # independent of the renderer's code: the model's transmittance of a white sun at that
    # elevation gives the disc's hue; held at the shoulder (brightest exposed channel = 2)
    ratio = atmosphere(3.0).transmittance_rgb(elevation)
    solar = atmosphere(3.0).sun_disc_radiance(90.0) / atmosphere(3.0).transmittance_rgb(90.0)
    x = solar * ratio
    assert exposure * (x.max() / 20000) > 2.0  # (cd/m^2 -> map units) it is held
    # the disc outshines the sky behind it (the aureole's core), which it hides: only the held
    # disc shows, even where that core, exposed, passes the shoulder
    sun = mapping.direction(Scene().sun.azimuth_deg, elevation)
    n = env.radiance.shape[0]
    u, v = mapping.polar_uv(sun, env.k)
    behind = env.radiance[int((1 - v) * n), int(u * n)]
    assert behind.sum() < x.sum() / 20000
    want = np.round(255 * srgb_encode(filmic(2.0 * x / x.max())))
    np.testing.assert_allclose(shown, np.broadcast_to(want, shown.shape), atol=2)
    r, g, b = shown.mean(axis=0)
    if elevation < 10:
        assert r > g > b and b < 0.6 * r  # orange-red, not the clipped yellow-white
    else:
        assert b > 0.85 * r  # near white


def test_the_linear_disc_keeps_its_radiance_and_energy(ctx):
    with Session(_sun_scene(30.0), ctx) as s:
        linear = s.frame_linear().astype(np.float64)
        radiance, cam, env = s.inputs.sun_radiance, s.camera, s.inputs.env
    # each pixel: its height's strip (the NumPy twin of disc.glsl's interpolation), which at
    # 30 degrees differ from the mean by < 0.2 %
    want = disc_strip(pixel_rays(cam), env.sun_direction, env.disc_radius, env.disc_rows)
    np.testing.assert_allclose(_centre(linear), _centre(want), rtol=1e-5)
    np.testing.assert_allclose(_centre(linear), np.broadcast_to(radiance, (64, 3)), rtol=3e-3)
    sky = np.median(linear[:4], axis=(0, 1))  # a strip of sky well off the disc
    energy = ((linear - sky) * _pixel_solid_angle(cam)[..., None]).sum((0, 1))
    np.testing.assert_allclose(energy, radiance * sun_solid_angle(), rtol=0.02)


def _moon_session(ctx, when, lat, lon, n=96, px_per_deg=80.0):
    m = moon_position(when, lat, lon)
    scene = _on(
        dated(Scene(), when, lat, lon), mapping.direction(m.azimuth, m.elevation), n, px_per_deg
    )
    return m, Session(scene, ctx)


def test_the_modern_moon_shows_its_phase_and_keeps_its_energy(ctx):
    when, lat, lon = CRESCENT
    m, s = _moon_session(ctx, when, lat, lon)
    with s:
        shown = s.frame()[..., :3]
        linear = s.frame_linear().astype(np.float64)
        mean, radius, cam = s.inputs.sun_radiance, s.inputs.disc_radius, s.camera
    assert radius == pytest.approx(math.radians(m.angular_radius_deg))
    lit = shown.max(axis=-1) >= 200  # the lit part held in the shoulder, the night sky far below
    disc = math.pi * (m.angular_radius_deg * 80.0) ** 2
    assert 0.2 < m.illuminated_fraction < 0.3 and m.angular_radius_deg < 0.25
    assert lit.sum() / disc == pytest.approx(m.illuminated_fraction, abs=0.06)
    rows, cols = np.nonzero(lit)
    offset = np.array([cols.mean() - 47.5, 47.5 - rows.mean()])  # right, up in the image
    sun = mapping.direction(*sun_position(when, lat, lon))
    _, right, up = basis(cam)
    toward = np.array([sun @ right, sun @ up])
    assert offset @ toward > 0.5 * np.linalg.norm(offset) * np.linalg.norm(toward)
    # the crescent is brighter than the whole disc's mean by 1 / lit fraction: same energy
    sky = np.median(linear[:4], axis=(0, 1))
    energy = ((linear - sky) * _pixel_solid_angle(cam)[..., None]).sum((0, 1))
    np.testing.assert_allclose(energy, mean * math.pi * radius**2, rtol=0.03)


def test_the_moons_glitter_is_on_the_night_sea(ctx):
    when, lat, lon = CRESCENT
    m = moon_position(when, lat, lon)
    toward = mapping.direction(m.azimuth, -m.elevation)  # its mirror image on the sea
    scene = dated(Scene(), when, lat, lon)
    scene.camera = Camera(
        eye=(0.0, 0.0, 6.0),
        look_at=tuple(np.array([0, 0, 6.0]) + 100 * toward),
        fov_deg=60,
        width=96,
        height=64,
    )
    scene.sky.map_size = 256
    scene.render.pipeline = "modern"
    with Session(scene, ctx) as s:
        glitter = s.frame_linear(debug_view="sun")
        assert s.inputs.sun_radiance is not None and s.inputs.disc_lit_from is not None
    lum = glitter.sum(axis=-1)
    assert lum.max() > 0
    rows, cols = np.nonzero(lum > 0.1 * lum.max())
    assert abs(cols.mean() - 47.5) < 6  # under the moon, in the middle of the view
