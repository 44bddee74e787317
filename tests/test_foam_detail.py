"""Crisp near-field foam: the streak threshold keeps the expected coverage (closed form, the
texture's own histogram, the rendered sea), the GLSL matches its NumPy twin, the near field
gets crisp edges, and the streaks drift with the foam and loop with the sea."""

from __future__ import annotations

import dataclasses
import math

import moderngl
import numpy as np
import pytest

import seamirror.pipelines.modern as modern
from gltwin import evaluate
from seamirror.camera import pixel_rays
from seamirror.compare.whitecaps import area_weights
from seamirror.scene import Camera, Scene, Sea
from seamirror.session import Session
from seamirror.shading import foam_detail as D
from seamirror.shading.filtering import FILTERING


def test_the_level_keeps_the_expectation_for_uniform_n():
    """E_n[h] = W exactly for n ~ U[0, 1] at every W and ramp width (midpoint rule over n)."""
    n = (np.arange(20000) + 0.5) / 20000
    for q in (0.0, 0.01, 0.2, 0.45, 0.7, 0.95, 1.5):
        for w in (1e-4, 0.003, 0.05, 0.3, 0.5, 0.8, 0.97, 0.9999, 1.0):
            got, rho = D.sharpen(np.full_like(n, w), np.full_like(n, 0.6 * w), n, q, floor=0.0)
            assert got.mean() == pytest.approx(w, abs=2e-6), (q, w)
            assert rho.mean() == pytest.approx(0.6 * w, abs=2e-6)
            assert np.all((got >= 0.0) & (got <= 1.0))


def test_sharp_where_resolved_and_w_where_not():
    n = (np.arange(100) + 0.5) / 100
    got, _ = D.sharpen(np.full_like(n, 0.4), 0.2, n, 0.0)  # a point: white where n < W
    faint, _ = D.sharpen(np.full_like(n, 0.5 * D.W_FLOOR), 0.0, n, 0.0)  # below a level
    np.testing.assert_array_equal(faint, 0.5 * D.W_FLOOR)
    np.testing.assert_array_equal(got, np.where(n < 0.4, 1.0, 0.0))
    far, _ = D.sharpen(np.full_like(n, 0.4), 0.2, n, 1.0)
    np.testing.assert_array_equal(far, 0.4)
    none, r = D.sharpen(np.zeros_like(n), 0.0, n, 0.1)
    assert not none.any() and not r.any()


def test_the_texture_reads_uniform_where_the_shaders_sample_it():
    """Bilinear reads of the streak texture at random points: their histogram is uniform
    enough that the threshold's mean stays W (within 0.004 at every W; the rank transform
    makes the texels exactly uniform, bilinear blending narrows it slightly)."""
    tex = D.detail_texture()
    counts = np.bincount(tex.ravel(), minlength=256)
    assert counts.min() == counts.max()  # every level the same number of texels
    xy = np.random.default_rng(2).uniform(-500.0, 500.0, (400_000, 2))
    n = D.sample(xy, (0.6, 0.8), 3.0)
    for w in (0.02, 0.1, 0.3, 0.5, 0.7, 0.9, 0.98):
        got, _ = D.sharpen(np.full(len(n), w), 0.0, n, 0.0)
        assert got.mean() == pytest.approx(w, abs=0.004), w


def test_streaks_run_downwind():
    """Correlation of the texture's values a metre along the wind against a metre across it:
    streaks are long downwind."""
    rng = np.random.default_rng(4)
    xy = rng.uniform(0.0, 100.0, (50_000, 2))
    wind = np.array([math.cos(0.3), math.sin(0.3)])
    across = np.array([-wind[1], wind[0]])
    n0 = D.sample(xy, wind, 0.0)
    along = np.corrcoef(n0, D.sample(xy + 1.0 * wind, wind, 0.0))[0, 1]
    side = np.corrcoef(n0, D.sample(xy + 0.5 * across, wind, 0.0))[0, 1]
    assert along > 0.6 and side < 0.2, (along, side)


