"""NumPy twins of the modern pipeline's GLSL (tone map, Smith masking, facet lobe, disc
covariance, footprint and sky filtering, moment codes), compared with values computed on the
GPU; and the twins themselves against independent truth (numerical integrals, Monte Carlo,
the law of reflection)."""

import math

import moderngl
import numpy as np
import pytest

from gltwin import evaluate
from seamirror import Camera
from seamirror.gl.modern import BAND_FILTER
from seamirror.sea.gpu_grid import GridParams, grid_frame, ground, static_grid
from seamirror.sea.mesh import HORIZON_PIXELS, projected_grid
from seamirror.shading.filtering import FILTERING, pixel_footprint, sky_lod
from seamirror.shading.glint import (
    disc_covariance,
    disc_solid_angle,
    facet_slope,
    lambda_of,
    smith_lambda,
    sun_lobe,
)
from seamirror.shading.moments import (
    decode_moments,
    encode_moments,
    mip_chain,
    slope_moments,
    to_wind_frame,
    unresolved_variance,
    world_normal,
)
from seamirror.tonemap import tone_map
from seamirror.vertex.fresnel import fresnel

RNG = np.random.default_rng(7)
GLINT = ("glint.glsl",)


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def test_tonemap_glsl_is_the_numpy_tone_map(ctx):
    x = np.concatenate([np.geomspace(1e-5, 1e3, 200), [0.0, 0.0031308, 0.18, 1.0]])
    a = np.stack([x, x * 0.5, x * 2.0, np.ones_like(x)], -1)
    got = evaluate(
        ctx, "return vec4(tone_map(a.rgb, a.w * 0.6), 1.0);", a, includes=("tonemap.glsl",)
    )[:, :3]
    want = tone_map(a[:, :3], 0.6)
    np.testing.assert_allclose(got, want, atol=2e-6)


def test_smith_lambda_twin_and_closed_form(ctx):
    v = np.concatenate([np.geomspace(1e-3, 5.0, 300)])
    got = evaluate(ctx, "return vec4(smith_lambda(a.x));", np.stack([v] * 4, -1), includes=GLINT)[
        :, 0
    ]
    want = smith_lambda(v)
    np.testing.assert_allclose(got, want, rtol=2e-3, atol=1e-7)


def test_smith_lambda_is_the_masked_slope_integral():
    # independent: Lambda(mu) = E[(q - cot)^+] / cot over 1-D Gaussian slopes q of variance
    # sigma^2, cot = mu / sqrt(1 - mu^2) (Smith 1967), integrated numerically
    sigma = 0.2
    q = np.linspace(-3, 3, 200001)
    p = np.exp(-0.5 * (q / sigma) ** 2) / (sigma * math.sqrt(2 * math.pi))
    for mu in (0.05, 0.2, 0.5, 0.9):
        cot = mu / math.sqrt(1 - mu * mu)
        integral = np.trapezoid(np.clip(q - cot, 0, None) * p, q) / cot
        v = mu / math.sqrt(2 * sigma**2 * (1 - mu * mu))
        assert smith_lambda(np.array(v)) == pytest.approx(integral, rel=1e-3, abs=1e-9)


def test_facet_slope_mirrors_the_sun_into_the_eye():
    sun = unit(RNG.normal(size=(50, 3)) * [1, 1, 0.3] + [0, 0, 0.6])
    eye = unit(RNG.normal(size=(50, 3)) * [1, 1, 0.3] + [0, 0, 0.6])
    wind = unit(np.array([0.3, -0.8]))
    z = facet_slope(sun, eye, wind)
    c = np.array([-wind[1], wind[0]])
    slope = z[:, :1] * wind + z[:, 1:] * c  # back to world dh/dx, dh/dy
    n = unit(np.concatenate([-slope, np.ones((50, 1))], -1))
    reflected = 2 * np.sum(sun * n, -1, keepdims=True) * n - sun
    np.testing.assert_allclose(reflected, eye, atol=1e-12)


def test_disc_covariance_is_the_covariance_over_the_disc():
    # Monte Carlo over a uniform disc of directions around the sun
    radius = math.radians(2.0)  # large, so the sampling noise is well below the disc's spread
    sun = unit(np.array([0.2, 0.9, 0.35]))
    eye = unit(np.array([-0.1, -0.95, 0.2]))
    wind = np.array([0.0, 1.0])
    e1 = unit(np.cross(sun, [0, 0, 1.0]))
    e2 = np.cross(sun, e1)
    r = radius * np.sqrt(RNG.random(200000))
    a = 2 * math.pi * RNG.random(200000)
    dirs = unit(sun + (r * np.cos(a))[:, None] * e1 + (r * np.sin(a))[:, None] * e2)
    z = facet_slope(dirs, np.broadcast_to(eye, dirs.shape), wind)
    cov = np.cov(z.T)
    want = disc_covariance(sun, eye, wind, radius)
    np.testing.assert_allclose(
        want, [cov[0, 0], cov[0, 1], cov[1, 1]], rtol=0.03, atol=0.03 * cov[0, 0]
    )


