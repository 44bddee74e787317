"""The two-scale glint (shading/two_scale.py, two_scale.glsl): the GLSL against its NumPy twin;
the twin against a numerical integral over the patch slopes (two_scale_truth.py) and its
closed-form limits (one scale: Cox-Munk with Smith; no filtered slopes: Smith in the resolved
patch's frame)."""

import math

import numpy as np

from gltwin import evaluate
from seamirror.polar.mapping import direction
from seamirror.shading.glint import disc_solid_angle, facet_slope, lambda_of, smith_lambda
from seamirror.shading.glint import sun_lobe as one_scale_lobe
from seamirror.shading.two_scale import (
    lambda_fit,
    patch_lambda,
    two_scale_lobe,
    two_scale_shadowing,
    wind_slope_normal,
)
from seamirror.vertex.fresnel import fresnel
from two_scale_truth import integral_shadowing

RNG = np.random.default_rng(11)
WIND = np.array([0.342, 0.9397]) / np.hypot(0.342, 0.9397)
RES = np.array([0.0104, 0.0085])  # a 7 m/s sea's ripples (along, across the wind)
TOTAL = np.array([0.0219, 0.0169])  # and its whole slope variance
RADIUS = math.radians(0.2665)


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def eye_at(az_deg: float, dip_deg: float) -> np.ndarray:
    """The direction back to the eye from a sea point seen at azimuth az, dip below horizontal."""
    a, d = math.radians(az_deg), math.radians(dip_deg)
    return np.array([-math.sin(a) * math.cos(d), -math.cos(a) * math.cos(d), math.sin(d)])


def test_the_sigma_points_follow_the_integral_over_the_patch_slopes():
    # a low sun ahead (the hard case: it grazes the wave faces that mirror it), the eye in its
    # glitter from the horizon's last degree up to 45 degrees down; and a high sun
    for sun_el, dips in ((8.0, (0.25, 1.0, 3.0, 8.0, 20.0, 45.0)), (40.0, (5.0, 20.0, 60.0))):
        sun = direction(8.0, sun_el)
        for dip in dips:
            eye = eye_at(8.0, dip)
            for mean in (np.zeros(2), np.array([0.03, -0.02])):
                got = float(two_scale_shadowing(sun, eye, WIND, mean, TOTAL, RES))
                want = integral_shadowing(sun, eye, WIND, mean, TOTAL, RES)
                # five points for a factor that falls to a few % at grazing: within 25 % in the
                # horizon's last degrees (measured: 23 % high at 0.25 deg), 7 % beyond
                tol = 0.25 if dip < 2.0 else 0.07
                assert abs(got / want - 1) < tol, (sun_el, dip, mean, got, want)


def test_no_filtered_slopes_is_smith_in_the_resolved_patchs_frame():
    # var = residual: the patch is the resolved one; the closed form at its normal
    sun, eye = direction(30.0, 12.0), eye_at(20.0, 6.0)
    mean = np.array([0.05, -0.03])
    n = wind_slope_normal(mean, WIND)
    want = 1.0 / (
        1.0 + patch_lambda(n @ eye, eye, WIND, RES) + patch_lambda(n @ sun, sun, WIND, RES)
    )
    got = two_scale_shadowing(sun, eye, WIND, mean, RES, RES)
    assert abs(float(got) / float(want) - 1) < 1e-9
    # and the patch frame matters: the mean plane's cosines give another factor
    flat = 1.0 / (1.0 + lambda_of(eye, WIND, RES) + lambda_of(sun, WIND, RES))
    assert abs(float(got) / float(flat) - 1) > 0.02


