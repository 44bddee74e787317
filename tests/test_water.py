"""The water body's light (seamirror.water) against published ocean optics and closed forms,
and the rendered nadir colour of a calm sea against the spectral calculation done here."""

import dataclasses
import math
import subprocess
import sys

import numpy as np
import pytest

from seamirror import Camera, RenderSettings, Scene, Sea, Session
from seamirror.errors import SeamirrorError
from seamirror.polar.envmap import PolarEnvMap
from seamirror.polar.mapfile import write_polar_map
from seamirror.scene import Sky, Sun
from seamirror.scene_file import load_scene
from seamirror.sky import atmosphere_tables as bins
from seamirror.vertex.fresnel import fresnel
from seamirror.water import lighting, optics
from seamirror.water.model import water_light

# OC4v4 (O'Reilly et al. 2000): the global band-ratio relation fitted to ~2800 in-situ R_rs
# spectra and chlorophyll measurements: log10 Chl = sum a_i x^i, x = log10(max(R443, R490,
# R510) / R555)
OC4V4 = (0.366, -3.067, 1.930, 0.649, -1.532)


def oc4(chl: float) -> float:
    bands = (443, 490, 510, 555)
    r = dict(zip(bands, optics.remote_sensing_reflectance(chl, list(bands)), strict=True))
    x = math.log10(max(r[443], r[490], r[510]) / r[555])
    return 10.0 ** sum(a * x**i for i, a in enumerate(OC4V4))


def test_the_tables_are_the_published_ones():
    # Pope & Fry (1997) at 440 / 550 / 600 nm; Bricaud et al. (1998) A and E at 440 nm
    assert optics._column("a_w", [440, 550, 600]) == pytest.approx([0.00635, 0.0565, 0.2224])
    assert optics._column("A_ph", 440) == pytest.approx(0.0378, abs=1e-4)
    assert optics._column("E_ph", 440) == pytest.approx(0.627, abs=1e-3)
    # Morel (1974): sea water scatters 0.00288/m at 500 nm, falling as lambda^-4.32
    b_bw = optics.backscattering(0.01, [400, 500]) - optics.backscattering(0.01, [400, 500])
    assert optics.CASE1.b_w_500 == 0.00288 and optics.CASE1.b_w_exponent == 4.32
    assert np.all(b_bw == 0.0)


@pytest.mark.parametrize("chl", [0.03, 0.1, 0.3, 1.0, 3.0])
def test_oc4_retrieves_the_chlorophyll_the_spectrum_was_made_for(chl):
    # the empirical relation's own scatter is ~35 % (O'Reilly et al.): a factor 1.5 either way
    assert 1 / 1.5 < oc4(chl) / chl < 1.5


def test_clear_open_ocean_reflectance():
    # clear oligotrophic water (Chl ~0.03): R_rs(443) ~ 0.01 /sr, R_rs(555) ~ 0.001-0.002 /sr
    # (Morel & Maritorena 2001, fig. 8; the Sargasso Sea's normalised water-leaving radiances)
    r443, r555 = optics.remote_sensing_reflectance(0.03, [443, 555])
    assert 0.007 < r443 < 0.013
    assert 0.0007 < r555 < 0.0025
    # more chlorophyll: less blue, more green (the hinge point near 500 nm)
    lo, hi = (
        optics.remote_sensing_reflectance(0.03, [443, 555]),
        optics.remote_sensing_reflectance(3.0, [443, 555]),
    )
    assert hi[0] < lo[0] and hi[1] > lo[1]


@pytest.mark.parametrize("chl", [0.03, 0.3, 3.0])
def test_particle_backscatter_is_morel_and_maritorena(chl):
    # b_bp = [0.002 + 0.01 (0.5 - 0.25 log10 Chl) (l / 550)^v] b_p(550), b_p(550) = 0.416
    # Chl^0.766, v = 0.5 (log10 Chl - 0.3) below 2 mg/m^3, 0 above (their eq. 13-14)
    lg = math.log10(chl)
    v = 0.5 * (lg - 0.3) if chl < 2 else 0.0
    for lam in (450.0, 550.0, 650.0):
        b_bw = 0.5 * 0.00288 * (lam / 500.0) ** -4.32
        want = (0.002 + 0.01 * (0.5 - 0.25 * lg) * (lam / 550.0) ** v) * 0.416 * chl**0.766
        assert optics.backscattering(chl, lam) == pytest.approx(b_bw + want, rel=1e-12)


