"""Sparkles (shading/sparkle.py, gl/shaders/sparkle.glsl): the facet count's statistics, its mean
in modern's images (the smooth lobe), its persistence from frame to frame, and the reference's
traced facets against its own lobe."""

import math

import numpy as np
import pytest

from seamirror import Camera, RenderSettings, Scene, Sea, Session, Sun
from seamirror.pipelines import modern as modern_pipeline
from seamirror.pipelines import reference as reference_pipeline
from seamirror.polar.mapping import direction
from seamirror.shading import sparkle


def _inverse_cdf(u: float, lam: float) -> int:
    k, term = 0, math.exp(-lam)
    cdf = term
    while u >= cdf:
        k += 1
        term *= lam / k
        cdf += term
    return k


@pytest.mark.parametrize("lam", [1e-3, 0.3, 3.0, 20.0])
def test_poisson_count_is_the_inverse_cdf_and_its_mean_is_lambda(lam):
    u = (np.arange(200000) + 0.5) / 200000  # stratified: the mean is the integral
    k = sparkle.poisson_count(u, np.full_like(u, lam))
    assert k.mean() == pytest.approx(lam, rel=2e-3)
    for x in (0.01, 0.5, 0.9, 0.999):
        assert sparkle.poisson_count(x, lam) == _inverse_cdf(x, lam)


def test_poisson_count_past_its_terms_is_the_normal_limit():
    u = (np.arange(200000) + 0.5) / 200000
    k = sparkle.poisson_count(u, np.full_like(u, 100.0))
    assert k.mean() == pytest.approx(100.0, rel=1e-3)
    assert k.std() == pytest.approx(10.0, rel=0.02)


def test_facet_edge_and_hand_over():
    assert sparkle.facet_edge(8.0, 370.0) == pytest.approx(8.0 / 2048)  # 3.9 mm
    w = sparkle.handover(np.array([1.0, 1024.0, 4096.0, 16384.0, 1e6]))
    assert w == pytest.approx([1.0, 1.0, 0.5, 0.0, 0.0])


def test_cell_uniform_is_uniform_and_fixed():
    cx, cy = np.meshgrid(np.arange(300), np.arange(300))
    u = sparkle.cell_uniform(cx, cy, 0, 1)
    assert u.min() >= 0 and u.max() < 1
    assert u.mean() == pytest.approx(0.5, abs=0.003)
    assert np.array_equal(u, sparkle.cell_uniform(cx, cy, 0, 1))
    assert np.mean(u == sparkle.cell_uniform(cx, cy, 1, 1)) < 0.001


EYE, SUN_EL = 2.0, 20.0


def _near(pipeline: str = "modern", size=(160, 90), spp: int = 1) -> Scene:
    eye = np.array([0.0, 0.0, EYE])
    cam = Camera(
        eye=tuple(eye),
        look_at=tuple(eye + 10 * direction(0.0, -SUN_EL)),
        fov_deg=20.0,
        width=size[0],
        height=size[1],
    )
    return Scene(
        camera=cam,
        sun=Sun(azimuth_deg=0.0, elevation_deg=SUN_EL),
        sea=Sea(wind_speed=7.0, foam=False),
        render=RenderSettings(pipeline=pipeline, spp=spp),
    )


def _smooth(monkeypatch, module):
    """Make the module's facet lattice hand over to the lobe everywhere (no sparkles)."""
    real = module.sparkle_uniforms

    def far(*a, **k):
        out = real(*a, **k)
        out["u_facet"] = (*out["u_facet"][:2], -1001.0, -1000.0)
        return out

    monkeypatch.setattr(module, "sparkle_uniforms", far)


@pytest.mark.slow
def test_modern_sparkles_average_to_the_lobe_and_persist(_gl_context, monkeypatch):
    times = [0.2 * i for i in range(16)]
    with Session(_near(), _gl_context) as s:
        lit = np.array([s.frame_linear(t, debug_view="sun")[..., 1] for t in times])
        next_frame = s.frame_linear(times[5] + 1 / 60, debug_view="sun")[..., 1]
    _smooth(monkeypatch, modern_pipeline)
    with Session(_near(), _gl_context) as s:
        smooth = np.array([s.frame_linear(t, debug_view="sun")[..., 1] for t in times])
    core = smooth.mean(0) > 0.3 * smooth.mean(0).max()
    # the count's mean is the lobe: the same energy over the core, within its Poisson noise
    assert lit[:, core].sum() == pytest.approx(smooth[:, core].sum(), rel=0.1)
    # ... made of isolated points of light: the brightest pixels are many times the lobe
    assert lit[:, core].max() > 20 * smooth[:, core].mean()  # measured 30x, 20x, 74 %
    assert np.percentile(lit[:, core], 99.9) > 10 * smooth[:, core].mean()
    assert np.mean(lit[:, core] == 0) > 0.5  # most pixels hold no lit facet
    assert smooth[:, core].max() < 0.2 * lit[:, core].max()  # the lobe alone has none
    # a sparkle lives on: most pixels lit above 10x the lobe 1/60 s ago are still lit
    was = lit[5] > 10 * smooth[5]
    assert was.sum() > 5
    assert np.mean(next_frame[was] > 0.3 * lit[5][was]) > 0.6


@pytest.mark.slow
def test_reference_facets_average_to_its_lobe(_gl_context, monkeypatch):
    times = (0.0, 1.1)

    def sun_images():
        with Session(_near("reference", (64, 36), 64), _gl_context) as s:
            s.pipeline.quiet = True
            return np.array([s.frame_linear(t, debug_view="sun")[..., 1] for t in times])

    traced = sun_images()
    _smooth(monkeypatch, reference_pipeline)
    lobe = sun_images()
    core = lobe.mean(0) > 0.3 * lobe.mean(0).max()
    assert traced[:, core].sum() == pytest.approx(lobe[:, core].sum(), rel=0.1)
    assert traced[:, core].max() > 10 * lobe[:, core].mean()  # points of light
    # ... spread like the lobe: the facets' slopes have the residual's variance

    def spread(img):
        w = img.sum(0)
        y, x = np.mgrid[: w.shape[0], : w.shape[1]]
        my, mx = (w * y).sum() / w.sum(), (w * x).sum() / w.sum()
        return (w * ((y - my) ** 2 + (x - mx) ** 2)).sum() / w.sum()

    assert spread(traced) == pytest.approx(spread(lobe), rel=0.07)  # measured 1.2 %
