"""Aerial perspective and the sea on a round Earth (issue 16, item 3): the air's table against
closed forms and the sky, its GLSL twins, the horizon's dip measured from rendered pixels."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gltwin import evaluate
from seamirror.camera import pixel_rays
from seamirror.dataset.labels import geometry_labels, horizon_row
from seamirror.errors import SeamirrorError
from seamirror.gl.textures import air_texture
from seamirror.pipelines.air import AirModel
from seamirror.polar.envmap import CD_PER_UNIT
from seamirror.polar.mapping import direction
from seamirror.scene import Camera, RenderSettings, Scene, Sea, Sky
from seamirror.sea.earth import (
    EARTH_RADIUS_M,
    curvature,
    horizon_dip,
    horizon_distance,
    local_ray,
    sea_ray,
)
from seamirror.session import Session
from seamirror.sky import atmosphere_tables as tables
from seamirror.sky.aerial import (
    AerialSizes,
    build_aerial,
    optical_depth_along,
    path_samples,
)
from seamirror.sky.atmosphere import atmosphere

ROUND = curvature("round")
SUN = direction(8.0, 10.0)
RNG = np.random.default_rng(16)


@pytest.fixture(scope="module")
def atm():
    return atmosphere(3.0)


def _white_rgb(tau: np.ndarray) -> np.ndarray:
    """The sRGB transmittance of white (solar) light through spectral optical depths tau."""
    solar = tables.SOLAR_IRRADIANCE
    return tables.spectrum_to_srgb(solar * np.exp(-tau)) / tables.spectrum_to_srgb(solar)


# -- the earth's geometry -------------------------------------------------------------------------
def test_sea_ray_lands_on_the_curved_surface_and_misses_above_the_horizon():
    h = 30.0
    dip = horizon_dip(h, ROUND)
    assert dip == pytest.approx(math.acos(EARTH_RADIUS_M / (EARTH_RADIUS_M + h)), rel=1e-4)
    assert horizon_distance(h, ROUND) == pytest.approx(math.sqrt(2 * h * EARTH_RADIUS_M), rel=1e-9)
    el = -dip * np.array([1.001, 1.5, 3.0, 50.0, 500.0])
    az = RNG.uniform(0, 2 * np.pi, el.shape)
    d = np.stack([np.sin(az) * np.cos(el), np.cos(az) * np.cos(el), np.sin(el)], -1)
    t = sea_ray(d, h, ROUND)
    p = d * t[:, None]
    q2 = p[:, 0] ** 2 + p[:, 1] ** 2
    np.testing.assert_allclose(h + p[:, 2], -q2 / (2 * EARTH_RADIUS_M), atol=1e-6 * t.max())
    # a ray between the horizontal and the dipped horizon misses; just below it hits at the
    # horizon's distance
    above = np.array([[0.0, 1.0, -math.tan(dip * 0.999)]])
    assert sea_ray(above, h, ROUND)[0] == 0.0
    assert sea_ray(d[:1], h, ROUND)[0] == pytest.approx(horizon_distance(h, ROUND), rel=0.05)
    # flat: the plane z = 0
    np.testing.assert_allclose(sea_ray(d, h, 0.0), h / -d[:, 2])


def test_local_ray_of_the_grazing_ray_is_horizontal():
    h = 1000.0
    q = horizon_distance(h, ROUND)
    ray = np.array([0.0, q, -h - ROUND * q * q])  # eye to the tangent point
    assert local_ray(ray, ROUND)[2] == pytest.approx(0.0, abs=1e-9 * q)


def test_earth_glsl_twin(ctx):
    h = 120.0
    el = -horizon_dip(h, ROUND) * np.geomspace(1.0001, 400.0, 64)
    az = RNG.uniform(0, 2 * np.pi, el.shape)
    d = np.stack([np.sin(az) * np.cos(el), np.cos(az) * np.cos(el), np.sin(el), el * 0], -1)
    d[::7, 2] = 0.01  # above the horizontal: no hit
    prelude = '#define CURVED 1\n#include "earth.glsl"\n'
    got = evaluate(
        ctx,
        f"float t = sea_ray(a.xyz, {h}); vec3 l = local_ray(a.xyz * t); return vec4(t, l);",
        d,
        uniforms={"u_curv": ROUND},
        prelude=prelude,
        includes=(),
    )
    t = sea_ray(d[:, :3], h, ROUND)
    np.testing.assert_allclose(got[:, 0], t, rtol=2e-5, atol=1e-3)
    np.testing.assert_allclose(
        got[:, 1:], local_ray(d[:, :3] * t[:, None], ROUND), rtol=1e-4, atol=1e-3
    )


# -- the air's table ------------------------------------------------------------------------------
def test_slant_path_transmittance_matches_the_closed_form(atm):
    # plane-parallel air (flat Earth): density e^-z/H along a straight path from the eye at h to
    # the sea at distance q integrates to L H / h (1 - e^-h/H)
    h = 1000.0
    table = build_aerial(atm, h, SUN, 0.0)
    rows = table.transmittance.shape[0]
    p = atm.p
    for row in (6, 15, rows - 1):
        q = table.q_max * (row / (rows - 1)) ** 2
        length = math.hypot(q, h)
        tau = length * sum(
            beta * H / h * (1.0 - math.exp(-h / H))
            for beta, H in (
                (atm.rayleigh, p.rayleigh_scale_height_m),
                (atm.mie_ext, p.mie_scale_height_m),
            )
        )
        xy = np.array([q * 0.6, q * 0.8])
        got, _ = table.lookup(xy)
        np.testing.assert_allclose(got, _white_rgb(tau), rtol=3e-3, atol=1e-6)


def test_horizon_path_transmittance_matches_the_closed_form(atm):
    # the round Earth's tangent path from h: altitude h (1 - u)^2 along it (u = 0 at the eye),
    # so each layer's column is L sqrt(pi H / h) / 2 erf(sqrt(h / H))
    h = 6.0
    q = horizon_distance(h, ROUND)
    d, alt, ds, length = path_samples(h, np.array([q]), ROUND, AerialSizes().steps)
    _, tau_path = optical_depth_along(atm, alt, ds)
    p = atm.p
    column = {
        H: length[0] * 0.5 * math.sqrt(math.pi * H / h) * math.erf(math.sqrt(h / H))
        for H in (p.rayleigh_scale_height_m, p.mie_scale_height_m)
    }
    want = (
        atm.rayleigh * column[p.rayleigh_scale_height_m]
        + atm.mie_ext * column[p.mie_scale_height_m]
    )
    np.testing.assert_allclose(tau_path[0], want, rtol=1e-3)
    # the figure: an aerosol optical depth of 0.2 at 550 nm in its 1.2 km layer passes
    # about a quarter over the 8.7 km from 6 m; the default maritime aerosol (Angstrom 0.5) is
    # thinner at 550 nm for the same turbidity, so it passes more
    green = int(np.argmin(abs(tables.WAVELENGTHS_NM - 550.0)))
    tau_550 = atm.mie_ext[green] * p.mie_scale_height_m
    aerosol = math.exp(-atm.mie_ext[green] * column[p.mie_scale_height_m])
    quarter = math.exp(-0.2 / p.mie_scale_height_m * column[p.mie_scale_height_m])
    assert length[0] == pytest.approx(8743.0, rel=1e-3)
    assert 0.2 < quarter < 0.3
    assert tau_550 < 0.2 and aerosol > quarter


def test_inscatter_of_long_paths_is_the_horizon_sky(atm):
    # a long path near the sea saturates: what it scatters in is the horizon sky's radiance
    # (the sky-view table, from the same height), toward the sun, across and away from it
    h = atm.p.observer_height_m
    table = build_aerial(atm, h, direction(0.0, 10.0), 0.0)
    sky = atm.sky_view(10.0)  # (el, az): column j at azimuth pi (j / 63)^2
    cols = table.inscatter.shape[1]
    for col, sky_col in ((0, 0), (5, 21), (cols - 1, 63)):
        az = math.pi * (col / (cols - 1)) ** 2
        assert az == pytest.approx(math.pi * (sky_col / 63) ** 2, abs=1e-3)
        got = table.inscatter[-1, col] * CD_PER_UNIT
        np.testing.assert_allclose(got, sky[0, sky_col], rtol=0.05)


@pytest.mark.parametrize("h", [6.0, 10_000.0])
def test_inscatter_converges_in_the_steps_used(atm, h):
    coarse = build_aerial(atm, h, SUN, ROUND)
    fine = build_aerial(atm, h, SUN, ROUND, AerialSizes(steps=512, transmittance_steps=4096))
    np.testing.assert_allclose(coarse.inscatter, fine.inscatter, rtol=0.01, atol=1e-4)
    np.testing.assert_allclose(coarse.transmittance, fine.transmittance, rtol=0.01, atol=1e-5)


def test_no_sun_no_inscatter_and_the_air_still_dims(atm):
    table = build_aerial(atm, 6.0, direction(0.0, -30.0), ROUND)
    assert not table.inscatter.any()
    assert table.transmittance[-1].max() < 0.5


def test_aerial_glsl_twin(ctx, atm):
    table = build_aerial(atm, 25.0, direction(40.0, 12.0), ROUND)
    rows, cols = table.transmittance.shape[:2]
    textures = [air_texture(ctx, table.transmittance, table.inscatter)]
    textures[0].use(0)
    n = 200
    q = table.q_max * RNG.uniform(0, 1.1, n) ** 2
    az = RNG.uniform(0, 2 * np.pi, n)
    xy = np.stack([q * np.sin(az), q * np.cos(az)], -1)
    rgb = RNG.uniform(0, 2, (n, 3))
    prelude = '#define AERIAL 1\n#include "aerial.glsl"\n'
    got = evaluate(
        ctx,
        "return vec4(aerial(a.xyz, b.xy), 0.0);",
        np.c_[rgb, np.zeros(n)],
        np.c_[xy, np.zeros((n, 2))],
        uniforms={
            "u_air_tables": 0,
            "u_air": (1.0 / table.q_max, float(rows), float(cols)),
            "u_air_sun": table.sun_xy,
        },
        prelude=prelude,
        includes=(),
    )
    for tex in textures:
        tex.release()
    want = table.apply(rgb, xy)
    # GL's linear filter weighs texels with 8-bit fractions: a few parts in 1000 of a step
    np.testing.assert_allclose(got[:, :3], want, rtol=5e-3, atol=2e-4)


def test_air_model_builds_once_per_eye_height_and_only_for_the_atmosphere_sky():
    air = AirModel(Scene())
    a = air.table(6.0)
    assert air.table(6.0) is a and air.builds == 1  # the default eye's height: a grid height
    air.table(6.1)  # a blend with the next grid height up
    air.table(6.2)  # the same bracket: nothing built
    assert air.builds == 2
    assert AirModel(Scene(sky=Sky(aerial_perspective=False))).table(6.0) is None
    assert AirModel(Scene(sky=Sky(model="preetham"))).table(6.0) is None
    assert AirModel(Scene(sea=Sea(earth="flat"))).curv == 0.0


def test_earth_must_be_round_or_flat():
    with pytest.raises(SeamirrorError, match="sea earth must be one of round, flat, not 'oval'"):
        Scene(sea=Sea(earth="oval")).validate()


# -- the horizon in rendered pixels ---------------------------------------------------------------
def _level_camera(h: float) -> Camera:
    # looking level: the image centre row is the horizontal; 0.02 degrees a row
    return Camera(eye=(0.0, 0.0, h), look_at=(0.0, 1000.0, h), fov_deg=8.0, width=48, height=400)


def _elevations(cam: Camera) -> np.ndarray:
    """Elevation (degrees) of each row's centre ray in a level camera."""
    f = 0.5 * cam.height / math.tan(math.radians(cam.fov_deg) / 2)
    y = np.arange(cam.height) + 0.5 - 0.5 * cam.height
    return -np.degrees(np.arctan(y / f))


