"""Fresnel averaged over unresolved facets (shading/facets.py, facets.glsl) against a Monte
Carlo of visible facets, Smith's masking identity, and the GLSL read back."""

import moderngl
import numpy as np
import pytest

from gltwin import evaluate
from seamirror.shading import facets
from seamirror.shading.glint import smith_lambda
from seamirror.vertex.fresnel import fresnel


def monte_carlo(mu: float, sigma: float, n: int = 400_000, seed: int = 3):
    """E[F], z_F and the mean projected area over n facets of Gaussian slopes (sigma per axis)
    about N = z, the eye at cosine mu in the x-z plane: each facet seen in proportion to
    max(0, E.(z_a, z_c, 1))."""
    rng = np.random.default_rng(seed)
    z = rng.normal(0.0, sigma, (n, 2))
    e = np.array([np.sqrt(1 - mu * mu), 0.0, mu])
    m = np.concatenate([z, np.ones((n, 1))], axis=1)
    proj = np.maximum(m @ e, 0.0)
    cos_i = (m @ e) / np.linalg.norm(m, axis=1)
    f = fresnel(np.clip(cos_i, 0, 1))
    ef = (f * proj).sum() / proj.sum()
    return ef, (f * proj * z[:, 0]).sum() / (f * proj).sum(), proj.mean()


@pytest.mark.parametrize(
    "mu,sigma", [(0.02, 0.1), (0.05, 0.2), (0.1, 0.05), (0.3, 0.3), (0.7, 0.15), (1.0, 0.2)]
)
def test_the_average_is_the_visible_facets_mean(mu, sigma):
    ef, zf = facets.facet_average(mu, sigma)
    mc_ef, mc_zf, area = monte_carlo(mu, sigma)
    assert float(ef) == pytest.approx(mc_ef, rel=0.01)
    assert float(zf) == pytest.approx(mc_zf, abs=0.01 * sigma + 2e-4)
    # Smith: the eye sees mu (1 + Lambda) of projected area per unit of mean surface
    v = mu / np.sqrt(2 * sigma**2 * max(1 - mu * mu, 1e-12))
    assert area == pytest.approx(mu * (1 + float(smith_lambda(v))), rel=0.01)


def test_near_the_horizon_the_facets_reflect_far_less_than_the_mean_normal():
    # 1 degree above grazing, a 7 m/s sea's unresolved slopes (sigma ~0.1): F at the mean normal
    # is ~0.9, the facets the eye sees average well under half of it
    mu = np.sin(np.radians(1.0))
    ef, zf = facets.facet_average(mu, 0.1)
    assert fresnel(mu) > 0.85
    assert 0.3 < float(ef) < 0.5
    assert float(zf) > 0.0  # the facets tilted toward the eye dominate
    # a mirror keeps its Fresnel exactly; steep views hardly change
    assert facets.facet_average(mu, 0.0)[0] == pytest.approx(fresnel(mu), rel=1e-12)
    assert float(facets.facet_average(1.0, 0.1)[0]) == pytest.approx(fresnel(1.0), rel=0.02)


def test_the_table_reads_back_the_average():
    rng = np.random.default_rng(5)
    mu = rng.uniform(0.0, 1.0, 200) ** 2
    sigma = rng.uniform(0.0, 0.5, 200)
    ratio, zf = facets.facet_lookup(mu, sigma**2)
    ef, want_z = facets.facet_average(mu, sigma)
    assert ratio * fresnel(mu) == pytest.approx(ef, rel=0.02, abs=1e-3)
    assert zf == pytest.approx(want_z, abs=0.01)
    # exactly 1 and 0 on a mirror (the calm sea's exact Fresnel)
    r0, z0 = facets.facet_lookup(mu, np.zeros_like(mu))
    assert np.all(np.abs(r0 - 1.0) < 1e-6) and np.all(np.abs(z0) < 1e-6)


