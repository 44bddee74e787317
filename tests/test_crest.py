"""Backlit crests (seamirror.water.crest): the chord against a sinusoid's, the per-channel
coefficients against the spectrum, the GLSL twin read back, and the glow in both pipelines'
pixels, off with the fixed water model."""

import dataclasses
import math

import numpy as np
import pytest

from gltwin import evaluate
from seamirror import Camera, Scene, Sea, Session
from seamirror.constants import OPTICS
from seamirror.scene import Sun
from seamirror.sky import atmosphere_tables as bins
from seamirror.water import crest
from seamirror.water.lighting import light_spectrum
from seamirror.water.optics import binned

RNG = np.random.default_rng(16)


@pytest.mark.parametrize("x0", [0.05, 0.3, 0.9, 1.4])
def test_the_chord_is_the_sinusoids(x0):
    # a crest A cos(k x): at x0 its height and slope give back the chord 2 x0 / k
    a, k = 0.8, 0.35
    eta, slope = a * math.cos(x0), -a * k * math.sin(x0)
    assert crest.crest_chord(eta, slope, k) == pytest.approx(2 * x0 / k, rel=1e-9)
    assert crest.crest_chord(-0.1, slope, k) == 0.0  # a trough has no crest to cross
    assert crest.crest_chord(a, 0.0, k) == 0.0  # the very top: nothing to cross


def test_channel_coefficients_follow_the_spectrum():
    sun = np.array([1.0, 0.8, 0.55])
    c_rgb, b_rgb = crest.crest_coefficients(0.1, sun)
    spec = light_spectrum(sun)
    c = binned(crest.attenuation, 0.1)
    for path in (0.5, 2.0, 6.0):
        exact = bins.SPECTRUM_TO_SRGB.T @ (spec * np.exp(-c * path))
        approx = sun * np.exp(-c_rgb * path)
        # exact at the fit's 2 m; measured 2 % (green, blue) elsewhere
        assert approx[1:] == pytest.approx(exact[1:], rel=0.05)
    # red is absorbed within metres, blue-green crosses: the glow's colour
    assert c_rgb[0] > 3 * c_rgb[1] > 3 * c_rgb[2] * 0.9
    b = binned(crest.scattering, 0.1)
    np.testing.assert_allclose(b_rgb, (bins.SPECTRUM_TO_SRGB.T @ (spec * b)) / sun, rtol=1e-9)


def test_scattering_is_the_particles_and_the_water():
    # clear water scatters little: b(440) ~ 0.0054/m of water alone plus b_bp / 0.0183
    lam = np.array([440.0, 550.0])
    b = crest.scattering(1e-6, lam)
    assert b == pytest.approx(0.00288 * (lam / 500.0) ** -4.32, rel=0.02)
    assert crest.scattering(1.0, 550.0) > 10 * crest.scattering(0.01, 550.0)


def _inputs(n):
    eta = RNG.uniform(-0.3, 1.5, n)
    slope = RNG.normal(0.0, 0.35, (n, 2))
    normal = np.c_[-slope, np.ones(n)]
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    el = np.radians(RNG.uniform(2.0, 40.0, n))
    az = RNG.uniform(-0.6, 0.6, n) + math.pi  # the eye looks toward the sun: backlit
    eye = np.c_[np.cos(el) * np.sin(az), np.cos(el) * np.cos(az), np.sin(el)]
    return eta, normal, eye


def test_glsl_twin(ctx):
    n = 512
    eta, normal, eye = _inputs(n)
    sun = np.array([0.05, 0.99, 0.12])
    sun /= np.linalg.norm(sun)
    c_rgb, b_rgb = crest.crest_coefficients(0.1, (1.0, 0.7, 0.4))
    k_p = 0.2
    got = evaluate(
        ctx,
        "return vec4(crest_glow(a.w, b.xyz, vec3(a.xy, sqrt(max(1.0 - dot(a.xy, a.xy), 0.0))),"
        f" u_l, {OPTICS.water_ior!r}), 0.0);",
        np.c_[eye[:, :2], np.zeros(n), eta],
        np.c_[normal, np.zeros(n)],
        uniforms={
            "u_crest": (k_p, crest.CREST.g, 1.0, 0.0),
            "u_crest_c": tuple(c_rgb),
            "u_crest_b": tuple(b_rgb),
            "u_l": tuple(sun),
        },
        prelude="uniform vec3 u_l;",
        includes=("fresnel.glsl", "crest.glsl"),
    )[:, :3]
    want = crest.crest_glow(eta, normal, eye, sun, np.ones(3), c_rgb, b_rgb, k_p)
    lit = want.max(axis=1) > 0
    assert lit.sum() > n // 4 and (~lit).sum() > n // 10  # both sides of every test
    np.testing.assert_allclose(got, want, rtol=2e-3, atol=1e-6 * want.max())


def test_the_glow_peaks_looking_into_the_refracted_sun():
    # a flat crest face: the glow is brightest where the eye's refracted ray meets the sun's
    sun = np.array([0.0, math.cos(0.2), math.sin(0.2)])
    normal = np.array([0.0, 0.0, 1.0])
    els = np.radians(np.linspace(3.0, 80.0, 40))
    eye = np.c_[np.zeros_like(els), -np.cos(els), np.sin(els)]  # looking toward the sun
    glow = crest.crest_glow(
        np.full(40, 0.3), normal, eye, sun, np.ones(3), (0.3, 0.1, 0.05), (0.04, 0.04, 0.04), 0.2
    )[:, 1]
    # the sun refracted into water travels down at acos(cos(0.2) / n) below horizontal
    t_el = math.acos(math.cos(0.2) / OPTICS.water_ior)
    t_eye = np.arccos(np.cos(els) / OPTICS.water_ior)
    assert abs(t_eye[np.argmax(glow)] - t_el) < np.radians(4.0)


def _scene(water: str, pipeline: str) -> Scene:
    s = Scene(
        camera=Camera(eye=(0.0, 0.0, 4.0), look_at=(0.0, 60.0, 0.5), width=96, height=54),
        sea=Sea(wind_speed=12.0, water=water, foam=False),
        sun=Sun(azimuth_deg=0.0, elevation_deg=6.0),
    )
    s.render = dataclasses.replace(s.render, pipeline=pipeline, spp=4)
    return s.validate()


@pytest.mark.parametrize("pipeline", ["modern", "reference"])
def test_backlit_crests_glow_blue_green_and_the_albedo_model_has_none(pipeline, _gl_context):
    with Session(_scene("case1", pipeline)) as s:
        on = s.frame_linear()[..., :3]
        p = s.pipeline
        if pipeline == "modern":
            p.shading["u_crest"] = (*p.shading["u_crest"][:2], 0.0, 0.0)
        else:
            p.tracer.set_crest({"u_crest": (1.0, crest.CREST.g, 0.0, 0.0)})
            p._last = None
        off = s.frame_linear()[..., :3]
    glow = on - off
    assert glow.min() >= -1e-6 * on.max()
    lit = glow[..., 1] > 1e-5
    assert 0.02 < lit.mean() < 0.9  # the crests, not the whole sea
    mean = glow[lit].mean(axis=0)
    assert mean[1] > 2 * mean[0] and mean[2] > 2 * mean[0]  # blue-green
    with Session(_scene("albedo", pipeline)) as s:
        u = s.pipeline.shading if pipeline == "modern" else None
        if u is not None:
            assert u["u_crest"][2] == 0.0
        else:
            assert s.pipeline.tracer.prog["u_crest"].value[2] == 0.0