def _first_sea_row(sea: np.ndarray) -> int:
    """The top-most row of the central column that is sea, every row below it sea too."""
    col = sea[:, sea.shape[1] // 2]
    row = int(np.argmax(col))
    assert col[row:].all() and not col[:row].any()
    return row


def _check_dip(cam: Camera, row: int, dip_deg: float) -> None:
    el = _elevations(cam)
    # the boundary lies between the last sky row's centre and the first sea row's
    assert el[row] < -dip_deg + 0.002 and -dip_deg - 0.002 <= el[row - 1]


def _true_dip_deg(h: float) -> float:
    return math.degrees(math.acos(EARTH_RADIUS_M / (EARTH_RADIUS_M + h)))  # the sphere's


@pytest.mark.parametrize(
    ("h", "dip_deg"), [(6.0, 0.0786), (100.0, 0.321), (1000.0, 1.015), (10_000.0, 3.208)]
)
def test_modern_horizon_dips_as_the_round_earth_does(ctx, h, dip_deg):
    assert _true_dip_deg(h) == pytest.approx(dip_deg, abs=1e-3)
    assert math.degrees(math.sqrt(2 * h / EARTH_RADIUS_M)) == pytest.approx(dip_deg, abs=4e-3)
    cam = _level_camera(h)
    scene = Scene(camera=cam, sea=Sea(calm=True), render=RenderSettings(debug_view="fresnel"))
    with Session(scene, ctx) as s:
        fresnel = s.frame_linear()[..., 0]  # the sky pass draws 0 in this view
        mask = s.sea_distance() > 0
    row = _first_sea_row(fresnel > 0)
    _check_dip(cam, row, dip_deg)
    assert _first_sea_row(mask) == row  # the dataset's mask says the same
    # the dataset label: the horizon's dip and row
    labels = geometry_labels(scene)
    assert labels["horizon_dip_deg"] == pytest.approx(dip_deg, abs=2e-3)
    y = horizon_row(cam, 0.5 * cam.width - 0.5, math.radians(labels["horizon_dip_deg"]))
    assert row - 1 < y < row + 0.5
    ends = labels["horizon"]
    assert ends[0][1] == pytest.approx(y, abs=1.0) and ends[1][1] == pytest.approx(y, abs=1.0)


def test_flat_earth_horizon_is_the_horizontal(ctx):
    cam = _level_camera(1000.0)
    scene = Scene(
        camera=cam, sea=Sea(calm=True, earth="flat"), render=RenderSettings(debug_view="fresnel")
    )
    with Session(scene, ctx) as s:
        row = _first_sea_row(s.frame_linear()[..., 0] > 0)
    assert row == cam.height // 2
    assert geometry_labels(scene)["horizon_dip_deg"] == 0.0


@pytest.mark.parametrize("h", [100.0, 10_000.0])
def test_reference_horizon_dips_as_the_round_earth_does(ctx, h):
    cam = _level_camera(h)
    cam = Camera(**{**cam.__dict__, "width": 8})
    scene = Scene(
        camera=cam, sea=Sea(calm=True), render=RenderSettings(pipeline="reference", spp=1)
    )
    with Session(scene, ctx) as s:
        s.frame_linear()
        tracer = s.pipeline.tracer
        _, _, hit = tracer.render(cam, 1, jitter=False)
    _check_dip(cam, _first_sea_row(hit > 0), _true_dip_deg(h))


# -- the haze in the image ------------------------------------------------------------------------
def test_modern_frame_is_the_sea_seen_through_the_air(ctx, atm):
    # every sea pixel with the air on is T L + L_in of the same pixel with it off, T and L_in
    # of the table at that pixel's sea point (the NumPy twin of the whole pass, read back)
    cam = Camera(
        eye=(0.0, 0.0, 6.0), look_at=(0.0, 1000.0, 2.0), fov_deg=10.0, width=96, height=120
    )
    frames = {}
    for aerial in (False, True):
        scene = Scene(camera=cam, sky=Sky(aerial_perspective=aerial), sea=Sea(foam=False))
        with Session(scene, ctx) as s:
            frames[aerial] = s.frame_linear()
            dist = s.sea_distance()
    row = _first_sea_row(dist > 0)
    table = build_aerial(atm, 6.0, SUN, ROUND)
    xy = pixel_rays(cam)[..., :2] * dist[..., None]
    sea = slice(row + 3, None)  # clear of the horizon rows, where sea and sky mix
    want = table.apply(frames[False][sea], xy[sea])
    np.testing.assert_allclose(frames[True][sea], want, rtol=3e-3, atol=1e-5)
    # and the air matters there: the far sea is hazed by several per cent at least
    far = slice(row + 3, row + 10)
    assert np.abs(frames[True][far] / frames[False][far] - 1.0).mean() > 0.03


@pytest.mark.parametrize(("h", "aerial"), [(1000.0, True), (10_000.0, False)])
def test_reference_and_modern_see_the_same_far_sea(ctx, h, aerial):
    # a calm mirror, the sun behind: both pipelines shade each sea point in its own frame and
    # through the same air, so the rows near the horizon agree (a haze-free reference differs
    # from 1 km, where the far sea is all haze; one shading in the eye's frame by tens of per
    # cent from 10 km, where the air would hide it: the far sea's T is 1e-6 there); the sky
    # between the horizontal and the dipped horizon is the horizon's in both
    cam = Camera(eye=(0.0, 0.0, h), look_at=(0.0, 1000.0, h), fov_deg=8.0, width=16, height=400)
    frames = {}
    for pipeline in ("modern", "reference"):
        scene = Scene(
            camera=cam,
            sky=Sky(aerial_perspective=aerial),
            sea=Sea(calm=True, foam=False),
            render=RenderSettings(pipeline=pipeline, spp=1),
        )
        scene.sun.azimuth_deg = 180.0
        with Session(scene, ctx) as s:
            frames[pipeline] = s.frame_linear().mean(axis=1)  # (rows, 3)
            if pipeline == "modern":
                row = _first_sea_row(s.sea_distance() > 0)
    band = slice(row + 2, row + 40)
    np.testing.assert_allclose(frames["reference"][band], frames["modern"][band], rtol=0.03)
    gap = slice(cam.height // 2 + 1, row - 3)
    np.testing.assert_allclose(frames["reference"][gap], frames["modern"][gap], rtol=0.01)


@pytest.mark.parametrize(
    ("args", "toml", "message"),
    [
        (["--earth", "oval"], None, "invalid choice: 'oval'"),
        ([], '[sea]\nearth = "oval"\n', "sea earth must be one of round, flat, not 'oval'"),
        ([], '[sky]\naerial_perspective = "yes"\n', "aerial_perspective"),
    ],
)
def test_bad_switches_exit_2_with_one_line_and_no_output(tmp_path, args, toml, message):
    import subprocess
    import sys

    if toml is not None:
        (tmp_path / "s.toml").write_text(toml)
        args = [*args, "--scene", str(tmp_path / "s.toml")]
    out = tmp_path / "x.png"
    r = subprocess.run(
        [sys.executable, "-m", "seamirror", "render", *args, "-o", str(out)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and message in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 or "usage" in r.stderr
    assert not out.exists()