def _glint_inputs(n=40):
    sun = unit(RNG.normal(size=(n, 3)) * [1, 1, 0.4] + [0, 0, 0.5])
    sun[:, 2] = np.abs(sun[:, 2]) + 0.02
    eye = unit(RNG.normal(size=(n, 3)) * [1, 1, 0.4] + [0, 0, 0.5])
    eye[:, 2] = np.abs(eye[:, 2]) + 0.02
    sun, eye = unit(sun), unit(eye)
    mean = RNG.normal(size=(n, 2)) * 0.05
    var = RNG.uniform(0.002, 0.03, size=(n, 2))
    return sun, eye, mean, var


def test_sun_lobe_twin(ctx):
    sun, eye, _, var = _glint_inputs()
    wind = unit(np.array([-0.34, -0.94]))
    # resolved slopes near the mirroring facet, so the values are the lobe, not its tails
    mean = facet_slope(sun, eye, wind) + RNG.normal(size=(len(sun), 2)) * np.sqrt(var)
    total = (0.022, 0.017)
    radius = math.radians(0.2665)
    solid = disc_solid_angle(radius)
    body = (
        f"return vec4(sun_lobe(a.xyz, b.xyz, vec2({wind[0]}, {wind[1]}), vec2(a.w, b.w), "
        f"u_var, vec2({total[0]}, {total[1]}), u_lambda_sun, {radius}, {solid}, 1.333));"
    )
    lambda_sun = lambda_of(sun, wind, np.broadcast_to(total, var.shape))
    got = np.array(
        [
            evaluate(
                ctx,
                body,
                np.c_[sun[i : i + 1], mean[i : i + 1, :1]],
                np.c_[eye[i : i + 1], mean[i : i + 1, 1:]],
                uniforms={"u_var": tuple(var[i]), "u_lambda_sun": lambda_sun[i]},
                prelude="uniform vec2 u_var; uniform float u_lambda_sun;",
                includes=GLINT,
            )[0, 0]
            for i in range(40)
        ]
    )
    want = sun_lobe(sun[:40], eye[:40], wind, mean[:40], var[:40], total, radius, solid)
    np.testing.assert_allclose(got, want, rtol=2e-3)
    assert want.min() > 1e-6 * want.max()


@pytest.mark.slow
def test_sun_lobe_integrates_to_the_fresnel_weighted_irradiance():
    # independent check of the Jacobian 1 / (4 E_z h_z^4): the power a unit area reflects,
    # the integral of L E_z over eye directions, is F times the irradiance E_sun cos(theta_sun)
    # (a narrow lobe around the mirror direction, masking negligible)
    sun = unit(np.array([0.0, 0.3, 1.0]))
    var = np.array([1e-3, 1e-3])
    n = 801
    th = np.linspace(0, 0.6, n)
    ph = np.linspace(-math.pi, math.pi, n)
    t, p = np.meshgrid(th, ph)
    eye = np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], -1)
    mirror = np.array([-sun[0], -sun[1], sun[2]])
    eye = eye @ _rotation_to(mirror).T
    lobe = sun_lobe(
        np.broadcast_to(sun, eye.shape),
        eye,
        np.array([1.0, 0.0]),
        np.zeros(2),
        np.broadcast_to(var, eye.shape[:-1] + (2,)),
        (1e-9, 1e-9),
        0.0,
        1.0,
    )
    integrand = lobe * eye[..., 2] * np.sin(t)
    total = np.trapezoid(np.trapezoid(integrand, th, axis=1), ph)
    assert total == pytest.approx(fresnel(sun[2]) * sun[2], rel=0.01)


def _rotation_to(z):
    """A rotation taking +Z to unit vector z."""
    z = unit(z)
    x = unit(np.cross([0.0, 1.0, 0.0], z)) if abs(z[1]) < 0.9 else unit(np.cross([1.0, 0, 0], z))
    y = np.cross(z, x)
    return np.stack([x, y, z], -1)


