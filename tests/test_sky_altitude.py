"""The sky the eye sees directly is the sky from its own height: the atmosphere seen from an
observer h up against the closed form of the column above h (transmittance toward the zenith
exp(-tau(h)), each exponential layer's H (e^(-h/H) - e^(-top/H)) and the ozone's whole tent);
the eye's map from kilometres up darker and bluer at the zenith; its blend of grid heights
against the exact map; the modern sky pass read back against it; sea-level views unchanged."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seamirror import Camera, Scene, Session
from seamirror.camera import pixel_rays
from seamirror.polar.below import sample_bilinear
from seamirror.polar.mapping import direction, polar_uv
from seamirror.polar.points import without_points
from seamirror.scene import Sky, Sun
from seamirror.shading.disc import sky_display
from seamirror.sky import environment
from seamirror.sky.atmosphere import atmosphere_at
from seamirror.sky.atmosphere_map import atmosphere_map
from seamirror.sky.environment import eye_sky, eye_sky_bracket, sky_grid_height
from seamirror.tonemap import to_uint8, tone_map

LUMA = np.array([0.2126, 0.7152, 0.0722])


@pytest.mark.parametrize("h", [10.0, 1000.0, 3000.0, 10000.0])
def test_the_zenith_transmittance_from_height_h_is_exp_minus_the_column_above(h):
    a = atmosphere_at(3.0, h)
    p = a.p
    top = p.top_radius_m - p.earth_radius_m
    assert h <= p.ozone_peak_m - p.ozone_half_width_m  # the ozone tent lies wholly above

    def column(scale):
        return scale * (math.exp(-h / scale) - math.exp(-top / scale))

    tau = (
        a.rayleigh * column(p.rayleigh_scale_height_m)
        + a.mie_ext * column(p.mie_scale_height_m)
        + a.ozone * p.ozone_half_width_m
    )
    # the shared table's own interpolation: within 0.4 % of the optical depth at every height
    np.testing.assert_allclose(-np.log(a.direct_transmittance(90.0)), tau, rtol=5e-3)
    # and the table the observer shares is the default's (nothing rebuilt)
    assert a.depth_lut is atmosphere_at(3.0, 10.0).depth_lut


def _sky(size: int = 256) -> tuple[Sun, Sky]:
    sky = Sky()
    sky.map_size = size
    return Sun(), sky


def test_from_kilometres_up_the_zenith_is_darker_and_bluer():
    sun, sky = _sky()
    low = atmosphere_map(sun.azimuth_deg, sun.elevation_deg, sky.turbidity, size=256)
    zenith = polar_uv(np.array([0.0, 0.0, 1.0]), low.k)
    base = last = sample_bilinear(low.radiance, zenith)
    for h in (1000.0, 3000.0, 10000.0):
        z = sample_bilinear(eye_sky(sun, sky, h), zenith)
        assert z @ LUMA < last @ LUMA  # less air above: darker
        assert z[2] / z[0] > last[2] / last[0]  # and bluer (less aerosol, whose light is grey)
        last = z
    assert last @ LUMA < 0.6 * base @ LUMA


def test_at_and_below_ten_metres_the_sea_level_map_serves():
    sun, sky = _sky()
    for h in (0.5, 3.0, 6.0, 10.0):
        assert eye_sky_bracket(h) is None and eye_sky(sun, sky, h) is None
    assert eye_sky(sun, Sky(model="preetham"), 1000.0) is None  # no model of the air's height
    i, w = eye_sky_bracket(sky_grid_height(9))
    assert (i, w) == (9, 0.0)


@pytest.mark.parametrize("h", [1500.0, 7000.0])
def test_the_blend_of_grid_heights_is_the_exact_map_at_the_eyes(h):
    sun, sky = _sky()
    got = eye_sky(sun, sky, h) @ LUMA
    want = (
        atmosphere_map(
            sun.azimuth_deg, sun.elevation_deg, sky.turbidity, size=256, observer_height_m=h
        ).radiance
        @ LUMA
    )
    lit = want > 1e-3
    err = np.abs(got - want)[lit] / want[lit]
    # measured: 99 % of texels within 0.1 % (1.5 km) and 0.4 % (7 km), the worst 7 % (a
    # horizon texel, where the sky changes fastest with the eye's height)
    assert np.quantile(err, 0.99) < 0.01 and err.max() < 0.1


def test_the_eyes_sky_is_a_function_of_its_height_alone():
    sun, sky = _sky()
    first = eye_sky(sun, sky, 2345.0).copy()
    for h in (800.0, 30000.0, 2400.0, 70000.0):
        eye_sky(sun, sky, h)
    environment._observed.cache_clear()
    assert eye_sky(sun, sky, 2345.0).tobytes() == first.tobytes()


def _view(h: float, pipeline: str = "modern") -> Scene:
    sc = Scene()
    sc.render.pipeline = pipeline
    sc.render.spp = 1
    sc.sky.map_size = 256
    sc.sky.exposure = 11.0
    d = direction(188.0, 25.0)  # away from the sun: no disc, no aureole's core
    eye = np.array([0.0, 0.0, h])
    sc.camera = Camera(
        eye=tuple(eye), look_at=tuple(eye + 100 * d), fov_deg=30.0, width=96, height=54
    )
    return sc


@pytest.mark.parametrize(
    "pipeline, h", [("modern", 6.0), ("modern", 5000.0), ("reference", 5000.0)]
)
def test_the_sky_seen_directly_is_the_sky_from_the_eyes_height(ctx, pipeline, h):
    with Session(_view(h, pipeline), ctx) as s:
        img = s.frame()[..., :3].astype(int)
        lin = s.frame_linear().astype(np.float64)
        cam, env, e, scene = s.camera, s.inputs.env, s.inputs.exposure, s.scene
    rays = pixel_rays(cam)
    up = rays[..., 2] > 0.02
    own = eye_sky(scene.sun, scene.sky, h)
    sea_level = without_points(env.radiance, env.k, env.stars)
    if h <= 10.0:
        assert own is None
        own = sea_level
    want = sample_bilinear(own, polar_uv(rays, env.k)).astype(np.float64)
    # GL's linear filter weighs texels with 8-bit fractions: a few parts in 1000 of a step;
    # the reference's sample lies anywhere in its pixel (jittered): a pixel's sky gradient
    rel = np.abs(lin[up] / want[up] - 1.0)
    assert rel.max() < (5e-3 if pipeline == "modern" else 3e-2)
    assert abs(np.median(lin[up] / want[up]) - 1.0) < 2e-3
    if own is not sea_level:
        other = sample_bilinear(sea_level, polar_uv(rays, env.k))
        assert np.median(np.abs(want[up] / other[up] - 1.0)) > 0.05  # not the sea-level sky
    if pipeline == "modern":  # the display image: the held tone curve's NumPy twin
        shown = to_uint8(tone_map(sky_display(want, e), e)).astype(int)
        assert np.abs(img[up] - shown[up]).max() <= 1


def test_auto_exposure_meters_the_sky_the_eye_sees():
    from seamirror.exposure import EXPOSURE, ev_for_luminance, meter
    from seamirror.inputs import build_environment, scene_exposure

    sc = _view(8000.0)
    sc.camera = Camera(eye=(0.0, 0.0, 8000.0), look_at=(0.0, 100.0, 8100.0), width=64, height=36)
    sc.sky.exposure = "auto"
    env = build_environment(sc)
    own = eye_sky(sc.sun, sc.sky, 8000.0)
    # independent of the meter's code: the log average of the eye's map over the meter's grid
    # (all sky: the view looks 45 deg up)
    cols, rows = EXPOSURE.meter_grid
    cam = Camera(eye=sc.camera.eye, look_at=sc.camera.look_at, width=cols, height=rows)
    rays = pixel_rays(cam)
    assert np.all(rays[..., 2] > 0.0)
    lum = sample_bilinear(own, polar_uv(rays, env.k)) @ LUMA * 20_000.0
    want = ev_for_luminance(float(np.exp(np.mean(np.log(lum)))))
    assert scene_exposure(sc, env) == pytest.approx(want, abs=0.02)
    # the sea-level sky would have metered a brighter frame
    assert meter(env, sc.camera) > want + 0.3
    sc.camera = Camera(eye=(0.0, 0.0, 6.0), look_at=(0.0, 100.0, 106.0), width=64, height=36)
    assert scene_exposure(sc, env) == meter(env, sc.camera)  # from a ship: the map's, as before
