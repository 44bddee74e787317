"""Whitecaps: the published laws, the calibration band, the twin of foam.glsl, persistence as a
function of t alone, the foam switch, the reference's foam, flicker and tiling."""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import numpy as np
import pytest

from gltwin import evaluate
from seamirror.compare.whitecaps import (
    flicker,
    rendered_coverage,
    surface_coverage,
    tile_correlation,
)
from seamirror.scene import Camera, Scene, Sea
from seamirror.session import Session
from seamirror.shading import foam as F
from seamirror.waves.ocean import OceanWaves


def waves(u: float, **sea) -> OceanWaves:
    return OceanWaves.from_sea(Sea(wind_speed=u, **sea))


# -- the laws (published figures) --------------------------------------------------------------
def test_laws_match_published_figures():
    assert F.monahan(7.0) == pytest.approx(0.0029, rel=0.03)
    assert F.monahan(15.0) == pytest.approx(0.039, rel=0.03)
    assert F.monahan(25.0) == pytest.approx(0.22, rel=0.03)
    assert F.callaghan(15.0) == pytest.approx(0.024, rel=0.03)
    assert F.callaghan(25.0) == pytest.approx(0.095, rel=0.03)
    assert F.callaghan(3.0) == 0.0
    # the published fit is two branches: 3.18e-5 x 7.55^3 just below 11.25 m/s, 4.82e-6 x
    # 13.23^3 just above
    assert F.callaghan(11.25) == pytest.approx(0.01369, rel=1e-3)
    assert F.callaghan(11.26) == pytest.approx(4.82e-6 * 13.24**3, rel=1e-9)


def in_band(u: float, w: float) -> bool:
    lo, hi = sorted((float(F.callaghan(u)), float(F.monahan(u))))
    return lo <= w <= hi


@pytest.mark.parametrize("u", [5.0, 10.0, 15.0, 25.0, 30.0])
def test_surface_coverage_between_the_laws(u):
    """The NumPy twin's area mean over the sea surface (as the reference samples it), at three
    times: inside [Callaghan 2008, Monahan 1980]."""
    got = surface_coverage(waves(u), n=60_000)
    assert in_band(u, got["coverage"]), (u, got["coverage"])
    # the law chosen: W_C^(2/3) W_M^(1/3), which the calibration aims at (at 5 m/s the
    # coverage, 2e-4, is too rare for 180 000 points to pin)
    law = float(F.callaghan(u) ** (2 / 3) * F.monahan(u) ** (1 / 3))
    if u >= 10.0:
        assert got["coverage"] == pytest.approx(law, rel=0.15)


@pytest.mark.parametrize("u", [5.0, 25.0])
def test_rendered_coverage_between_the_laws(u):
    """The modern pipeline's foam view read back from 300 m, area-weighted: inside the band."""
    got = rendered_coverage(u, size=(240, 180))
    assert in_band(u, got), (u, got)


@pytest.mark.parametrize("u", [7.0, 15.0, 30.0])
def test_koepke_effective_reflectance(u):
    """The area-averaged reflectance of the whitecap field over its coverage, measured on the
    sea surface with the twin: Koepke's (1984) 0.22 at every wind (it averages fresh and
    decaying foam), within the sampling's 15 %; fresh foam itself stays at 0.55."""
    got = surface_coverage(waves(u), n=120_000)
    assert got["reflectance"] / got["coverage"] == pytest.approx(0.22, rel=0.15), u
    assert F.FOAM.albedo == 0.55 and got["calibration"].decay[0] == 1.0


def test_calibration_is_monotone_in_wind():
    """More wind, more whitecaps: the threshold sits fewer standard deviations below 1."""
    zs = [F.FoamField(waves(u)).calibration.z for u in (7.0, 15.0, 25.0)]
    assert zs[0] > zs[1] > zs[2] > 0.0