def test_footprint_and_sky_lod_twins(ctx):
    r = np.geomspace(0.5, 1e5, 64)
    vz = -np.geomspace(1e-5, 1.0, 64)
    var = RNG.uniform(0.0, 0.05, size=(64, 2))
    var[:4] = 0.0  # a mirror: the pixel's own angle alone
    a = np.c_[r, vz, var]
    got = evaluate(
        ctx,
        "return vec4(pixel_footprint(a.x, a.y, 0.0012), "
        "sky_lod(a.zw, 0.29, 1024.0, 0.0012), sky_grad(a.zw, 0.29, 0.0012), 0.0);",
        a,
        includes=("filtering.glsl",),
    )
    np.testing.assert_allclose(got[:, 0], pixel_footprint(r, vz, 0.0012), rtol=1e-5)
    lod = sky_lod(var, 0.29, 1024, 0.0012)
    np.testing.assert_allclose(got[:, 1], lod, atol=1e-4)
    # the shader's gradient form: 2^lod texels of a 1024-texel map where the level is above 0
    up = lod > 0
    assert up.sum() > 40
    np.testing.assert_allclose(got[up, 2], 2.0 ** lod[up] / 1024, rtol=1e-4)


def test_sky_lod_box_has_the_reflected_spread_variance():
    # a box of 2^lod texels (4^lod / 12) and the bilinear tent of that level (4^lod / 6): their
    # variance 4^lod / 4 texels^2 equals the spread of the reflected angle (2 sigma per slope
    # sigma), in texels of angle 1 / (k n)
    var = np.array([[0.004, 0.002]])
    lod = sky_lod(var, 0.29, 1024, 0.0)[0]
    spread = 4 * var.mean() * (0.29 * 1024) ** 2
    assert 4**lod / 12 + 4**lod / 6 == pytest.approx(spread, rel=1e-9)


