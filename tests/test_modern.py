"""The modern pipeline end to end on llvmpipe, against arithmetic done here: a calm sea is
F L_sky(reflected) + (1 - F) W per pixel, its sun image is the sky's disc, the per-pixel slope
variance adds up to the sea's mss at every distance, the GPU tone map is tonemap.py, and the
map is uploaded once."""

import dataclasses
import math

import numpy as np
import pytest

from seamirror import Camera, RenderSettings, Scene, Sea, Session
from seamirror.camera import pixel_rays
from seamirror.errors import SeamirrorError
from seamirror.polar.mapping import direction, polar_uv, texel_directions, texel_solid_angle
from seamirror.sea.earth import curvature, horizon_dip
from seamirror.shading.disc import disc_strip, sky_display
from seamirror.tonemap import to_uint8, tone_map
from seamirror.vertex.fresnel import fresnel

W, H = 320, 180


def scene(calm=False, cam=None, size=256, **sea):
    cam = cam or Camera(
        eye=(0.0, 0.0, 6.0), look_at=(0.0, 100.0, -8.0), fov_deg=50, width=W, height=H
    )
    sc = Scene(camera=cam, sea=Sea(calm=calm, **sea), render=RenderSettings(pipeline="modern"))
    sc.sky.map_size = size
    return sc


def bilinear(img: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """Sample an image-order map (row 0 = north) at polar uv, bilinear, clamped at the edge."""
    n = img.shape[0]
    x = np.clip(uv[..., 0] * n - 0.5, 0, n - 1)
    y = np.clip((1.0 - uv[..., 1]) * n - 0.5, 0, n - 1)
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    x1, y1 = np.minimum(x0 + 1, n - 1), np.minimum(y0 + 1, n - 1)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]
    top = img[y0, x0] * (1 - fx) + img[y0, x1] * fx
    bottom = img[y1, x0] * (1 - fx) + img[y1, x1] * fx
    return top * (1 - fy) + bottom * fy


def water(radiance: np.ndarray, albedo, k=0.29) -> np.ndarray:
    n = radiance.shape[0]
    d = texel_directions(n, k)
    w = texel_solid_angle(n, k) * np.clip(d[..., 2], 0, None)
    return np.asarray(albedo) * (radiance * w[..., None]).sum((0, 1)) / w.sum()


@pytest.fixture(scope="module")
def calm(_gl_context):
    # today's calm-sea checks: the fixed water model, on the seed's flat sea without the air
    # between (asked for)
    sc = scene(calm=True, water="albedo", earth="flat")
    sc.sky.aerial_perspective = False
    s = Session(sc, _gl_context)
    yield s
    s.close()


def test_calm_sea_is_fresnel_times_the_reflected_sky_plus_the_water(calm):
    img = calm.frame_linear()
    rays = pixel_rays(calm.camera)
    sea = rays[..., 2] < -0.01
    reflected = rays * [1, 1, -1]
    sky = bilinear(calm.env.radiance.astype(np.float64), polar_uv(reflected))
    f = fresnel(-rays[..., 2])[..., None]
    want = f * sky + (1 - f) * water(calm.env.radiance, calm.scene.sea.water_albedo)
    # away from the sun's mirror image (the disc is drawn analytically, not in the texels)
    sun = direction(calm.scene.sun.azimuth_deg, calm.scene.sun.elevation_deg)
    off_sun = np.degrees(np.arccos(np.clip(reflected @ sun, -1, 1))) > 1.0
    m = sea & off_sun
    rel = np.abs(img[m] - want[m]) / want[m]
    assert m.sum() > 0.3 * W * H
    assert rel.max() < 0.01
    # the sky above the horizon is the map at the view direction
    up = rays[..., 2] > 0.01
    sky_up = bilinear(calm.env.radiance.astype(np.float64), polar_uv(rays))
    far_from_sun = np.degrees(np.arccos(np.clip(rays @ sun, -1, 1))) > 1.0
    m = up & far_from_sun
    # per pixel: the aureole 1-2 deg from the sun is 100x the far sky, and the GPU's bilinear
    # weights are quantised (1/256 of a texel), so no frame-wide absolute bound fits both
    assert np.all(np.abs(img[m] - sky_up[m]) < 0.01 * sky_up[m])


def _look(at_direction, fov=4.0, w=160, h=90):
    eye = np.array([0.0, 0.0, 6.0])
    return Camera(
        eye=tuple(eye), look_at=tuple(eye + 100 * at_direction), fov_deg=fov, width=w, height=h
    )