# -- persistence: the channels --------------------------------------------------------------
def test_channel_factors_advect_downwind_and_average():
    """A still pattern (omega = 0) seen m dt ago upwind: the factor of channel m is
    e^{-i k.u m dt} sinc(k.u dt / 2): foam drifts downwind, never upwind."""
    k = np.array([0.3, -0.7, 1.1])
    ky = np.array([0.2, 0.5, -0.4])
    drift = np.array([0.5, 0.1])
    f = F.channel_factors(np.zeros(3), k, ky, drift)
    w = -(k * drift[0] + ky * drift[1])
    dt = F.FOAM.step_s
    for m in range(1, F.CHANNELS):
        want = np.exp(1j * w * m * dt) * np.sinc(w * dt / 2 / np.pi)
        np.testing.assert_allclose(f[m], want, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(f[0], 1.0)


def test_channel_field_is_the_past_field_shifted():
    """Channel m of a still sea (omega forced to 0) is channel 0 moved downwind by u m dt,
    averaged over the interval: compare with the shifted field of the same modes."""
    w = waves(10.0)
    s = w._synths[-1]
    band = F.BandJacobian(s, w.choppiness, np.array([3.0, -1.0]))
    still = dataclasses.replace(F.FOAM, step_s=0.25)
    band_still = F.BandJacobian(s, w.choppiness, np.array([3.0, -1.0]), still)
    assert np.all(band.plus[0] == 1.0)
    # the factors' phases: the spatial shift of channel 1 is +u dt (downwind)
    k_dot_u = s.kx * 3.0 + s.ky * -1.0
    phase = np.angle(band_still.plus[1] * np.exp(-1j * s.omega * 0.25))
    np.testing.assert_allclose(np.cos(phase), np.cos(-k_dot_u * 0.25), atol=1e-9)


def test_decay_dims_older_foam():
    d = F.decay_weights()
    assert d[0] == 1.0 and np.all(np.diff(d) < 0) and d[-1] > 0.0
    w = np.array([[0.0, 0.0, 0.0, 0.9], [0.9, 0.0, 0.0, 0.0]])
    cov, rho = F.cover(w, d, (1.0, 1.0))
    assert cov[0] == pytest.approx(cov[1])
    assert rho[0] < rho[1] == pytest.approx(0.9)  # old foam covers, but is dimmer


def test_erf_coverage_is_the_gaussian_probability():
    mu = np.array([0.5, 1.0, 1.2, 0.8])
    got = F.below(0.8, mu, 0.1)
    from math import erf, sqrt

    want = [0.5 * (1 + erf((0.8 - m) / (0.1 * sqrt(2)))) for m in mu]
    np.testing.assert_allclose(got, want, atol=2e-7)
    assert got[0] > 0.99 and got[2] < 1e-4  # J far below eps: white; far above: clear


# -- the GLSL twin ------------------------------------------------------------------------------
def test_foam_glsl_matches_the_numpy_twin(ctx):
    rng = np.random.default_rng(5)
    n = 600
    mu = 1.0 + 0.15 * rng.standard_normal((n, 4))
    var = rng.uniform(1e-4, 0.02, (n, 4))
    eps = (0.70, 0.74, 0.74, 0.74)
    decay = tuple(float(x) for x in F.decay_weights())
    union = (0.93, 0.95)
    light = (0.11, 0.09, 0.08)
    uniforms = {
        "u_foam_eps": eps,
        "u_foam_decay": decay,
        "u_foam_union": union,
        "u_foam_floor2": (0.0, 0.0, 0.0, 0.0),
        "u_foam_total": (0.0, 0.0, 0.0, 0.0),
        "u_foam_light": light,
    }
    body = (
        "Foam f; f.mu = a; f.var = b; vec2 wr = foam_cover(f);"
        " vec3 l = foam_mix(vec3(0.3, 0.2, 0.1), wr); return vec4(wr, l.x, l.z);"
    )
    got = evaluate(ctx, body, mu, var, uniforms=uniforms, includes=("foam.glsl",))
    w = F.below(np.asarray(eps), mu, np.sqrt(var))
    cov, rho = F.cover(w, np.asarray(decay), union, F.is_clear(np.asarray(eps), mu, var))
    mixed = F.mix(np.array([0.3, 0.2, 0.1]), cov, rho, np.asarray(light))
    np.testing.assert_allclose(got[:, 0], cov, atol=2e-5)
    np.testing.assert_allclose(got[:, 1], rho, atol=2e-5)
    np.testing.assert_allclose(got[:, 2], mixed[:, 0], atol=2e-5)
    np.testing.assert_allclose(got[:, 3], mixed[:, 2], atol=2e-5)
    assert 0.01 < cov.mean() < 0.99  # the inputs span clear, partial and white


def test_foam_is_lit_through_the_surface_normal_glsl_and_twin(ctx):
    """Foam is a diffuse layer on the waves: the sun's part through max(N.s, 0) of each
    pixel's normal (a layer lit as if flat read as grey cut-outs pasted on the sea: the blocky
    patches of the Beaufort sheet); GLSL against the twin, and faces to and from the sun
    differ."""
    rng = np.random.default_rng(3)
    n = 400
    normal = rng.normal(size=(n, 3)) * (0.3, 0.3, 1.0)
    normal[:, 2] = np.abs(normal[:, 2]) + 0.2
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    wr = rng.uniform(0.0, 1.0, (n, 2)) * (1.0, 0.8)
    sun = np.array([0.3, 0.5, 0.4])
    sun /= np.linalg.norm(sun)
    lights = F.foam_lights(0.55, (2.0e4, 1.9e4, 1.7e4), 6.8e-5, sun, (0.2, 0.3, 0.4))
    body = "return vec4(foam_mix_lit(vec3(0.3, 0.2, 0.1), a.xy, b.xyz), 0.0);"
    a, b = np.c_[wr, np.zeros((n, 2))], np.c_[normal, np.zeros(n)]
    got = evaluate(ctx, body, a, b, uniforms=lights, includes=("foam.glsl",))[:, :3]
    want = F.mix_lit(np.array([0.3, 0.2, 0.1]), wr[:, 0], wr[:, 1], lights, normal)
    np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-7)
    lit = F.mix_lit(np.zeros(3), 1.0, 1.0, lights, normal)[:, 0]
    facing = normal @ lights["u_foam_sun_dir"]
    assert np.corrcoef(lit, np.maximum(facing, 0.0))[0, 1] > 0.999
    assert lit.max() > 1.3 * lit.min()  # the waves' relief shows through the foam
    # a horizontal layer is foam_light's
    flat = F.mix_lit(np.zeros(3), 1.0, 1.0, lights, np.array([[0.0, 0.0, 1.0]]))[0]
    horizontal = F.foam_light(0.55, (2.0e4, 1.9e4, 1.7e4), 6.8e-5, sun, (0.2, 0.3, 0.4))
    np.testing.assert_allclose(flat, horizontal, rtol=1e-12)


