"""The circumsolar sky reflected through the facet lobe (shading/circumsolar.py, glint.glsl's
circumsolar_glint): the rings hold what they take from the map, their reflection is the
convolution of the sky with the facets' slope density, the GLSL is its twin, and the sky seen
directly keeps the aureole."""

import math

import numpy as np
import pytest

from seamirror import Camera, RenderSettings, Scene, Sea, Session, Sun
from seamirror.pipelines import modern as modern_pipeline
from seamirror.polar.mapping import direction, texel_directions, texel_solid_angle
from seamirror.shading import circumsolar
from seamirror.shading.glint import facet_slope, lambda_of, sun_lobe

K, N = 0.29, 1024
SUN = direction(0.0, 20.0)


def _aureole_map(amplitude=400.0, sigma_deg=0.8, sky=0.5):
    """A uniform sky with a Gaussian aureole about SUN: irradiance 2 pi sigma^2 A (small
    angles), per-axis variance sigma^2, in every channel."""
    d = texel_directions(N, K)
    ang = np.arccos(np.clip(d @ SUN, -1, 1))
    s = math.radians(sigma_deg)
    lum = sky + amplitude * np.exp(-0.5 * (ang / s) ** 2)
    return np.repeat(lum[..., None], 3, axis=-1).astype(np.float32), s


def test_rings_hold_the_light_they_take_from_the_map():
    radiance, s = _aureole_map()
    rings = circumsolar.circumsolar_rings(radiance, K, SUN)
    omega = texel_solid_angle(N, K)
    taken = ((radiance - rings.radiance)[..., 1].astype(np.float64) * omega).sum()
    assert rings.irradiance[:, 1].sum() == pytest.approx(taken, rel=1e-4)
    assert rings.radiance.min() >= 0.0
    # the Gaussian's closed form: its irradiance and its per-axis variance
    assert rings.irradiance[:, 1].sum() == pytest.approx(2 * math.pi * s * s * 400.0, rel=0.03)
    mean_var = (rings.irradiance[:, 1] * rings.variance).sum() / rings.irradiance[:, 1].sum()
    assert mean_var == pytest.approx(s * s, rel=0.05)
    # the sky outside the cone is the map's own
    far = np.arccos(np.clip(texel_directions(N, K) @ SUN, -1, 1)) > math.radians(8.5)
    assert np.array_equal(rings.radiance[far], radiance[far])
    assert circumsolar.RINGS == 4  # glint.glsl's CIRCUMSOLAR_RINGS


def test_ring_glint_is_the_sky_convolved_with_the_facet_lobe():
    """Each texel of the aureole as a point sun (sun_lobe of a tiny disc, its own exact half
    vector), summed: the rings' first-order Gaussian reflection within 3 %."""
    radiance, _ = _aureole_map(amplitude=400.0, sigma_deg=1.2, sky=0.0)
    rings = circumsolar.circumsolar_rings(radiance, K, SUN)
    d = texel_directions(N, K)
    omega = texel_solid_angle(N, K)
    near = np.arccos(np.clip(d @ SUN, -1, 1)) < math.radians(8.0)
    src, w = d[near], (radiance[..., 1] * omega)[near]
    wind = np.array([0.0, 1.0])
    var, total = np.array([0.004, 0.003]), (0.02, 0.015)
    for tilt in (0.0, 0.05, -0.08):
        eye = direction(180.0, 20.0 + 6 * tilt)  # eye_dir: toward the camera, south
        mean = facet_slope(SUN, eye, wind) + (tilt, 0.5 * tilt)
        want = float(
            (w * sun_lobe(src, eye, wind, mean, var, total, 1e-5, 1.0)).sum()
        )  # solid 1: the texel's irradiance w carries its solid angle
        got = circumsolar.circumsolar_glint(SUN, eye, wind, mean, var, total, rings)[1]
        assert got == pytest.approx(want, rel=0.03)