def test_the_calm_suns_mirror_image_is_the_skys_disc(_gl_context):
    sc = scene(calm=True)
    sun = direction(sc.sun.azimuth_deg, sc.sun.elevation_deg)
    radius = math.radians(0.533) / 2
    mirror_cam = _look(sun * [1, 1, -1])
    sky_cam = _look(sun)
    with Session(dataclasses.replace(sc, camera=mirror_cam), _gl_context) as s:
        glint = s.frame_linear(debug_view="sun")
        radiance = s.inputs.sun_radiance
        rays = pixel_rays(s.camera)
    with Session(dataclasses.replace(sc, camera=sky_cam), _gl_context) as s:
        disc = s.frame_linear()
        sky_rays = pixel_rays(s.camera)
        env = s.inputs.env
    pixel = math.radians(4.0) / 90
    a = np.arccos(np.clip((rays * [1, 1, -1]) @ sun, -1, 1))  # reflected ray to the sun
    inside, outside = a < radius - pixel, a > radius + pixel
    f = fresnel(-rays[..., 2])[..., None]
    np.testing.assert_allclose(glint[inside], f[inside] * radiance, rtol=1e-3)
    assert np.all(glint[outside] == 0)
    b = np.arccos(np.clip(sky_rays @ sun, -1, 1))
    # the sky's disc by strips (the NumPy twin of disc.glsl's), whose mean is the mirror's
    strips = disc_strip(sky_rays, env.sun_direction, env.disc_radius, env.disc_rows)
    np.testing.assert_allclose(disc[b < radius - pixel], strips[b < radius - pixel], rtol=1e-4)
    np.testing.assert_allclose(
        disc[b < radius - pixel],
        np.broadcast_to(radiance, disc[b < radius - pixel].shape),
        rtol=0.04,  # 10 deg up the lower limb is 3 % dimmer than the upper
    )
    # the same round disc: as many pixels (F removed) within the antialiased rim
    assert (
        abs(
            (glint[..., 1] / (f[..., 0] * radiance[1])).sum()
            - (disc[..., 1] > 0.5 * radiance[1]).sum()
        )
        < 0.05 * inside.sum() + 2
    )


@pytest.fixture(scope="module")
def wavy(_gl_context):
    s = Session(scene(calm=False), _gl_context)
    yield s
    s.close()


@pytest.fixture(scope="module")
def variance_frames(wavy):
    """The variance view from eyes spread over the coarsest tile and over time, so that the
    long waves' local slopes average out near the camera as they do far away."""
    frames, times = [], []
    start = wavy.camera
    for i, (x, y) in enumerate([(0, 0), (137, 61), (274, 190), (53, 311), (199, 257), (331, 97)]):
        t = 0.7 * i
        wavy.move_camera(eye=(x, y, 6.0), look_at=(x, y + 100.0, -8.0))
        frames.append(wavy.frame_linear(t, debug_view="variance"))
        times.append(t)
    wavy.move_camera(eye=start.eye, look_at=start.look_at)
    return np.mean([v[..., 0] + v[..., 1] for v in frames], axis=0), times


@pytest.mark.parametrize("near, far", [(8.0, 20.0), (60.0, 150.0), (600.0, 3000.0)])
def test_per_pixel_slope_variance_adds_up_to_the_seas_mss(wavy, variance_frames, near, far):
    per_pixel, times = variance_frames
    rays = pixel_rays(wavy.camera)
    dist = np.where(rays[..., 2] < 0, 6.0 / np.maximum(-rays[..., 2], 1e-9), np.inf)
    m = (dist > near) & (dist < far)
    assert m.sum() > 500
    # the sea's slope variance: what the synthesised tiles hold, plus the spectrum's residual
    waves = wavy.waves
    held = np.mean(
        [
            sum(
                float(np.mean(b.fields["hx"] ** 2 + b.fields["hy"] ** 2))
                for b in waves.band_tiles(t, ("hx", "hy"))
            )
            for t in times
        ]
    )
    sea = held + waves.mss_residual
    assert per_pixel[m].mean() == pytest.approx(sea, rel=0.05)
    # ... which is the spectrum's mss_total up to this seed's draw of random amplitudes
    # (its third cascade holds 1.3x its expected slope variance; the sea 1.05x)
    assert per_pixel[m].mean() == pytest.approx(waves.mss_total, rel=0.08)


def test_variance_is_resolved_near_and_unresolved_far(wavy):
    rays = pixel_rays(wavy.camera)
    dist = np.where(rays[..., 2] < 0, 6.0 / np.maximum(-rays[..., 2], 1e-9), np.inf)
    v = wavy.frame_linear(debug_view="variance")
    unresolved = v[..., 2]
    near, far = (dist > 8) & (dist < 20), (dist > 1000) & (dist < 1e5)
    residual = wavy.waves.mss_residual
    # near: little beyond the residual is unresolved; far: nearly all of it
    assert unresolved[near].mean() < residual + 0.4 * (wavy.waves.mss_total - residual)
    assert unresolved[far].mean() > 0.9 * wavy.waves.mss_total