def test_glsl_twins(ctx):
    table = facets.facet_table()
    tex = ctx.texture(table.shape[1::-1], 2, table.tobytes(), dtype="f4")
    tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
    tex.repeat_x = tex.repeat_y = False
    tex.use(0)
    rng = np.random.default_rng(7)
    n = 512
    mu = rng.uniform(0.0, 1.0, n)
    var = rng.uniform(0.0, 0.4, n) ** 2
    a = np.stack([mu, var, np.zeros(n), np.zeros(n)], axis=1)
    try:
        got = evaluate(
            ctx, "return vec4(facet_fresnel(a.x, a.y), 0.0, 0.0);", a, includes=("facets.glsl",)
        )
        want = np.stack(facets.facet_lookup(mu, var), axis=1)
        assert got[:, :2] == pytest.approx(want, abs=2e-3)
        # the view's slope variance from per-axis variances in the wind frame, and the facet
        # normal tilted toward the eye
        e = rng.normal(size=(n, 3))
        e[:, 2] = np.abs(e[:, 2])
        e /= np.linalg.norm(e, axis=1, keepdims=True)
        wind = np.array([0.6, 0.8])
        v2 = rng.uniform(0.001, 0.05, (n, 2))
        b = np.concatenate([v2, np.zeros((n, 2))], axis=1)
        body = (
            "return vec4(view_variance(a.xyz, vec2(0.6, 0.8), b.xy),"
            " facet_normal(vec3(0.0, 0.0, 1.0), a.xyz, 0.1).xyz);"
        )
        got = evaluate(
            ctx, body, np.concatenate([e, np.zeros((n, 1))], 1), b, includes=("facets.glsl",)
        )
        az = e[:, :2] / np.linalg.norm(e[:, :2], axis=1, keepdims=True)
        w = np.stack([az @ wind, az @ np.array([-wind[1], wind[0]])], axis=1)
        assert got[:, 0] == pytest.approx((w * w * v2).sum(1), rel=1e-4)
        tilt = np.concatenate([0.1 * az, np.ones((n, 1))], axis=1)
        tilt /= np.linalg.norm(tilt, axis=1, keepdims=True)
        assert got[:, 1:4] == pytest.approx(tilt, abs=1e-5)
    finally:
        tex.release()


def wind_scene(facets_on: bool, pipeline: str = "modern"):
    from seamirror import RenderSettings, Scene, Sea

    scene = Scene(
        sea=Sea(facet_fresnel=facets_on, foam=False), render=RenderSettings(pipeline=pipeline)
    )
    scene.camera.width, scene.camera.height = 96, 54
    scene.camera.look_at = (0.0, 400.0, -60.0)  # horizon near the top, steep rows below
    scene.sky.map_size = 256
    return scene


def test_modern_averages_fresnel_far_away_and_keeps_it_near(_gl_context):
    from seamirror import Session
    from seamirror.camera import pixel_rays

    views = []
    for on in (True, False):
        s = Session(wind_scene(on), _gl_context)
        try:
            views.append(s.frame_linear(debug_view="fresnel")[..., 0])
            d = pixel_rays(s.camera)
        finally:
            s.close()
    dip = np.degrees(np.arcsin(np.clip(-d[..., 2], -1, 1)))
    far, near = (dip > 0.3) & (dip < 2.0), dip > 25.0
    assert far.sum() > 50 and near.sum() > 500
    on, off = views
    # near the horizon the mean normal's F is 0.6-0.9; the visible facets' much less
    assert off[far].mean() > 0.5
    assert on[far].mean() < 0.7 * off[far].mean()
    # steeper views: close to the mean normal's (a little above: F is convex in cos)
    assert 1.0 <= on[near].mean() / off[near].mean() < 1.1


def test_reference_facet_weights_conserve_light(tmp_path, _gl_context):
    # a uniform sky (below the horizon too) over water that returns the same radiance: every
    # sample is w L, and the weights' mean over the slopes is 1, so the sea renders L
    from seamirror import Session
    from seamirror.polar.envmap import PolarEnvMap
    from seamirror.polar.mapfile import write_polar_map

    rad = np.full((128, 128, 3), 0.05, np.float32)
    path = write_polar_map(tmp_path / "grey.exr", PolarEnvMap(rad))
    scene = wind_scene(True, "reference")
    scene.camera.width, scene.camera.height = 48, 27
    scene.sky.env_path = str(path)
    scene.sun.elevation_deg = -30.0
    scene.sea.water, scene.sea.water_albedo = "albedo", (1.0, 1.0, 1.0)
    scene.sea.wind_speed = 15.0  # residual slopes large enough for masking to matter
    scene.render.spp = 16
    s = Session(scene, _gl_context)
    try:
        s.pipeline.quiet = True
        img = s.frame_linear()[..., 0]
        from seamirror.camera import pixel_rays

        d = pixel_rays(s.camera)
    finally:
        s.close()
    dip = np.degrees(np.arcsin(np.clip(-d[..., 2], -1, 1)))
    for lo, hi in ((0.2, 3.0), (3.0, 90.0)):
        band = (dip > lo) & (dip < hi)
        assert img[band].mean() == pytest.approx(0.05, rel=0.03)