def test_foam_sharp_glsl_matches_the_numpy_twin(ctx):
    rng = np.random.default_rng(8)
    m = 800
    w = np.concatenate([rng.uniform(0.0, 1.0, m - 8), [1e-5, 1e-3, 0.999, 1.0] * 2])
    rho = w * rng.uniform(0.3, 1.0, m)
    n = rng.uniform(0.0, 1.0, m)
    q = rng.uniform(0.0, 1.2, m)
    a = np.stack([w, rho, n, q], axis=-1)
    body = "return vec4(foam_sharp(a.xy, a.z, a.w), 0.0, 0.0);"
    got = evaluate(ctx, body, a, includes=("foam_detail.glsl",))
    want = D.sharpen(w, rho, n, np.minimum(q, 0.999), floor=0.0)
    keep = q < 0.999  # the shader's caller leaves q >= 1 alone (foam_detail)
    np.testing.assert_allclose(got[keep, 0], want[0][keep], atol=2e-5)
    np.testing.assert_allclose(got[keep, 1], want[1][keep], atol=2e-5)


def test_streaks_drift_with_the_foam_and_loop_with_the_sea():
    drift = np.array([0.3, 0.4])  # 0.5 m/s
    assert D.drift_offset(drift, 10.0, None) == pytest.approx(5.0)
    period = 200.0  # 100 m a period -> 3 tiles of 32 m: 0.48 m/s
    a, b = D.drift_offset(drift, 7.0, period), D.drift_offset(drift, 7.0 + period, period)
    assert a == pytest.approx(b, abs=1e-9) and a == pytest.approx(0.48 * 7.0)
    # the point the eye's origin names moves downwind by the shift
    wind = (0.6, 0.8)
    u0 = D.origin((10.0, 20.0), wind, 0.0)
    u1 = D.origin((10.0, 20.0), wind, 1.0)
    assert (u0[0] - u1[0]) * D.DETAIL.tile_m == pytest.approx(1.0)
    assert u0[1] == u1[1]


# -- the rendered sea ---------------------------------------------------------------------------
NEAR = Scene(
    camera=Camera(width=256, height=144, eye=(0.0, 0.0, 6.0), look_at=(0.0, 40.0, -1.0)),
    sea=Sea(wind_speed=30.0, seed=3),
).validate()


def footprints(cam: Camera, distance: np.ndarray) -> np.ndarray:
    """(H, W) the sea pass's pixel footprint (filtering.glsl's) at the distance it shaded."""
    dz = pixel_rays(cam)[..., 2]
    r = np.where(distance > 0.0, distance, np.inf)
    across = r * math.radians(cam.fov_deg) / cam.height
    return np.maximum(across, across / np.maximum(np.abs(dz), 1e-6) / FILTERING.aniso)


def foam_views(monkeypatch, scene: Scene, times) -> tuple[list, list, np.ndarray]:
    """The foam view (W per pixel) with the streaks and with them switched off (every
    footprint past the hand-over: W as filtered)."""
    plain = D.uniforms

    def off(*args, **kw):
        u = plain(*args, **kw)
        u["u_foam_detail_frame"] = (*u["u_foam_detail_frame"][:3], 1e12)
        return u

    out = {}
    for on in (True, False):
        if not on:
            monkeypatch.setattr(modern.foam_detail, "uniforms", off)
        with Session(scene) as s:
            out[on] = [s.pipeline.draw_linear(s.camera, t, "foam")[..., 0] for t in times]
            if on:
                distance = s.pipeline.sea_distance(s.camera)  # (the last time's)
    monkeypatch.undo()
    return out[True], out[False], distance


def test_near_field_is_crisp_and_keeps_the_coverage(monkeypatch):
    """Where the footprint resolves the streaks, the share of pixels partly white (W in
    (0.1, 0.9)) drops to well under half, while the area-weighted coverage stays within
    the streaks' sampling error: sqrt(mean W(1 - W) / N) with N independent streak cells
    (area / (2 pi along across)) in the region, 3 sigma over the times together."""
    times = (2.0, 9.0, 17.0)
    sharp, soft, distance = foam_views(monkeypatch, NEAR, times)
    cam = NEAR.camera
    foot = footprints(cam, distance)
    near = foot < 0.35 * D.DETAIL.edge_m  # fully sharp there (the mesh's r: a margin)
    assert near.mean() > 0.3
    weights = area_weights(cam) * near
    partial_sharp = np.mean([((w > 0.1) & (w < 0.9))[near].mean() for w in sharp])
    partial_soft = np.mean([((w > 0.1) & (w < 0.9))[near].mean() for w in soft])
    assert partial_soft > 0.05  # there are soft edges to sharpen
    assert partial_sharp < 0.5 * partial_soft, (partial_sharp, partial_soft)
    mean_sharp = np.mean([np.sum(w * weights) / np.sum(weights) for w in sharp])
    mean_soft = np.mean([np.sum(w * weights) / np.sum(weights) for w in soft])
    assert 0.05 < mean_soft < 0.95
    # the region's sea area: each pixel's solid angle times its weight t^2 / |d_z|
    pix = (math.radians(cam.fov_deg) / cam.height) ** 2
    area = float(np.sum(weights)) * pix
    cells = area / (2 * math.pi * D.DETAIL.along_m * D.DETAIL.across_m)
    var = np.mean([np.sum(w * (1 - w) * weights) / np.sum(weights) for w in soft])
    sigma = math.sqrt(var / cells / len(times))
    assert abs(mean_sharp - mean_soft) < 3.0 * sigma + 0.002, (mean_sharp, mean_soft, sigma)
    # far away nothing changes: past the hand-over the pixels are the filtered W
    far = foot > 1.01 * D.DETAIL.edge_m
    assert far.mean() > 0.05
    np.testing.assert_array_equal(sharp[-1][far], soft[-1][far])


