"""The modern sea's sun glitter, averaged over time, against the Cox & Munk (1954) expectation
computed here from the wind alone: Gaussian slopes of variance 3.16e-3 U along the wind and
0.003 + 1.92e-3 U across it, exact Fresnel, Smith masking, the sun's true radiance; the ripples'
masking and shadowing taken on the wave faces they ride (two-scale, tests/two_scale_truth.py's
integral), which a low sun's glitter feels."""

import math

import numpy as np
import pytest

from seamirror import Camera, RenderSettings, Scene, Sea, Session, Sun
from seamirror.camera import pixel_rays
from seamirror.pipelines import modern as modern_pipeline
from seamirror.polar.mapping import direction
from seamirror.vertex.fresnel import fresnel
from two_scale_truth import integral_shadowing

pytestmark = pytest.mark.slow  # every test here takes seconds (renders, sweeps)

W, H = 240, 135
TIMES = np.arange(6) * 1.7
# ... each with four facet lattices (the count's salt): at sun 60-85 degrees a frame's glitter
# holds few lit facets (0.5 % of pixels at 25 m/s) and frames 1.7 s apart mostly the same
# counts, so one lattice's six frames scattered 0.82..1.05 of the lobe over seeds
SALTS = (0, 1, 2, 3)


def two_scale_factor(e, sun, downwind, variances, ripples, step: int = 6):
    """tests/two_scale_truth.py's factor over a mean-flat sea at every ``step``-th pixel of
    directions ``e`` (the rest nearest-filled: it varies slowly over the frame)."""
    h, w = e.shape[:2]
    out = np.empty((h, w))
    var = np.asarray(variances, float)
    for y in range(0, h, step):
        for x in range(0, w, step):
            val = integral_shadowing(sun, e[y, x], downwind, np.zeros(2), var, ripples, n=41)
            out[y : y + step, x : x + step] = val
    return out


def cox_munk(rays, sun, downwind, radiance, solid, wind, variances=None, ripples=None):
    """Expected reflected sun radiance (3,) per pixel of a mean-flat sea (independent code):
    Cox & Munk's slope variances at ``wind``, or the given (along, across) ``variances``;
    ``ripples``: the part of them beyond the bump band (two-scale masking and shadowing)."""
    su2, sc2 = variances or (3.16e-3 * wind, 0.003 + 1.92e-3 * wind)
    e = -rays
    h = sun + e
    h /= np.linalg.norm(h, axis=-1, keepdims=True)
    zx, zy = -h[..., 0] / h[..., 2], -h[..., 1] / h[..., 2]
    u = downwind
    zu, zc = zx * u[0] + zy * u[1], -zx * u[1] + zy * u[0]
    p = np.exp(-0.5 * (zu**2 / su2 + zc**2 / sc2)) / (2 * math.pi * math.sqrt(su2 * sc2))

    def smith(w):
        rho = np.hypot(w[..., 0], w[..., 1])
        cu, cc = (
            (w[..., 0] * u[0] + w[..., 1] * u[1]) / rho,
            (-w[..., 0] * u[1] + w[..., 1] * u[0]) / rho,
        )
        s2 = cu * cu * su2 + cc * cc * sc2
        mu = w[..., 2]
        v = mu / np.sqrt(2 * s2 * (1 - mu * mu))
        erfc = np.vectorize(math.erfc)(v)
        return (np.exp(-v * v) - v * math.sqrt(math.pi) * erfc) / (2 * v * math.sqrt(math.pi))

    masking = 1 + smith(np.broadcast_to(sun, e.shape)) + smith(e)
    if ripples is not None:  # the two-scale factor in place of the one-scale Smith's
        factor = two_scale_factor(e, sun, u, (su2, sc2), ripples)
        masking = 1.0 / np.maximum(factor, 1e-300)
    f = fresnel(np.sum(h * sun, axis=-1))
    lum = solid * f * p / (4 * e[..., 2] * h[..., 2] ** 4 * masking)
    return np.where(e[..., 2] > 1e-3, lum, 0.0)[..., None] * radiance


# every sun elevation of issue 17 (2..85 degrees) at 5, 7 and 15 m/s, where the spectrum's mss is
# Cox & Munk's within 3 %: energy within 10 % of theirs (measured 0.91..1.04). At 2 and 25 m/s the
# spectrum's own mss is +26 % / +14 % of Cox-Munk's (its long waves alone carry 0.009, 2/3 of
# their 2 m/s total; the short-wave level is fitted over 3..15 m/s): there the energy is within
# 10 % of the lobe of the sea's own slope variances, and within 30 % of Cox-Munk's (0.77..1.11).
SUNS = (2.0, 10.0, 30.0, 60.0, 85.0)
# 15 m/s at sun 60 / 85 deg read 0.86 / 0.89 while the count's cells repeated with the facet
# lattice's 8 m period (the frame saw one period's few thousand counts many times over; 0.91..1.05
# over seeds since they are numbered across periods, the lobe alone 0.94 / 0.95)
CASES = [(w, e, 0.1) for w in (5.0, 7.0, 15.0) for e in SUNS] + [
    (w, e, 0.3) for w in (2.0, 25.0) for e in SUNS
]