def test_one_scale_limit_is_cox_munk_with_smith():
    # all the slopes are ripples on a level mean: the lobe is shading.glint's, but for the
    # rational fit of Lambda (1 + Lambda within 0.3 % of the exact: checked below)
    sun = direction(10.0, 25.0)
    eye = unit(np.array([[-0.1, -0.9, 0.2], [0.05, -0.95, 0.05], [0.3, -0.6, 0.7]]))
    solid = disc_solid_angle(RADIUS)
    got = two_scale_lobe(sun, eye, WIND, np.zeros(2), TOTAL, TOTAL, RADIUS, solid)
    want = one_scale_lobe(sun, eye, WIND, np.zeros(2), TOTAL, TOTAL, RADIUS, solid)
    np.testing.assert_allclose(got, want, rtol=6e-3)
    v = np.geomspace(1e-3, 4.0, 500)
    np.testing.assert_allclose(1 + lambda_fit(v), 1 + smith_lambda(v), rtol=3.5e-3)


def test_the_lobe_is_the_glint_formula_with_the_patchs_area():
    sun, eye = direction(20.0, 30.0), eye_at(15.0, 20.0)
    mean = np.array([0.04, 0.02])
    h = unit(sun + eye)
    d = facet_slope(sun, eye, WIND) - mean
    v = TOTAL  # the disc's own covariance is ~1e-6: below the test's tolerance
    p = math.exp(-0.5 * float(d * d @ (1 / v))) / (2 * math.pi * math.sqrt(v[0] * v[1]))
    solid = disc_solid_angle(RADIUS)
    shadow = float(two_scale_shadowing(sun, eye, WIND, mean, TOTAL, RES))
    n = wind_slope_normal(mean, WIND)  # the patch's radiance: over its projected area
    want = solid * float(fresnel(h @ sun)) * p * shadow / (4 * (eye @ n / n[2]) * h[2] ** 4)
    got = float(two_scale_lobe(sun, eye, WIND, mean, TOTAL, RES, RADIUS, solid))
    assert abs(got / want - 1) < 1e-3


def test_two_scale_glsl_is_its_numpy_twin(ctx):
    n = 40
    sun = unit(RNG.normal(size=(n, 3)) * [1, 1, 0.3] + [0, 0, 0.3])
    sun[:, 2] = np.abs(sun[:, 2]) + 0.02
    eye = unit(RNG.normal(size=(n, 3)) * [1, 1, 0.3] + [0, 0, 0.3])
    eye[:, 2] = np.abs(eye[:, 2]) + 0.02
    sun, eye = unit(sun), unit(eye)
    var = RNG.uniform(0.004, 0.03, size=(n, 2))
    res = var * RNG.uniform(0.2, 0.9, size=(n, 2))
    # resolved slopes near the mirroring facet, so the values are the lobe, not its tails
    mean = facet_slope(sun, eye, WIND) + RNG.normal(size=(n, 2)) * np.sqrt(var) * 0.5
    solid = disc_solid_angle(RADIUS)
    body = (
        f"vec2 w = vec2({WIND[0]}, {WIND[1]});"
        "float s = two_scale_shadowing(a.xyz, b.xyz, w, vec2(a.w, b.w), u_var, u_res);"
        "return vec4(two_scale_lobe(a.xyz, b.xyz, w, vec2(a.w, b.w), u_var, s, "
        f"{RADIUS}, {solid}, 1.333), s, 0.0, 0.0);"
    )
    got = np.array(
        [
            evaluate(
                ctx,
                body,
                np.c_[sun[i : i + 1], mean[i : i + 1, :1]],
                np.c_[eye[i : i + 1], mean[i : i + 1, 1:]],
                uniforms={"u_var": tuple(var[i]), "u_res": tuple(res[i])},
                prelude="uniform vec2 u_var; uniform vec2 u_res;",
                includes=("two_scale.glsl",),
            )[0]
            for i in range(n)
        ]
    )
    lobe = two_scale_lobe(sun, eye, WIND, mean, var, res, RADIUS, solid)
    shadow = two_scale_shadowing(sun, eye, WIND, mean, var, res)
    np.testing.assert_allclose(got[:, 1], shadow, rtol=2e-3, atol=1e-6)
    np.testing.assert_allclose(got[:, 0], lobe, rtol=3e-3, atol=1e-6 * lobe.max())
    assert (shadow > 0).sum() > n // 2