def small(u: float = 25.0, **sea) -> Scene:
    return Scene(
        camera=Camera(width=160, height=90, eye=(0.0, 0.0, 12.0), look_at=(0.0, 60.0, 0.0)),
        sea=Sea(wind_speed=u, **sea),
    ).validate()


def test_rendered_foam_mixes_by_the_coverage():
    """Per pixel: foam on = (1 - W) x foam off + rho A E / pi, with W the foam view and rho
    from the same statistics; checked where the foam is nearly all fresh (rho ~ W x d_0).
    Without the air between the eye and the sea (it adds its in-scattered light to both)."""
    on, off = (
        dataclasses.replace(sc, sky=dataclasses.replace(sc.sky, aerial_perspective=False))
        for sc in (small(), small(foam=False))
    )
    with Session(on) as s:
        lin_on = s.pipeline.draw_linear(s.camera, 2.0)
        cov = s.pipeline.draw_linear(s.camera, 2.0, "foam")[..., 0]
        sh = s.pipeline.shading
        # the most a pixel's foam is lit: the sky and the sun square on (foam_lit)
        light = np.asarray(sh["u_foam_sky"]) + np.asarray(sh["u_foam_sun"])
    with Session(off) as s:
        lin_off = s.pipeline.draw_linear(s.camera, 2.0)
    cov[:40] = 0.0  # the rows at the horizon blend sea and sky in the image, not in the view
    sea = cov > 0.0
    assert sea.mean() > 0.02
    # 0 <= rho <~ W (older foam is dimmer): the mix is bracketed by the two extremes
    lo = (1 - cov[..., None]) * lin_off
    hi = lo + 1.05 * cov[..., None] * light
    assert np.all(lin_on[sea] >= lo[sea] - 1e-5) and np.all(lin_on[sea] <= hi[sea] + 1e-5)
    assert (cov > 0.5).any()
    clear = cov == 0.0
    clear[:40] = False
    np.testing.assert_array_equal(lin_on[clear], lin_off[clear])


