"""The modern sea's slope variance is anisotropic as the spectrum says: with the wind blowing
along +x, the slope variance along the wind and across it (the residual beyond the bump band,
the whole sea's, and what the variance view shows near the camera) are integrals of the
directional spectrum computed here on a polar wavenumber grid, in world axes (x, y)."""

import numpy as np
import pytest

from seamirror import Camera, RenderSettings, Scene, Sea, Session
from seamirror.camera import pixel_rays
from seamirror.pipelines.modern import wind_variances
from seamirror.waves.ocean import OceanWaves

pytestmark = pytest.mark.slow  # every test here takes seconds (renders, sweeps)

WIND_FROM_WEST = 270.0  # blows toward +x


def xy_slope_variance(spectrum, k_lo: float, k_hi: float) -> tuple[float, float]:
    """(E[(dh/dx)^2], E[(dh/dy)^2]) of the band k_lo <= |k| < k_hi: the integrals of kx^2 and
    ky^2 times the Cartesian spectrum psi over the wavenumber plane (d^2k = k^2 dln k dtheta)."""
    lk = np.linspace(np.log(k_lo), np.log(k_hi), 4001)
    theta = (np.arange(720) + 0.5) * (2 * np.pi / 720) - np.pi
    k, th = np.meshgrid(np.exp(lk), theta, indexing="ij")
    kx, ky = k * np.cos(th), k * np.sin(th)
    psi = spectrum.psi(kx, ky) * k * k
    sx = np.trapezoid((kx * kx * psi).sum(axis=1) * (2 * np.pi / 720), lk)
    sy = np.trapezoid((ky * ky * psi).sum(axis=1) * (2 * np.pi / 720), lk)
    return float(sx), float(sy)


@pytest.fixture(scope="module")
def waves():
    return OceanWaves.from_sea(Sea(wind_speed=7.0, wind_direction_deg=WIND_FROM_WEST))


def test_residual_and_whole_sea_split_follow_the_directional_spectrum(waves):
    spectrum = waves.spectrum
    wind, residual, total = wind_variances(waves)
    assert wind == pytest.approx((1.0, 0.0), abs=1e-9)
    # the residual (beyond the bump band): Elfouhaily's spreading keeps the short waves
    # aligned with the wind (Cox-Munk's across / along < 1), so along exceeds across and a
    # swap of the two shows
    sx, sy = xy_slope_variance(spectrum, waves.bump.k_hi, spectrum.params.k_max)
    assert 0.6 < sy / sx < 0.95
    assert residual[0] == pytest.approx(sx, rel=2e-4)
    assert residual[1] == pytest.approx(sy, rel=2e-4)
    assert residual[0] + residual[1] == pytest.approx(waves.mss_residual, rel=2e-4)
    # the whole sea (Smith masking): the spectrum's split, scaled to the sea's mss_total;
    # the long waves align with the wind, so along exceeds across by ~12 %
    ax, ay = xy_slope_variance(spectrum, 1e-3 * spectrum.k_p, spectrum.params.k_max)
    assert ax / ay > 1.08
    assert total[0] / total[1] == pytest.approx(ax / ay, rel=1e-3)
    assert total[0] + total[1] == pytest.approx(waves.mss_total, rel=1e-6)


def test_variance_view_is_wider_along_the_wind_than_across(_gl_context):
    cam = Camera(eye=(0.0, 0.0, 6.0), look_at=(0.0, 100.0, -8.0), fov_deg=50, width=160, height=90)
    sc = Scene(
        camera=cam,
        sea=Sea(wind_speed=7.0, wind_direction_deg=WIND_FROM_WEST),
        render=RenderSettings(pipeline="modern"),
    )
    sc.sky.map_size = 128
    with Session(sc, _gl_context) as s:
        rays = pixel_rays(s.camera)
        dist = np.where(rays[..., 2] < 0, 6.0 / np.maximum(-rays[..., 2], 1e-9), np.inf)
        near = (dist > 8.0) & (dist < 40.0)
        got, held = [], []
        for i, (x, y) in enumerate([(0, 0), (137, 61), (274, 190), (53, 311)]):
            t = 0.7 * i
            s.move_camera(eye=(x, y, 6.0), look_at=(x, y + 100.0, -8.0))
            v = s.frame_linear(t, debug_view="variance")
            got.append((v[..., 0][near].mean(), v[..., 1][near].mean()))
            tiles = s.waves.band_tiles(t, ("hx", "hy"))
            held.append(
                (
                    sum(float(np.mean(b.fields["hx"] ** 2)) for b in tiles),
                    sum(float(np.mean(b.fields["hy"] ** 2)) for b in tiles),
                )
            )
        waves = s.waves
    along, across = np.mean(got, axis=0)
    # R, G: the slope variance along / across the wind (resolved^2 + unresolved); near the
    # camera the bands are resolved, so they hold the tiles' own slopes (x: downwind) plus the
    # residual the spectrum puts beyond the bump band
    hx, hy = np.mean(held, axis=0)
    rx, ry = xy_slope_variance(waves.spectrum, waves.bump.k_hi, waves.spectrum.params.k_max)
    assert along > across
    assert along == pytest.approx(hx + rx, rel=0.06)
    assert across == pytest.approx(hy + ry, rel=0.06)
    assert along / across == pytest.approx((hx + rx) / (hy + ry), rel=0.03)