def test_the_reference_traces_the_streaks(monkeypatch):
    """The reference samples the same streak texture at each hit: moving the streaks half a
    tile downwind moves its foam's edges (pixels change where there is foam, nowhere else)."""
    import seamirror.pipelines.reference as reference

    scene = dataclasses.replace(
        NEAR,
        camera=dataclasses.replace(NEAR.camera, width=48, height=27),
        render=dataclasses.replace(NEAR.render, pipeline="reference", spp=2),
    )
    out = []
    for shift in (0.0, 0.5 * D.DETAIL.tile_m):
        monkeypatch.setattr(reference.foam_detail, "drift_offset", lambda *a, s=shift: s)
        with Session(scene) as s:
            s.pipeline.quiet = True
            out.append(s.pipeline.draw_linear(s.camera, 2.0))
    diff = np.abs(out[0] - out[1]).sum(axis=2)
    assert (diff > 0.01).mean() > 0.02
    assert not diff[:5].any()  # the sky


def test_the_shaders_read_the_streaks_where_the_twin_does(ctx):
    """foam_detail_n at offsets from the eye's point (the texture on unit 0, the uniforms
    from foam_detail.uniforms) against the twin's bilinear read of the same world points."""
    tex = D.detail_texture()
    texture = ctx.texture(tex.shape[::-1], 1, tex.tobytes())
    texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
    texture.repeat_x = texture.repeat_y = True
    texture.use(0)
    eye, wind, shift = np.array([1234.5, -678.25]), (math.cos(2.0), math.sin(2.0)), 7.25
    offsets = np.random.default_rng(6).uniform(-60.0, 60.0, (4000, 2))
    a = np.zeros((len(offsets), 4))
    a[:, :2] = offsets
    try:
        got = evaluate(
            ctx,
            "return vec4(foam_detail_n(a.xy));",
            a,
            uniforms={**D.uniforms(eye, wind, shift), "u_foam_detail": 0},
            includes=("foam_detail.glsl",),
        )[:, 0]
    finally:
        texture.release()
    want = D.sample(eye + offsets, wind, shift)
    # llvmpipe filters 8-bit texels with coarse weights: ~1e-3 apart per read, unbiased; a
    # value read as k / 255 instead of (k + 1/2) / 256 would tilt the line by 1/255
    assert np.abs(got - want).mean() < 2e-3 and np.corrcoef(got, want)[0, 1] > 0.9999
    slope, icept = np.polyfit(want, got, 1)
    assert abs(slope - 1.0) < 1.5e-3 and abs(icept) < 1e-3, (slope, icept)


def test_only_a_swells_negligible_cascades_lose_their_foam_field():
    """The coarsest cascade of a 1.5 m, 12 s swell (0.02 % of the Jacobian variance) carries no
    foam field; no wind sea's cascade is dropped at 5, 7, 10 or 25 m/s (10 m/s's coarsest
    holds 1 %: dropping it raised the rendered coverage 3 %), and the fields' tiles follow."""
    from seamirror.scene import Swell
    from seamirror.shading.foam import FoamField
    from seamirror.waves.ocean import OceanWaves

    swell = OceanWaves.from_sea(Sea(wind_speed=7.0, swell=(Swell(1.5, 12.0, 270.0),)))
    f = FoamField(swell)
    assert f.first == 1 and len(f.bands) == len(swell.cascades) - 1
    assert f.tiles == [s.tile_m for s in swell._synths[1:]]
    for u in (5.0, 7.0, 10.0, 25.0):
        assert FoamField(OceanWaves.from_sea(Sea(wind_speed=u))).first == 0, u
