"""The sun's disc in the display image: the bright sky around it (the aureole) rolls off with
its hue held below the disc's shoulder, so the disc is the brightest, distinct thing in the
sky. The roll-off's closed-form properties, its GLSL twin evaluated on the GPU, the sky's
pixels read back against the NumPy twin, and the default image measured from its pixels."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gltwin import evaluate
from seamirror import Camera, Scene, Session
from seamirror.camera import pixel_rays
from seamirror.polar import mapping
from seamirror.shading.disc import DISC, sky_display
from seamirror.tonemap import hue_hold, srgb_decode, to_uint8, tone_map

LUMA = np.array([0.2126, 0.7152, 0.0722])
KNEE, CEIL = 0.5, 1.0


def _grid() -> np.ndarray:
    rng = np.random.default_rng(7)
    peak = np.geomspace(1e-3, 1e5, 400)
    hue = rng.uniform(0.05, 1.0, (400, 3))
    hue[np.arange(400), rng.integers(0, 3, 400)] = 1.0
    return peak[:, None] * hue


def test_the_roll_off_is_continuous_monotonic_and_holds_the_hue():
    x = _grid()
    y = hue_hold(x, KNEE, CEIL)
    m, h = x.max(-1), y.max(-1)
    below = m <= KNEE
    np.testing.assert_array_equal(y[below], x[below])  # the dim sky untouched
    # the hue: every channel scaled by one factor
    np.testing.assert_allclose(y / h[:, None], x / m[:, None], rtol=1e-12)
    assert np.all(np.diff(h) >= 0.0) and np.all(h < CEIL)  # rises, never reaches the ceiling
    # C1 at the knee: value and slope 1 there (a sky's gradient keeps no kink)
    eps = 1e-6
    k = np.array([[KNEE * (1 + eps), 0.2, 0.1]])
    assert hue_hold(k, KNEE, CEIL)[0, 0] == pytest.approx(KNEE * (1 + eps), rel=1e-11)
    # far above, the closed form: h -> ceiling - (ceiling - knee) / (1 + v)
    v = math.log(1e4 / KNEE) * KNEE / (CEIL - KNEE)
    far = hue_hold(np.array([[1e4, 0.0, 0.0]]), KNEE, CEIL)[0, 0]
    assert far == pytest.approx(CEIL - (CEIL - KNEE) / (1 + v), rel=1e-12)
    # homogeneous: applied before exposure with the knee and ceiling divided by it
    e = 0.37
    np.testing.assert_allclose(hue_hold(x * e, KNEE, CEIL), e * hue_hold(x, KNEE / e, CEIL / e))
    # the sky's ceiling lies under the disc's shoulder: the held disc outshines any held sky
    assert DISC.sky_knee < DISC.sky_ceiling < DISC.shoulder


def test_the_glsl_roll_off_is_the_numpy_twin(ctx):
    x = _grid()
    a = np.hstack([x, np.zeros((len(x), 1))])
    b = np.tile([KNEE, CEIL, 0.0, 0.0], (len(x), 1))
    got = evaluate(
        ctx, "return vec4(hue_hold(a.xyz, b.xy), 0.0);", a, b, includes=("tonemap.glsl",)
    )
    np.testing.assert_allclose(got[:, :3], hue_hold(x, KNEE, CEIL), rtol=2e-5, atol=1e-9)
    off = evaluate(
        ctx, "return vec4(hue_hold(a.xyz, vec2(0.0)), 0.0);", a, includes=("tonemap.glsl",)
    )
    np.testing.assert_allclose(off[:, :3], x, rtol=1e-6)


def _near_sun(width: int = 96) -> Scene:
    sc = Scene()
    sc.render.pipeline = "modern"
    sc.sky.map_size = 512
    sun = mapping.direction(sc.sun.azimuth_deg, sc.sun.elevation_deg)
    eye = np.array([0.0, 0.0, 6.0])
    sc.camera = Camera(
        eye=tuple(eye), look_at=tuple(eye + 100 * sun), fov_deg=12.0, width=width, height=width
    )
    sc.sky.exposure = 11.0  # the default image's metered EV, fixed: the aureole passes the knee
    return sc


def test_the_sky_pixels_are_the_numpy_twin_of_the_held_tone_curve(ctx):
    with Session(_near_sun(), ctx) as s:
        shown = s.frame()[..., :3].astype(int)
        lin = s.frame_linear().astype(np.float64)
        cam, env, e = s.camera, s.inputs.env, s.inputs.exposure
    angle = np.arccos(np.clip(pixel_rays(cam) @ env.sun_direction, -1, 1))
    sky = angle > 1.5 * math.radians(0.27)  # off the disc and its antialiased edge
    want = to_uint8(tone_map(sky_display(lin, e), e)).astype(int)
    held = (lin * e).max(-1) > DISC.sky_knee
    assert held[sky].mean() > 0.9  # the view is the aureole: the roll-off is what is tested
    assert np.abs(shown[sky] - want[sky]).max() <= 1
    # without the hold the same pixels would clip white
    assert np.mean(to_uint8(tone_map(lin, e))[sky & held].min(-1) >= 254) > 0.05


def _display_luminance(rgb: np.ndarray) -> np.ndarray:
    return srgb_decode(np.asarray(rgb, float) / 255.0) @ LUMA


@pytest.mark.slow
def test_the_disc_is_the_distinct_brightest_thing_in_the_default_sky(ctx):
    with Session(Scene(), ctx) as s:
        img = s.frame()[..., :3].astype(int)
        cam, env = s.camera, s.inputs.env
    rays = pixel_rays(cam)
    angle = np.arccos(np.clip(rays @ env.sun_direction, -1, 1))
    r = math.radians(0.2666)  # the sun's angular radius
    pixel = math.radians(cam.fov_deg) / cam.height
    disc = img[angle < r - pixel]
    ring = img[(angle > r + pixel) & (angle < 2 * r)]  # 1-2 disc radii out, off the edge
    assert len(disc) >= 20 and len(ring) >= 40
    # contrast: the disc's display luminance 1.15x the ring's brightest (0.86x with the
    # aureole's core clipped white), every channel above it
    assert _display_luminance(disc).min() > 1.15 * _display_luminance(ring).max()
    assert np.all(disc.min(axis=0) > ring.max(axis=0))
    # hue: the ring keeps the aureole's warm hue (not the clipped white of a burnt core)
    assert np.all(ring[:, 0] - ring[:, 2] > 25)
    # and nothing else in the sky is as bright as the disc
    sky = (rays[..., 2] > 0.0) & (angle > r + pixel)
    assert _display_luminance(img[sky]).max() < _display_luminance(disc).min()


def test_the_reference_display_holds_the_sky_and_the_disc_as_modern_does(ctx):
    sc = _near_sun(width=64)
    sc.render.pipeline, sc.render.spp = "reference", 4
    with Session(sc, ctx) as s:
        shown = s.frame()[..., :3].astype(int)
        lin = s.frame_linear().astype(np.float64)
        cam, env, e = s.camera, s.inputs.env, s.inputs.exposure
    angle = np.arccos(np.clip(pixel_rays(cam) @ env.sun_direction, -1, 1))
    r = math.radians(0.2666)
    sky = angle > r + math.radians(cam.fov_deg) / cam.height  # off the disc and its edge
    want = to_uint8(tone_map(sky_display(lin, e), e)).astype(int)
    assert np.abs(shown[sky] - want[sky]).max() <= 1
    assert shown[sky].min(-1).max() < 254  # no clipped white core
    # the disc's centre held at the shoulder, with its hue: brighter than all the sky around
    disc = shown[angle < 0.5 * r]
    x = lin[angle < 0.5 * r].mean(axis=0) * e
    held = to_uint8(tone_map(x * (DISC.shoulder / x.max()))).astype(int)
    assert len(disc) and np.abs(disc - held).max() <= 2
    assert _display_luminance(disc).min() > 1.15 * _display_luminance(shown[sky]).max()
