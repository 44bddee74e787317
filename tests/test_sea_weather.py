"""Finite depth (dispersion, TMA), swell systems, Beaufort presets: against closed forms and
published tables written here independently of the code."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seamirror.cli import main
from seamirror.scene import Camera, Scene, Sea, Swell
from seamirror.session import Session
from seamirror.waves.beaufort import BEAUFORT, preset
from seamirror.waves.ocean import OceanWaves
from seamirror.waves.spectrum import WindSea

G = 9.80665


# -- finite depth ------------------------------------------------------------------------------
@pytest.mark.parametrize("h", [2.0, 10.0, 50.0])
def test_long_waves_travel_at_the_shallow_water_speed(h):
    sea = WindSea(7.0, depth_m=h)
    k = np.array([1e-4, 1e-3, 1e-2]) / h  # k h << 1
    c = sea.phase_speed(k)
    assert c == pytest.approx(np.full(3, math.sqrt(G * h)), rel=2e-5)
    # and short ones do not feel the bottom: c = sqrt(g / k) (gravity range)
    k_short = 30.0 / h
    assert sea.phase_speed(k_short) == pytest.approx(math.sqrt(G / k_short), rel=2e-3)


def _phi(wh):  # Kitaigorodskii's factor as Bouws et al. 1985 give it
    if wh <= 1.0:
        return 0.5 * wh * wh
    if wh < 2.0:
        return 1.0 - 0.5 * (2.0 - wh) ** 2
    return 1.0


@pytest.mark.parametrize(
    ("u", "fetch", "h"), [(10.0, 50.0, 8.0), (7.0, None, 4.0), (15.0, 200.0, 30.0)]
)
def test_spectrum_is_the_tma_formula(u, fetch, h):
    sea = WindSea(u, fetch_km=fetch, depth_m=h)
    deep = WindSea(u, fetch_km=fetch)
    wp, alpha, gamma = deep.omega_p, deep.alpha, deep.gamma  # the JONSWAP parameters
    w = np.linspace(0.3 * wp, 4.0 * wp, 97)
    sig = np.where(w <= wp, 0.07, 0.09)
    jonswap = (
        alpha
        * G**2
        * w**-5
        * np.exp(-1.25 * (wp / w) ** 4)
        * gamma ** np.exp(-((w - wp) ** 2) / (2 * sig**2 * wp**2))
    )
    tma = jonswap * np.array([_phi(x * math.sqrt(h / G)) for x in w])
    assert sea.s_omega(w) == pytest.approx(tma, rel=1e-10)
    # in wavenumbers: S(w(k)) dw/dk with w^2 = g k tanh(k h) (1 + (k / 370)^2), the derivative
    # taken numerically here
    k = np.geomspace(0.5 * sea.k_p, 3.0 * sea.k_p, 41)
    om = lambda kk: np.sqrt(G * kk * np.tanh(kk * h) * (1 + (kk / 370.0) ** 2))  # noqa: E731
    dk = 1e-6 * k
    dwdk = (om(k + dk) - om(k - dk)) / (2 * dk)
    assert sea.omega(k) == pytest.approx(om(k), rel=1e-12)
    x = np.sqrt(k / sea.k_p)
    cut = np.exp(-sea.inverse_wave_age / math.sqrt(10) * np.maximum(x - 1, 0))
    assert sea.f_long(k) == pytest.approx(sea.s_omega(om(k)) * dwdk * cut, rel=1e-6)
    # the peak wavenumber solves the finite-depth dispersion
    assert G * sea.k_p * math.tanh(sea.k_p * h) == pytest.approx(sea.omega_p**2, rel=1e-12)


def test_depth_lowers_the_sea_and_a_deep_value_is_todays_sea():
    deep, today = WindSea(10.0, depth_m=None), WindSea(10.0)
    k = np.geomspace(1e-3, 1e3, 500)
    assert np.array_equal(deep.f(k), today.f(k))
    very_deep = WindSea(10.0, depth_m=1e4)
    assert very_deep.f(k) == pytest.approx(today.f(k), rel=1e-9)
    assert WindSea(10.0, depth_m=5.0).hs() < 0.8 * today.hs()
    # the synthesis follows: the same tile bytes for the default sea
    a = OceanWaves.from_sea(Sea(wind_speed=10.0))
    b = OceanWaves.from_sea(Sea(wind_speed=10.0, depth_m=None))
    assert np.array_equal(a.band_tiles(1.5)[0].fields["h"], b.band_tiles(1.5)[0].fields["h"])


def test_tiles_advance_at_the_finite_depth_dispersion_and_still_loop():
    h = 6.0
    model = OceanWaves.from_sea(Sea(wind_speed=8.0, depth_m=h))
    s = model._synths[0]
    want = np.sqrt(G * s.k * np.tanh(s.k * h) * (1 + (s.k / 370.0) ** 2))
    assert s.omega == pytest.approx(want, rel=1e-12)
    looped = OceanWaves.from_sea(Sea(wind_speed=8.0, depth_m=h), period=20.0)
    a = looped.band_tiles(0.7)[0].fields["h"]
    b = looped.band_tiles(20.7)[0].fields["h"]
    assert np.allclose(a, b, atol=1e-5)


# -- swell -------------------------------------------------------------------------------------
SWELL = Swell(hs_m=1.5, tp_s=12.0, from_deg=270.0, spreading=40.0, gamma=7.0)


@pytest.mark.parametrize("depth", [None, 25.0])
def test_each_swell_carries_its_height_and_travels_away_from_where_it_comes(depth):
    sea = WindSea(6.0, depth_m=depth, swells=(SWELL,))
    sw = sea.swells[0]
    # 4 sqrt of the directional spectrum's integral over the plane is H_s (a 2-D quadrature,
    # independent of the 1-D scaling the code does)
    kp = sw.k_p
    ks = np.linspace(-4 * kp, 4 * kp, 1601)
    kx, ky = np.meshgrid(ks, ks)
    psi = sw.psi(kx, ky)
    m0 = psi.sum() * (ks[1] - ks[0]) ** 2
    assert 4 * math.sqrt(m0) == pytest.approx(SWELL.hs_m, rel=0.02)
    # from the west: all of it travels east (+x)
    assert (psi * kx).sum() > 0.9 * (psi * np.hypot(kx, ky)).sum()
    # the peak wavelength follows the dispersion: g k tanh(k h) = (2 pi / T)^2
    th = 1.0 if depth is None else math.tanh(kp * depth)
    assert G * kp * th == pytest.approx((2 * math.pi / 12.0) ** 2, rel=1e-9)
    # heights add in variance: Hs^2 = Hs_wind^2 + Hs_swell^2
    assert sea.hs() ** 2 == pytest.approx(WindSea(6.0, depth_m=depth).hs() ** 2 + 1.5**2, rel=0.01)


@pytest.mark.parametrize("lam", [1.0, 3.0])
def test_an_ochi_hubble_swell_has_its_shape_and_height(lam):
    sw = Swell(hs_m=2.5, tp_s=11.0, from_deg=45.0, ochi_lambda=lam)
    sea = WindSea(5.0, swells=(sw,))
    comp = sea.swells[0]
    wp = 2 * math.pi / 11.0
    w = np.linspace(0.6 * wp, 1.9 * wp, 60)  # below the tail's fade at 2 w_p
    # Ochi & Hubble 1976, one component: (1/4) ((4 lam + 1)/4 wp^4)^lam / Gamma(lam)
    # Hs^2 / w^(4 lam + 1) exp(-(4 lam + 1)/4 (wp/w)^4)
    q = 4 * lam + 1
    oh = (
        0.25
        * (q / 4 * wp**4) ** lam
        / math.gamma(lam)
        * 2.5**2
        / w**q
        * np.exp(-q / 4 * (wp / w) ** 4)
    )
    ratio = comp.s_omega(w) / oh
    assert ratio == pytest.approx(np.full_like(w, ratio[0]), rel=1e-9)
    assert ratio[0] == pytest.approx(1.0, rel=0.03)  # the fade above 2 w_p holds little
    k = np.geomspace(1e-3 * comp.k_p, 1e3 * comp.k_p, 200001)
    assert 4 * math.sqrt(np.trapezoid(comp.f(k), k)) == pytest.approx(2.5, rel=1e-3)


def test_band_variances_with_swell_sum_to_the_spectrum_integral():
    model = OceanWaves.from_sea(Sea(wind_speed=7.0, swell=(SWELL, Swell(0.8, 9.0, 150.0))))
    sea = model.spectrum
    kk = np.geomspace(1e-3 * sea.k_peak_min, model.bump.k_hi, 200001)
    fk = sea.f(kk)
    resolved = sum(b.variance for b in [*model.cascades, model.bump])
    assert resolved == pytest.approx(np.trapezoid(fk, kk), rel=0.015)
    for band in [*model.cascades, model.bump]:
        inside = (kk >= band.k_lo) & (kk < band.k_hi)
        want = np.trapezoid(fk[inside], kk[inside])
        assert band.variance == pytest.approx(want, rel=0.03, abs=1e-4 * resolved)
    # the coarsest tile spans the swell's peak at least 8 times
    assert model.cascades[0].tile_m >= 8 * 2 * math.pi / sea.swells[0].k_p * 0.999
    # and the realised sea travels east where the swell dominates (its peak ring)
    kx = np.concatenate([s.kx for s in model._synths])
    k = np.concatenate([s.k for s in model._synths])
    fwd = np.concatenate([np.abs(s._h0) ** 2 for s in model._synths])  # travels along +k
    back = np.concatenate([np.abs(s._h0m) ** 2 for s in model._synths])  # along -k
    ring = np.abs(k / sea.swells[0].k_p - 1) < 0.15
    assert ring.sum() > 20
    east = ((fwd - back) * kx)[ring].sum()
    assert east > 0.8 * ((fwd + back) * k)[ring].sum()


def test_swell_slope_split_follows_its_direction():
    # a swell across the wind puts its slope across, one along puts it along
    across = WindSea(3.0, 0.0, swells=(Swell(2.0, 10.0, 90.0, 60.0),))
    along = WindSea(3.0, 0.0, swells=(Swell(2.0, 10.0, 0.0, 60.0),))
    base = WindSea(3.0, 0.0).band_slope_split(0.0, 0.1)
    a1, c1 = across.band_slope_split(0.0, 0.1)
    a2, c2 = along.band_slope_split(0.0, 0.1)
    assert c1 - base[1] > 10 * (a1 - base[0]) > 0
    assert a2 - base[0] > 10 * (c2 - base[1]) > 0


@pytest.mark.slow
def test_a_swell_from_the_command_line_and_a_scene_file(tmp_path):
    (tmp_path / "s.toml").write_text(
        "[sea]\ndepth_m = 40.0\n[[sea.swell]]\nhs_m = 2.0\ntp_s = 14.0\nfrom_deg = 300.0\n"
        "[[sea.swell]]\nhs_m = 0.5\ntp_s = 8.0\nfrom_deg = 10.0\nspreading = 20.0\n"
        "ochi_lambda = 2.0\n"
    )
    from seamirror.scene_file import load_scene

    sea = load_scene(tmp_path / "s.toml").sea
    assert sea.depth_m == 40.0 and sea.swell == (
        Swell(2.0, 14.0, 300.0),
        Swell(0.5, 8.0, 10.0, 20.0, ochi_lambda=2.0),
    )
    out = tmp_path / "w"
    assert (
        main(
            [
                "waves",
                "--size",
                "16",
                "--swell",
                "2,14,300",
                "--swell",
                "0.5,8,10",
                "--depth",
                "40",
                "--quiet",
                "-o",
                str(out),
            ]
        )
        == 0
    )
    import json

    meta = json.loads((out / "waves.json").read_text())
    assert [s["tp_s"] for s in meta["spectrum"]["swells"]] == [14.0, 8.0]
    assert meta["spectrum"]["depth_m"] == 40.0


# -- Beaufort ----------------------------------------------------------------------------------
# WMO probable wave heights (m) and the wind ranges (m/s), retyped from the published table
WMO = {
    1: 0.1,
    2: 0.2,
    3: 0.6,
    4: 1.0,
    5: 2.0,
    6: 3.0,
    7: 4.0,
    8: 5.5,
    9: 7.0,
    10: 9.0,
    11: 11.5,
    12: 14.0,
}
RANGES = {
    0: (0.0, 0.2),
    1: (0.3, 1.5),
    2: (1.6, 3.3),
    3: (3.4, 5.4),
    4: (5.5, 7.9),
    5: (8.0, 10.7),
    6: (10.8, 13.8),
    7: (13.9, 17.1),
    8: (17.2, 20.7),
    9: (20.8, 24.4),
    10: (24.5, 28.4),
    11: (28.5, 32.6),
    12: (32.7, 36.9),
}


@pytest.mark.parametrize("force", range(13))
def test_beaufort_wind_is_mid_range_and_the_sea_has_the_wmo_height(force):
    u, fetch = preset(force)
    lo, hi = RANGES[force]
    assert u == pytest.approx(0.5 * (lo + hi), abs=1e-9)
    assert BEAUFORT[force][:2] == (lo, hi)
    if force == 0:
        assert fetch is None and u < 0.5  # glassy: a mirror
        return
    hs = WindSea(u, fetch_km=fetch).hs()
    pm = WindSea(u).hs()
    if fetch is None:  # the table is above even the fully developed sea: that is the sea
        assert pm <= WMO[force]
    else:
        assert hs == pytest.approx(WMO[force], rel=0.005)


def test_the_scenes_preset_table_is_what_the_fetch_laws_give():
    # a scene applies BEAUFORT_PRESETS without building a spectrum: each row must be preset()'s
    from seamirror.constants import BEAUFORT_PRESETS

    assert BEAUFORT_PRESETS == {force: preset(force) for force in range(13)}
    sea = Sea(beaufort=8)
    sea.validate()
    assert (sea.wind_speed, sea.fetch_km) == preset(8)


@pytest.mark.slow
@pytest.mark.parametrize("u", [5.0, 10.0, 15.0, 20.0])
def test_fully_developed_seas_have_pierson_moskowitz_height(u):
    # from the synthesised surface: 4 sigma of the realised heights, every band, four seeds
    var = []
    for seed in range(4):
        model = OceanWaves.from_sea(Sea(wind_speed=u, seed=seed))
        tiles = model.band_tiles(0.0, ("h",), ("h",))
        var.append(sum(float(np.var(t.fields["h"].astype(np.float64))) for t in tiles))
    hs = 4 * math.sqrt(np.mean(var))
    assert hs == pytest.approx(0.21 * u * u / G, rel=0.10)


def test_beaufort_on_the_command_line_and_in_a_scene(tmp_path):
    from seamirror.cli import _Parser
    from seamirror.cli.scene_args import add_scene_options, scene_from_args

    p = _Parser()
    add_scene_options(p)
    scene = scene_from_args(p.parse_args(["--beaufort", "8"]))
    assert (scene.sea.wind_speed, scene.sea.fetch_km) == preset(8)
    (tmp_path / "b.toml").write_text("[sea]\nbeaufort = 10\n")
    scene = scene_from_args(p.parse_args(["--scene", str(tmp_path / "b.toml")]))
    assert scene.sea.wind_speed == preset(10)[0]
    # a --wind given replaces the file's force
    scene = scene_from_args(p.parse_args(["--scene", str(tmp_path / "b.toml"), "--wind", "3"]))
    assert scene.sea.wind_speed == 3.0 and scene.sea.beaufort is None
    assert Scene(sea=Sea(beaufort=0)).validate().sea.wind_speed < 0.5


@pytest.mark.slow
def test_bench_reports_the_frame_with_swell(capsys):
    import json

    assert (
        main(
            [
                "bench",
                "--json",
                "--frames",
                "2",
                "--frames-only",
                "--size",
                "64x36",
                "--grid",
                "8x6",
            ]
        )
        == 0
    )
    report = json.loads(capsys.readouterr().out)
    w = report["weather"]
    assert w["swell"] == [[1.5, 12.0, 270.0, 30.0, 7.0, None]] and w["frames"] == 2
    plain = w["ms_median_without_swell"]
    assert plain > 0 and w["budget_ratio"] == 1.15
    # today's frame (no foam, no swell) against foam, swell and both, from one run
    for key, ratio in (
        ("ms_median_with_swell", "swell_ratio"),
        ("ms_median_with_foam", "foam_ratio"),
        ("ms_median_with_foam_and_swell", "foam_swell_ratio"),
    ):
        assert w[key] > 0 and w[ratio] == pytest.approx(w[key] / plain, rel=1e-3)
    assert set(w["cpu_ratios"]) == {"foam", "swell", "foam_swell", "clearance"}
    assert report["foam"]["ratio"] == w["foam_ratio"]
    # the sparkles' and circumsolar rings' cost, from the same blocks (issue 17's budget)
    g = report["glitter"]
    assert g["on_ms_median"] == plain and g["off_ms_median"] > 0 and g["budget_ratio"] == 1.15
    assert g["ratio"] == pytest.approx(plain / g["off_ms_median"], rel=1e-3)


def test_bench_times_the_weather_alone(capsys, tmp_path):
    """``bench --only weather``: the weather block alone (no pipeline rows, no CPU extras),
    its ratios from one run, the load average it ran under; in a table or as JSON."""
    import json

    small = ["--frames", "2", "--size", "64x36", "--grid", "8x6"]
    out = tmp_path / "weather.json"
    assert main(["bench", "--only", "weather", *small, "-o", str(out)]) == 0
    table = capsys.readouterr().out
    report = json.loads(out.read_text())
    assert set(report) == {"weather", "machine"}
    w = report["weather"]
    assert w["width"] == 64 and w["grid"] == [8, 6] and w["frames"] == 2
    assert w["foam_swell_ratio"] == pytest.approx(
        w["ms_median_with_foam_and_swell"] / w["ms_median_without_swell"], rel=1e-3
    )
    assert len(report["machine"]["load_average"]) == 3
    assert set(w["cpu_min_ratios"]) == {"foam", "swell", "foam_swell", "clearance"}
    assert all(r > 0 for r in w["cpu_min_ratios"].values())
    assert "load average" in table and "+ foam + swell" in table and "CPU-time ratios" in table
    assert "fastest frames' CPU" in table
    assert "median" not in table.split("\n", 2)[2]  # no pipeline rows after the header
    # the other timings are not combined with it: one line, exit 2
    assert main(["bench", "--only", "weather", "--animate", *small]) == 2
    assert "--only weather" in capsys.readouterr().err


def test_the_grid_carries_a_long_swell_as_the_pixels_would():
    """The coarsest cascades (shortest wave >= 100 m: a 14 s swell's) come to the sea pass from
    the grid points (grid_stats.frag) instead of one texture each per pixel: the shaded
    normals agree with the per-pixel path to well under the swell's own slope (~0.02)."""
    import seamirror.pipelines.modern as modern

    scene = Scene(
        camera=Camera(width=160, height=90, eye=(0.0, 0.0, 8.0), look_at=(0.0, 200.0, -4.0)),
        sea=Sea(wind_speed=7.0, foam=False, swell=(Swell(2.0, 14.0, 270.0),)),
    ).validate()

    def normals(limit: float) -> tuple[int, np.ndarray]:
        old, modern.GRID_WAVE_M = modern.GRID_WAVE_M, limit
        try:
            with Session(scene) as s:
                n = s.pipeline.draw_linear(s.camera, 3.0, "normal")[..., :2] * 2.0 - 1.0
                return s.pipeline.grid_bands, n
        finally:
            modern.GRID_WAVE_M = old

    count_pixel, per_pixel = normals(1e9)
    count_grid, grid = normals(modern.GRID_WAVE_M)
    assert count_pixel == 0 and count_grid == 2
    sea = np.abs(per_pixel).sum(axis=-1) > 0
    near = sea.copy()
    near[: scene.camera.height // 2] = False
    assert near.mean() > 0.3
    assert np.abs(grid - per_pixel)[near].mean() < 2.5e-4  # measured 1.0e-4
    assert np.abs(grid - per_pixel)[sea].mean() < 4e-4  # measured 1.4e-4
    # read where the pixel's rest point lies on the grid: one grid point off gives 7e-4
    assert np.sqrt(np.mean((grid - per_pixel)[near] ** 2)) < 2.5e-4  # measured 1.3e-4
    # the defaults' sea has no such cascade: its pixels are drawn as before
    with Session(Scene(camera=scene.camera).validate()) as s:
        assert s.pipeline.grid_bands == 0


def test_a_glassy_sea_below_the_whitecaps_onset_has_no_foam(ctx):
    """Force 1 (0.9 m/s) is below Callaghan's onset: the target coverage is 0, so the frame is
    the frame without foam, byte for byte (the thresholds once sat on the slope floor and
    whitened the whole sea)."""
    from seamirror.shading.foam import target_coverage

    assert target_coverage(0.9) == 0.0 and target_coverage(7.0) > 0.0
    cam = Camera(eye=(0.0, 0.0, 10.0), look_at=(0.0, 400.0, -12.0), width=96, height=54)
    frames = []
    for foam in (True, False):
        scene = Scene(camera=cam, sea=Sea(beaufort=1, foam=foam, seed=3)).validate()
        with Session(scene, ctx=ctx) as s:
            frames.append(s.frame(10.0))
    assert np.array_equal(frames[0], frames[1])