@pytest.mark.slow
def test_gpu_tone_map_is_the_numpy_tone_map(wavy):
    shown = wavy.frame(0.5)[..., :3].astype(int)
    linear = wavy.frame_linear(0.5)
    e = wavy.inputs.exposure
    rays = pixel_rays(wavy.camera)
    # the sky as the display draws it: its bright part held (tests/test_sun_display.py); the
    # rows at the horizon, part sea and part sky, left out
    pixel = math.radians(wavy.camera.fov_deg) / wavy.camera.height
    sky, sea = rays[..., 2] > math.sin(pixel), rays[..., 2] < -math.sin(3 * pixel)
    held = np.where(sky[..., None], sky_display(linear, e), linear)
    want = to_uint8(tone_map(held, e)).astype(int)
    # off the sky's disc, whose display image is held at the shoulder (tests/test_modern_disc.py)
    sc = wavy.scene.sun
    sun = direction(sc.azimuth_deg, sc.elevation_deg)
    off = np.arccos(np.clip(rays @ sun, -1, 1)) > math.radians(1.0)
    assert np.abs(shown - want)[off & (sky | sea)].max() <= 1


def test_the_map_is_uploaded_once_whatever_the_eye_does(_gl_context):
    with Session(scene(calm=False), _gl_context) as s:
        for i, eye in enumerate([(0, 0, 6.0), (30, -50, 2.0), (0, 0, 500.0)]):
            s.move_camera(eye=eye)
            s.frame(0.1 * i)
        assert s.pipeline.env_uploads == 1
        assert s.pipeline.renderer.band_uploads == 3  # one per time, not per view


def test_band_textures_are_made_once_and_rewritten_each_time(_gl_context):
    """A new time writes the cascades', the bump's and the foam's textures; it does not make
    them (and their mip chains) again."""
    with Session(scene(calm=False), _gl_context) as s:
        s.frame(0.0)
        r = s.pipeline.renderer
        assert r.foam and r.foam_layers
        made = [t.glo for t in (r.geometry, *r.moments, r.bump, *r.foam_layers)]
        first = s.frame(0.0).copy()
        s.frame(1.5)
        assert [t.glo for t in (r.geometry, *r.moments, r.bump, *r.foam_layers)] == made
        assert r.band_uploads == 2
        np.testing.assert_array_equal(s.frame(0.0), first)


def test_debug_views_are_the_pipelines_own(_gl_context):
    with Session(scene(calm=True), _gl_context) as s:
        with pytest.raises(SeamirrorError, match="bump"):
            s.frame(debug_view="bump")
        f = s.frame(debug_view="fresnel")[..., 0] / 255.0
        rays = pixel_rays(s.camera)
        sea = rays[..., 2] < -0.01
        assert np.abs(f[sea] - fresnel(-rays[..., 2])[sea]).max() < 1.0 / 255
        with pytest.raises(SeamirrorError, match="last_pass"):
            s.frame(last_pass=2)
        s.set_pipeline("classic")
        with pytest.raises(SeamirrorError, match="sun"):
            s.frame(debug_view="sun")


def test_a_calm_sea_far_from_the_origin_looks_the_same(_gl_context):
    # every pass works relative to the eye: 990 km away (inside the scene's 1000 km limit;
    # float32 steps there are 6 cm, as at 1000 km) the sky, the sea and the sun's image are
    # where they are at the origin (float32 world coordinates would move the sun)
    images = []
    for x in (0.0, 7.0e5):
        cam = Camera(
            eye=(x, -x, 6.0), look_at=(x, 100.0 - x, 2.0), fov_deg=30, width=160, height=90
        )
        with Session(scene(calm=True, cam=cam), _gl_context) as s:
            images.append(s.frame_linear())
    np.testing.assert_allclose(images[1], images[0], rtol=1e-3, atol=1e-4)