def test_circumsolar_glint_glsl_twin(ctx):
    from gltwin import evaluate

    radiance, _ = _aureole_map()
    rings = circumsolar.circumsolar_rings(radiance, K, SUN)
    rng = np.random.default_rng(5)
    wind = np.array([0.6, 0.8])
    total = np.array([0.02, 0.015])
    lam = float(lambda_of(SUN, wind, total))
    body = (
        "return vec4(circumsolar_glint(u_L, a.xyz, vec2(0.6, 0.8), b.xy, b.zw, "
        "vec2(0.02, 0.015), u_lambda, 1.333), 0.0);"
    )
    eye = np.array([direction(180.0 + rng.uniform(-8, 8), rng.uniform(12, 28)) for _ in range(64)])
    mean = facet_slope(SUN, eye, wind) + rng.normal(0, 0.05, (64, 2))
    var = rng.uniform(0.002, 0.01, (64, 2))
    got = evaluate(
        ctx,
        body,
        np.c_[eye, np.zeros(64)],
        np.c_[mean, var],
        uniforms={
            "u_L": tuple(SUN),
            "u_lambda": lam,
            "u_ring_irradiance": [tuple(map(float, e)) for e in rings.irradiance],
            "u_ring_variance": [float(v) for v in rings.variance],
        },
        prelude="uniform vec3 u_L; uniform float u_lambda;",
        includes=("glint.glsl",),
    )[:, :3]
    want = circumsolar.circumsolar_glint(SUN, eye, wind, mean, var, total, rings, 1.333)
    np.testing.assert_allclose(got, want, rtol=3e-3, atol=1e-6 * want.max())
    assert want.max() > 0


@pytest.mark.slow
def test_the_sky_seen_directly_keeps_the_aureole(_gl_context, monkeypatch):
    """Looking at a low sun over a wind sea: the sky's pixels are the same with the rings or
    without them; the glitter's core reflects more of the sky with them (the aureole's
    reflection, which the map's mips spread over two to four times the area)."""
    cam = Camera(eye=(0.0, 0.0, 3.0), look_at=(0.0, 100.0, 3.0), fov_deg=30, width=96, height=54)
    scene = Scene(
        camera=cam,
        sun=Sun(azimuth_deg=0.0, elevation_deg=4.0),
        sea=Sea(wind_speed=7.0, foam=False),
        render=RenderSettings(pipeline="modern"),
    )
    with Session(scene, _gl_context) as s:
        with_rings = np.asarray(s.frame_linear(0.5))
        sea = np.asarray(s.frame_linear(0.5, debug_view="normal")).any(axis=-1)
        sun = np.asarray(s.frame_linear(0.5, debug_view="sun"))
    monkeypatch.setattr(
        modern_pipeline, "circumsolar_rings", lambda r, k, d: circumsolar.no_rings(r)
    )
    with Session(scene, _gl_context) as s:
        without = np.asarray(s.frame_linear(0.5))
    sky = ~sea
    assert sky.sum() > 1000 and sea.sum() > 1000
    np.testing.assert_array_equal(with_rings[sky], without[sky])
    core = sea & (sun[..., 1] > 0.1 * sun[sea][:, 1].max())
    assert core.sum() > 50
    assert (with_rings - sun)[core][:, 1].sum() > 1.5 * (without - sun)[core][:, 1].sum()


@pytest.mark.parametrize("sun_el,var", [(4.0, 0.015), (4.0, 0.08), (8.0, 0.015), (25.0, 0.08)])
def test_near_grazing_the_ring_glint_keeps_the_aureoles_light(sun_el, var):
    """Eyes 0.5-4 degrees above the sea, swept across 120 degrees of azimuth about the sun's
    mirror: the rings' reflection summed against each aureole texel as a point sun through the
    same lobe (falling as the angle^-2 from 0.3 to 8 degrees), within 15 %. A ring is wide in
    slope near grazing: the facets that mirror the sun's centre into an eye far off its azimuth
    are steep (F / h_z^4 hundreds of times the mean facet's), those that carry the ring's
    light are not; weighted at the former the sum was 2-50 times the light."""
    sun = direction(0.0, sun_el)
    d = texel_directions(N, K)
    ang = np.arccos(np.clip(d @ sun, -1, 1))
    s = math.radians(1.0)
    lum = np.where(ang < math.radians(8.0), 50.0 * (np.maximum(ang, 0.3 * s) / s) ** -2.0, 0.0)
    radiance = np.repeat(lum[..., None], 3, axis=-1).astype(np.float32)
    rings = circumsolar.circumsolar_rings(radiance, K, sun)
    near = (ang < math.radians(8.0)) & (d[..., 2] > 0.0)
    src, w = d[near], (radiance[..., 1] * texel_solid_angle(N, K))[near]
    wind, v = np.array([0.0, 1.0]), np.array([var, 0.8 * var])
    total = v + 0.007
    for el in (0.5, 1.0, 4.0):
        want = got = 0.0
        for az in np.arange(150.0, 270.0, 2.0):
            eye = direction(az, el)
            mean = np.zeros(2)
            want += float((w * sun_lobe(src, eye, wind, mean, v, total, 1e-5, 1.0)).sum())
            got += float(circumsolar.circumsolar_glint(sun, eye, wind, mean, v, total, rings)[1])
        assert got == pytest.approx(want, rel=0.15)