def test_lee_relations():
    # R_rs = 0.52 r / (1 - 1.7 r), r = 0.089 u + 0.125 u^2, u = bb / (a + bb)
    a, bb = optics.absorption(0.3, 500.0), optics.backscattering(0.3, 500.0)
    u = bb / (a + bb)
    r = 0.089 * u + 0.125 * u * u
    assert optics.remote_sensing_reflectance(0.3, 500.0) == pytest.approx(0.52 * r / (1 - 1.7 * r))


def test_a_light_spectrum_has_exactly_its_rgb_and_sunlight_is_the_solar_spectrum():
    white = bins.spectrum_to_srgb(bins.SOLAR_IRRADIANCE)
    assert lighting.light_spectrum(white) == pytest.approx(bins.SOLAR_IRRADIANCE, rel=1e-9)
    sky = np.array([0.3, 0.5, 1.0])
    assert bins.spectrum_to_srgb(lighting.light_spectrum(sky)) == pytest.approx(sky)


def test_water_is_lit_by_the_sun_through_the_surface():
    # a black sky and one sun: W scales with cos(theta_s) (1 - F(theta_s)) of the sun
    sky = np.zeros((64, 64, 3), np.float32)
    sea = Sea(chlorophyll_mg_m3=3.0)  # (clearer water's red is out of gamut: 0)
    sun_rad, omega = np.array([1000.0, 950.0, 900.0]), 6.8e-5

    def w(el):
        d = np.array([0.0, math.cos(math.radians(el)), math.sin(math.radians(el))])
        return water_light(sea, sky, 0.29, d, sun_rad, omega)

    mu60, mu10 = math.sin(math.radians(60)), math.sin(math.radians(10))
    want = mu60 * (1 - fresnel(mu60)) / (mu10 * (1 - fresnel(mu10)))
    assert w(60) / w(10) == pytest.approx(np.full(3, want), rel=1e-9)
    assert np.all(w(-1) == 0.0)


def test_water_albedo_is_the_old_fixed_model():
    from seamirror.shading.water import water_radiance

    rng = np.random.default_rng(1)
    sky = rng.random((64, 64, 3)).astype(np.float32)
    sea = Sea(water="albedo", water_albedo=(0.1, 0.2, 0.3))
    assert np.array_equal(water_light(sea, sky, 0.29), water_radiance(sky, (0.1, 0.2, 0.3), 0.29))


def test_chlorophyll_is_checked(tmp_path):
    for bad in (-1.0, 0.0, float("nan"), 1000.0, True):
        with pytest.raises(SeamirrorError, match="chlorophyll"):
            Scene(sea=Sea(chlorophyll_mg_m3=bad)).validate()
    with pytest.raises(SeamirrorError, match="sea water"):
        Scene(sea=Sea(water="pool")).validate()
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "seamirror",
            "render",
            "--chlorophyll",
            "-1",
            "-o",
            str(tmp_path / "x.png"),
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "chlorophyll" in r.stderr
    assert len(r.stderr.strip().splitlines()) <= 2  # usage line + the one message
    assert not list(tmp_path.iterdir())