@pytest.mark.slow
@pytest.mark.parametrize("height", [1.5, 30.0, 1000.0, 10000.0])
def test_the_horizon_has_no_gap_and_no_dark_line(_gl_context, height):
    pixel = math.radians(30.0) / 180
    sc = scene()
    # the round Earth's horizon lies `sink` below the horizontal; pitched so that it runs
    # through the centre of row 42 (the central column): half sea, half sky
    sink = horizon_dip(height, curvature(sc.sea.earth))
    dip = math.tan(math.atan((1.0 - 85.0 / H) * math.tan(math.radians(15.0))) + sink)
    sc.sun.azimuth_deg = 180.0  # behind the camera: no glitter rows, only the sea and sky
    fres, lum = [], []
    with Session(sc, _gl_context) as s:
        # several places and times, so the waves' own bands average out of the row means
        for i, x in enumerate((0.0, 137.0, 291.0, 453.0)):
            s.move_camera(
                eye=(x, 0.0, height), look_at=(x, 1000.0, height - 1000.0 * dip), fov_deg=30
            )
            fres.append(s.frame_linear(2.3 * i, debug_view="fresnel")[..., 0])
            lum.append(s.frame_linear(2.3 * i) @ np.array([0.2126, 0.7152, 0.0722]))
        rays = pixel_rays(dataclasses.replace(s.camera, width=W, height=H))
    elevation = np.arcsin(rays[..., 2]) + sink  # from the horizon
    # every pixel a pixel below the horizon is sea, every pixel a pixel above it sky
    for f in fres:
        assert np.all(f[elevation < -pixel] > 0)
        assert np.all(f[elevation > pixel] == 0)
    # no row under the horizon darker than both its neighbours (a dark seam or dotted line)
    rows = np.where((elevation[:, W // 2] < -pixel) & (elevation[:, W // 2] > -12 * pixel))[0]
    mean = np.mean(lum, axis=0)[rows].mean(axis=1)
    # (the waves themselves leave a few per cent of row-to-row variation at a 1.5 m eye)
    dips = (mean[1:-1] < 0.9 * mean[:-2]) & (mean[1:-1] < 0.9 * mean[2:])
    assert not dips.any(), mean
    # the row the horizon halves is half the sea below it and half the sky above it (the
    # central columns: from high up the horizon's image bends toward the edges)
    centre = slice(W // 2 - W // 8, W // 2 + W // 8)
    above, at, below = np.mean(lum, axis=0)[41:44, centre].mean(axis=1)
    assert abs(np.degrees(elevation[42, W // 2])) < 1e-3
    assert abs(at - 0.5 * (above + below)) < 0.15 * abs(above - below)


@pytest.mark.slow
@pytest.mark.parametrize("look_z", [-8.0, 40.0, -400.0])  # horizon in frame, below it, above it
def test_the_sky_rows_leave_the_frame_as_a_full_screen_sky_would(_gl_context, monkeypatch, look_z):
    # the sky pass starts just below the horizon; drawn over the whole screen (behind the sea
    # by depth, as before the restriction) every pixel must come out the same, crests included,
    # but for the rounding of the rays interpolated across a different quad
    import seamirror.gl.modern as gl_modern

    cam = Camera(eye=(0.0, 0.0, 2.0), look_at=(0.0, 100.0, look_z), fov_deg=50, width=W, height=H)
    frames = []
    with Session(scene(cam=cam, wind_speed=20.0), _gl_context) as s:
        for margin in (gl_modern.SKY_MARGIN_ROWS, 1.0e9):
            monkeypatch.setattr(gl_modern, "SKY_MARGIN_ROWS", margin)
            frames.append((s.frame(1.7), s.frame_linear(1.7)))
    assert np.abs(frames[0][0].astype(int) - frames[1][0]).max() <= 1
    np.testing.assert_allclose(frames[0][1], frames[1][1], rtol=1e-3, atol=1e-5)


@pytest.mark.slow
def test_band_gradients_pick_the_levels_textureLod_would(_gl_context, monkeypatch):
    # the bands are read with textureGrad; written as textureLod at the documented level
    # log2(footprint x texels per metre) (u_band's y) the same shader must give the same pixels
    import seamirror.gl.shaders as shaders

    read_file = shaders._read.__wrapped__

    def textured_lod(name: str) -> str:
        text = read_file(name)
        if name != "modern_shade.glsl":
            return text
        for tile, scale in (("u_band[i]", "u_scale[i]"), ("u_bump", "u_bump_scale")):
            call = f"footprint * {tile}.x), {scale});"  # band_at's footprint in tiles
            assert text.count(call) == 1
            text = text.replace(call, f"log2(footprint * {tile}.y + 1e-30)), {scale});")
        return text.replace("add_band(s, band_at(", "add_band(s, textureLod(")

    frames = []
    for read in (shaders._read, textured_lod):
        monkeypatch.setattr(shaders, "_read", read)
        with Session(scene(wind_speed=12.0), _gl_context) as s:
            frames.append(s.frame_linear(0.9, debug_view="variance"))
    np.testing.assert_allclose(frames[0], frames[1], rtol=1e-4, atol=1e-7)