def test_foam_view_zero_when_off_and_calm():
    for scene in (small(foam=False), small(calm=True)):
        with Session(scene) as s:
            assert not np.any(s.pipeline.draw_linear(s.camera, 1.0, "foam"))


# -- a function of t alone ----------------------------------------------------------------------
def test_frame_at_t_is_the_same_after_other_times():
    scene = small()
    with Session(scene) as s:
        fresh = s.frame(3.0)
    with Session(scene) as s:
        s.frame(0.0)
        s.frame(9.5)
        again = s.frame(3.0)
    assert np.any(fresh != 0)
    np.testing.assert_array_equal(fresh, again)


def test_foam_loops_with_the_sea():
    scene = small(period_s=8.0)
    with Session(scene) as s:
        a = s.pipeline.draw_linear(s.camera, 1.5, "foam")
        b = s.pipeline.draw_linear(s.camera, 9.5, "foam")
    assert a.max() > 0.0
    np.testing.assert_array_equal(a, b)


# -- motion and tiling --------------------------------------------------------------------------
def test_no_flicker_beyond_a_supersampled_render():
    got = flicker(25.0, frames=4, size=(128, 72), factor=3)
    assert got["render_mean"] > 0.01  # there is foam to flicker
    assert got["ratio"] < 1.3, got


def test_no_tiling_at_the_cascade_periods():
    """Moved by one cascade's tile the coverage keeps only that cascade's share of its
    structure (the others' tiles are incommensurate): far from a repeat (1)."""
    for u in (7.0, 25.0):
        got = tile_correlation(waves(u), n=30_000)
        assert max(abs(v) for v in got.values()) < 0.4, got


# -- the reference traces the same foam ---------------------------------------------------------
def test_reference_traces_the_foam():
    base = dataclasses.replace(
        small(), camera=Camera(width=48, height=27, eye=(0.0, 0.0, 12.0), look_at=(0.0, 60.0, 0.0))
    )
    out = {}
    for foam in (True, False):
        scene = dataclasses.replace(
            base,
            sea=dataclasses.replace(base.sea, foam=foam),
            render=dataclasses.replace(base.render, pipeline="reference", spp=2),
        )
        with Session(scene) as s:
            s.pipeline.quiet = True
            out[foam] = s.pipeline.draw_linear(s.camera, 2.0)
    diff = np.abs(out[True] - out[False]).sum(axis=2)
    assert (diff > 0.01).mean() > 0.005  # whitecaps
    assert not diff[:5].any()  # the sky is not foam


def test_scene_file_foam_switch(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[sea]\nfoam = "yes"\n')
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "seamirror",
            "render",
            "--scene",
            str(bad),
            "-o",
            str(tmp_path / "x.png"),
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "foam" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x.png").exists()