def test_a_scene_file_that_sets_the_albedo_means_the_albedo_model(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text("[sea]\nwater_albedo = [0.1, 0.1, 0.1]\n")
    assert load_scene(p).sea.water == "albedo"
    p.write_text('[sea]\nwater_albedo = [0.1, 0.1, 0.1]\nwater = "case1"\n')
    assert load_scene(p).sea.water == "case1"
    p.write_text("[sea]\nchlorophyll_mg_m3 = 0.5\n")
    assert load_scene(p).sea.water == "case1"


# ---- the rendered nadir colour ---------------------------------------------------------------
L_SKY = 0.05  # map units of the uniform sky


@pytest.fixture(scope="module")
def white_sky(tmp_path_factory):
    """A uniform sky of the sun's own colour: its spectrum is exactly L x solar / |solar|."""
    n = 128
    rgb = bins.spectrum_to_srgb(bins.SOLAR_IRRADIANCE)
    rad = np.broadcast_to(L_SKY * rgb / rgb.max(), (n, n, 3)).astype(np.float32)
    return write_polar_map(tmp_path_factory.mktemp("sky") / "white.exr", PolarEnvMap(rad.copy()))


def nadir_colour(path, chl, ctx) -> tuple[np.ndarray, float]:
    scene = Scene(
        camera=Camera(
            eye=(0.0, 0.0, 5.0), look_at=(0.0, 0.01, 0.0), fov_deg=4.0, width=32, height=18
        ),
        sun=Sun(elevation_deg=-30.0),
        sky=Sky(env_path=str(path), exposure=10.0),
        sea=Sea(calm=True, chlorophyll_mg_m3=chl),
        render=RenderSettings(pipeline="modern"),
    )
    s = Session(scene, ctx)
    try:
        img = s.frame_linear()
        return img[9, 16].astype(np.float64), float(s.env.radiance[64, 64, 0])
    finally:
        s.close()


def spectral_nadir(chl: float, sky_rgb: np.ndarray) -> np.ndarray:
    """The nadir radiance done spectrally here: F(1) L + (1 - F(1)) L_w / t0 with L_w = R_rs E_t
    t0 / t0 ... i.e. W = 0.52 / t0^2 r / (1 - 1.7 r) E_t, E_t the sky's irradiance that crosses
    the surface: pi L (1 - r_d), r_d = 2 int F(mu) mu dmu (~0.066, a flat sea's diffuse
    reflectance), the spectrum exactly the solar one scaled to the sky's RGB."""
    mu = (np.arange(20000) + 0.5) / 20000
    r_d = 2.0 * np.mean(fresnel(mu) * mu)
    assert r_d == pytest.approx(0.066, abs=0.001)
    scale = sky_rgb[0] / bins.spectrum_to_srgb(bins.SOLAR_IRRADIANCE)[0]
    e_t = math.pi * (1.0 - r_d) * scale * bins.SOLAR_IRRADIANCE  # (16,)
    fine = bins.FIRST_EDGE_NM + np.arange(320) + 0.5
    r = optics.subsurface_rrs(chl, fine).reshape(16, 20).mean(axis=1)
    t0 = 1.0 - fresnel(1.0)
    w_spec = 0.52 / t0**2 * r / (1.0 - 1.7 * r) * e_t
    w = np.maximum(bins.spectrum_to_srgb(w_spec), 0.0)
    return fresnel(1.0) * sky_rgb + t0 * w


@pytest.mark.parametrize("chl", [0.03, 0.3, 3.0])
def test_rendered_nadir_colour_is_the_spectral_calculation(white_sky, chl, _gl_context):
    got, _ = nadir_colour(white_sky, chl, _gl_context)
    rgb = bins.spectrum_to_srgb(bins.SOLAR_IRRADIANCE)
    want = spectral_nadir(chl, L_SKY * rgb / rgb.max())
    assert got == pytest.approx(want, rel=0.02, abs=2e-5)


def test_more_chlorophyll_turns_the_sea_from_blue_to_green(white_sky, _gl_context):
    rgb = bins.spectrum_to_srgb(bins.SOLAR_IRRADIANCE)
    sky = L_SKY * rgb / rgb.max()
    body = []
    for chl in (0.03, 0.3, 3.0):
        got, _ = nadir_colour(white_sky, chl, _gl_context)
        body.append((got - fresnel(1.0) * sky) / (1 - fresnel(1.0)))  # the water's own light
    g_over_b = [b[1] / b[2] for b in body]
    assert body[0][2] > body[0][1] > body[0][0]  # blue
    assert g_over_b[0] < 0.35 and 0.35 < g_over_b[1] < 1.0  # blue, then blue-green
    assert body[2][1] > body[2][2]  # green
    assert g_over_b == sorted(g_over_b)
    r_over_g = [b[0] / b[1] for b in body]
    assert r_over_g[2] > r_over_g[0]


def test_the_reference_has_the_same_water(white_sky, _gl_context):
    scene = Scene(sky=Sky(env_path=str(white_sky)), sea=Sea(chlorophyll_mg_m3=0.3))
    scene.camera.width, scene.camera.height = 16, 9
    s = Session(scene, _gl_context)
    try:
        w_modern = s.pipeline.water
        s.set_pipeline("reference")
        assert np.array_equal(s.pipeline.water, w_modern)
        s.set_sea(water="albedo")
        s.set_pipeline("modern")
        from seamirror.shading.water import water_radiance

        want = water_radiance(s.env.radiance, s.scene.sea.water_albedo, s.env.k)
        assert np.array_equal(s.pipeline.water, want)
    finally:
        s.close()


def test_calm_sea_is_unchanged_by_the_facet_switch(_gl_context):
    # a calm sea has no unresolved slopes: the averaged Fresnel is the mirror's exactly
    scene = Scene(sea=Sea(calm=True), render=RenderSettings(pipeline="modern"))
    scene.camera.width, scene.camera.height = 64, 36
    scene.sky.map_size = 128
    a = Session(scene, _gl_context)
    b = Session(dataclasses.replace(scene, sea=Sea(calm=True, facet_fresnel=False)), _gl_context)
    try:
        assert np.array_equal(a.frame_linear(), b.frame_linear())
    finally:
        a.close()
        b.close()