@pytest.mark.parametrize("wind, elevation, tolerance", CASES)
def test_time_averaged_glitter_is_the_cox_munk_column(
    _gl_context, monkeypatch, wind, elevation, tolerance
):
    salt = [0]
    real = modern_pipeline.sparkle_uniforms

    def salted(*a, **k):
        out = real(*a, **k)
        out["u_facet_salt"] = (out["u_facet_salt"] + 7919 * salt[0]) & 0xFFFF
        return out

    monkeypatch.setattr(modern_pipeline, "sparkle_uniforms", salted)
    sun = direction(0.0, elevation)
    # look toward the sun's azimuth, at the mirror point, so the column fills the frame
    eye = np.array([0.0, 0.0, 10.0])
    look = eye + 100 * direction(0.0, -max(elevation, 12.0))
    cam = Camera(eye=tuple(eye), look_at=tuple(look), fov_deg=50, width=W, height=H)
    sc = Scene(
        camera=cam,
        sun=Sun(azimuth_deg=0.0, elevation_deg=elevation),
        sea=Sea(wind_speed=wind),
        render=RenderSettings(pipeline="modern"),
    )
    sc.sky.map_size = 256
    with Session(sc, _gl_context) as s:
        frames = []
        for salt[0] in SALTS:
            frames += [s.frame_linear(t, debug_view="sun") for t in TIMES]
        got = np.mean(frames, axis=0)[..., 1]
        downwind = s.waves.spectrum.downwind
        radiance = s.inputs.sun_radiance
        along, across = s.waves.spectrum.band_slope_split(0.0)
        own = (along, across) / np.float64(along + across) * s.waves.mss_total
        ripples = np.asarray(s.waves.residual_split, float)
    rays = pixel_rays(cam)
    radius = math.radians(0.533) / 2
    solid = 2 * math.pi * (1 - math.cos(radius))
    # Cox-Munk's slopes with the sea's own share of ripples
    ripples_cm = ripples / sum(own) * (3.16e-3 * wind + 0.003 + 1.92e-3 * wind)
    want = cox_munk(rays, sun, downwind, radiance, solid, wind, ripples=ripples_cm)[..., 1]
    assert want.sum() > 0 and got.sum() > 0
    # total glint energy in the frame. A pixel shows the radiance of the resolved patch it holds
    # (over the patch's projected area E.N / N_z, as the reference traces it), but a normal-mapped
    # patch covers the mean plane's footprint whatever its tilt: the frame's sum then exceeds the
    # mean-plane expectation by E[E_z N_z / E.N] > 1 (Jensen), a low sun's glitter most, where
    # its mirror point sits low (measured 1.15..1.33 at suns of 2 and 10 deg, 0.93..1.06 above)
    high = 1.4 if elevation <= 15.0 else 1.0 + tolerance
    assert want.sum() * (1 - tolerance) <= got.sum() <= want.sum() * high
    sea_own = cox_munk(rays, sun, downwind, radiance, solid, wind, tuple(own), ripples)[..., 1]
    assert sea_own.sum() * 0.9 <= got.sum() <= sea_own.sum() * (1.1 if elevation > 15.0 else 1.4)
    # width of the column: the energy-weighted spread across the image, row by row
    col = np.arange(W) - (W - 1) / 2

    def width(img):
        rows = img.sum(axis=1) > 0.05 * img.sum(axis=1).max()
        w = img[rows]
        mean = (w * col).sum(1) / w.sum(1)
        var = (w * (col - mean[:, None]) ** 2).sum(1) / w.sum(1)
        return float(np.sqrt(np.average(var, weights=w.sum(1))))

    assert width(got) == pytest.approx(width(want), rel=0.3)


@pytest.mark.parametrize("wind", [5.0, 10.0, 15.0, 25.0])
def test_glitter_has_cox_munks_cross_to_up_wind_ratio(_gl_context, wind):
    """From modern's images alone: the glitter estimator's Gaussian (clipped by the view as the
    images are) has Cox & Munk's cross/up-wind variance ratio within 10 %, its total the sea's
    mss within 30 %. Cox-Munk's U is at 12.5 m (the log profile from U10)."""
    import dataclasses

    from seamirror.compare import glitter
    from seamirror.waves.spectrum import WindSea

    setup = dataclasses.replace(
        glitter.GLITTER, wind=wind, times=tuple(0.3 + 1.7 * i for i in range(8))
    )
    skip = [{"pipeline": "reference"}]  # not traced: only modern's images are read
    row = glitter.measure(["modern"], Scene(), _gl_context, setup=setup, reference_row=skip)
    got = row["pipelines"][1]
    u = WindSea(wind).u12_5
    want = (0.003 + 1.92e-3 * u) / (3.16e-3 * u)
    assert got["cross_up"] == pytest.approx(want, rel=0.1)
    assert got["along"] + got["across"] == pytest.approx(row["mss_total"], rel=0.3)