@pytest.mark.parametrize("level", [2, 3, 4])
def test_sky_grad_spreads_the_sky_as_the_reflected_rays_do(ctx, level):
    # the GPU's own filter, measured: bright texels of a mipmapped map, one at each offset
    # within a block of the level, read the way modern_shade.glsl reads the sky (textureGrad
    # with sky_grad, the map's filter) at sample points all around; the response's variance
    # along s about the texel, over the offsets, in texels^2, is the reflected rays' angular
    # variance 2 (var_u + var_c) (k n)^2 the slopes ask for
    n, k, b = 512, 0.29, 2**level
    img = np.zeros((n, n, 4), np.float32)
    texels = [(64 * (o % 4) + 96 + o, 64 * (o // 4) + 96) for o in range(b)]
    for tx, ty in texels:
        img[ty, tx] = 1.0
    tex = ctx.texture((n, n), 4, img.tobytes(), dtype="f4")
    tex.build_mipmaps()
    tex.filter = BAND_FILTER
    tex.use(9)
    # slope variances whose level is exactly `level` (the nearest-level filter's own choice)
    ang2 = 4.0**level / FILTERING.sky_spread / (k * n) ** 2
    var = ang2 / 4.0
    off = np.arange(-2.0 * b, 2.0 * b, b / 32.0) + b / 64.0
    x, y = (v.ravel() for v in np.meshgrid(off, off))
    uv = np.concatenate([np.c_[tx + 0.5 + x, ty + 0.5 + y] for tx, ty in texels]) / n
    got = evaluate(
        ctx,
        f"float g = sky_grad(vec2({var!r}), {k!r}, 0.0);"
        "return textureGrad(u_map, a.xy, vec2(g, 0.0), vec2(0.0, g));",
        np.c_[uv, np.zeros((len(uv), 2))],
        uniforms={"u_map": 9},
        prelude="uniform sampler2D u_map;",
        includes=("filtering.glsl",),
    )[:, 0].reshape(b, -1)
    tex.release()
    w = got / got.sum(axis=1, keepdims=True)
    measured = (w * x * x).sum(axis=1).mean()
    # a discrete box of B texels has (B^2 - 1) / 12, 1/12 texel^2 under the continuous one
    assert measured == pytest.approx(ang2 * (k * n) ** 2 - 1.0 / 12.0, rel=0.03)


def test_moment_codes_filtered_on_the_gpu_decode_to_the_box_means(ctx):
    # an 8-bit moment texture with CPU mip levels, read back by textureLod at texel centres of
    # each level: the shader's decoding equals the NumPy box means within the codes' rounding
    n, scale = 32, np.array([0.2, 0.15])
    hx, hy = RNG.normal(0, 0.04, (n, n)), RNG.normal(0, 0.03, (n, n))
    wind = unit(np.array([0.6, 0.8]))
    levels = mip_chain(slope_moments(hx, hy, wind))
    tex = ctx.texture((n, n), 4)
    tex.build_mipmaps()
    for i, level in enumerate(levels):
        tex.write(encode_moments(level, scale).tobytes(), level=i)
    tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
    tex.use(0)
    for lv in (0, 2, 4):
        m = n >> lv
        j, i = np.mgrid[0:m, 0:m]
        uv = np.c_[
            (i.ravel() + 0.5) / m, (j.ravel() + 0.5) / m, np.full(m * m, lv), np.zeros(m * m)
        ]
        got = evaluate(
            ctx,
            "return textureLod(u_tex, a.xy, a.z);",
            uv,
            uniforms={"u_tex": 0},
            prelude="uniform sampler2D u_tex;",
            includes=(),
        )
        decoded = decode_moments(got, scale)
        want = levels[lv].reshape(-1, 4)
        np.testing.assert_allclose(decoded[:, :2], want[:, :2], atol=scale.max() / 127)
        np.testing.assert_allclose(decoded[:, 2:], want[:, 2:], atol=scale.max() ** 2 / 255)
    tex.release()


def test_unresolved_variance_of_box_means_is_what_the_mean_loses():
    # LEAN's identity: at any level, mean(s^2) = mean over the level of (E[s]^2 + Var)
    hx, hy = RNG.normal(0, 0.05, (64, 64)), RNG.normal(0, 0.02, (64, 64))
    wind = unit(np.array([1.0, 2.0]))
    levels = mip_chain(slope_moments(hx, hy, wind))
    total = levels[0][..., 2:].mean(axis=(0, 1))
    for level in levels:
        resolved = (level[..., :2] ** 2).mean(axis=(0, 1))
        assert resolved + unresolved_variance(level).mean(axis=(0, 1)) == pytest.approx(
            total, rel=1e-5
        )
    assert unresolved_variance(levels[0]).max() < 1e-8  # a single texel resolves its slope


SHADE = """
#define VIEW 0
#define BANDS 0
#define MIRROR 0
#include "modern_shade.glsl"
"""


def test_band_decoding_and_the_world_normal_twins(ctx):
    wind = unit(np.array([-0.34, -0.94]))
    codes = RNG.integers(0, 256, size=(64, 4))
    scale = np.array([0.21, 0.13])
    texel = codes / 255.0
    got = evaluate(
        ctx,
        "Slopes s; s.mean = vec2(0.0); s.var = vec2(0.0); "
        "add_band(s, a, vec2(0.21, 0.13)); "
        "return vec4(s.mean, s.var);",
        texel,
        prelude=SHADE,
        includes=(),
        uniforms={},
    )
    m = decode_moments(texel, scale)
    np.testing.assert_allclose(got[:, :2], m[:, :2], atol=1e-6)
    np.testing.assert_allclose(got[:, 2:], unresolved_variance(m), atol=1e-6)
    mean = RNG.normal(size=(64, 4)) * 0.2
    n = evaluate(
        ctx,
        "return vec4(world_normal(a.xy), 0.0);",
        mean,
        prelude=SHADE,
        includes=(),
        uniforms={"u_wind": tuple(wind)},
    )[:, :3]
    np.testing.assert_allclose(n, world_normal(mean[:, :2], wind), atol=1e-6)


def test_world_normal_inverts_the_wind_frame():
    hx, hy = RNG.normal(size=100) * 0.1, RNG.normal(size=100) * 0.1
    wind = unit(np.array([0.8, -0.6]))
    su, sc = to_wind_frame(hx, hy, wind)
    n = world_normal(np.stack([su, sc], -1), wind)
    want = unit(np.stack([-hx, -hy, np.ones_like(hx)], -1))
    np.testing.assert_allclose(n, want, atol=1e-12)
    # and the frame is right-handed: across = downwind turned 90 degrees anticlockwise
    assert to_wind_frame(np.array(-wind[1]), np.array(wind[0]), wind)[1] == pytest.approx(1.0)


def test_gpu_grid_twin_is_the_cpu_projected_grid():
    # the shader's grid (twin: gpu_grid.ground) reaches the same rest points as the CPU's
    # projected grid when it ends where that one does (static grid coordinates are float32)
    cam = Camera(
        eye=(3.0, -2.0, 7.0), look_at=(40.0, 300.0, -5.0), fov_deg=55, width=320, height=180
    )
    frame = grid_frame(cam, 1.5, GridParams(gap_px=HORIZON_PIXELS))
    want = projected_grid(cam, 24, 16, 1.5).rest_xy
    got = ground(frame, cam.eye, static_grid(24, 16))
    np.testing.assert_allclose(got, want, rtol=2e-5, atol=1e-5)


def test_moment_codes_round_to_the_nearest_code():
    # codes 128 + 127 s / S for slopes and 255 s^2 / S^2 for squares, rounded to nearest:
    # fractions .4 go down, .6 go up (truncation would drop both), zero slope is 128 exactly
    scale = np.array([0.2, 0.1])
    frac = np.array([[0.4, -0.6, 3.4, 7.6], [5.6, 2.4, 250.6, 0.4], [0.0, 0.0, 0.0, 0.0]])
    gain = np.array([127 / 0.2, 127 / 0.1, 255 / 0.04, 255 / 0.01])
    codes = encode_moments(frac / gain, scale)
    want = [[128, 127, 3, 8], [134, 130, 251, 0], [128, 128, 0, 0]]
    np.testing.assert_array_equal(codes, want)
