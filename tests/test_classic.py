"""The classic multipass pipeline end to end on llvmpipe: debug views against NumPy, the pass
sequence's blend algebra, merged vs unmerged, and the view-independent environment."""

import dataclasses

import moderngl
import numpy as np
import pytest

from seamirror import Camera, RenderSettings, Scene, Sea, Session
from seamirror.camera import pixel_rays, view_projection
from seamirror.polar.mapping import direction, polar_uv
from seamirror.shading.disc import disc_colour
from seamirror.testing.vertex_stage import reflect
from seamirror.vertex.fresnel import fresnel

W, H = 192, 108


def scene(calm=False, **render):
    cam = Camera(eye=(0.0, 0.0, 5.0), look_at=(0.0, 100.0, -6.0), fov_deg=50, width=W, height=H)
    return Scene(
        camera=cam, sea=Sea(calm=calm), render=RenderSettings(**{"pipeline": "classic", **render})
    )


@pytest.fixture
def calm(ctx):
    s = Session(scene(calm=True), ctx)
    yield s
    s.close()


@pytest.fixture
def wavy(ctx):
    s = Session(scene(calm=False), ctx)
    yield s
    s.close()


def sea_pixels(cam):
    """Pixel rays that hit the flat sea well inside the mesh (not the last rows at the horizon)."""
    rays = pixel_rays(cam)
    return rays, rays[..., 2] < -0.02


def test_fresnel_view_of_a_flat_sea_matches_the_exact_fresnel(calm):
    img = calm.frame(debug_view="fresnel")[..., 0] / 255.0
    rays, sea = sea_pixels(calm.camera)
    want = fresnel(-rays[..., 2])  # cos_i = -V.N with N = +Z
    assert np.abs(img[sea] - want[sea]).max() < 2.5 / 255  # quantisation + Gouraud
    assert np.all(img[rays[..., 2] > 0.01] == 0)  # 0 on sky pixels


def test_etex_view_matches_the_polar_map_of_the_reflected_ray(calm):
    img = calm.frame(debug_view="etex") / 255.0
    rays, sea = sea_pixels(calm.camera)
    want = polar_uv(reflect(rays, np.array([0.0, 0.0, 1.0])))
    np.testing.assert_array_less(np.abs(img[..., :2][sea] - want[sea]), 2.5 / 255)
    assert np.all(img[..., 2][sea] == 0)


def test_normal_view_of_a_flat_sea_is_straight_up(calm):
    img = calm.frame(debug_view="normal").astype(int)
    _, sea = sea_pixels(calm.camera)
    assert np.all(np.abs(img[sea][:, :3] - [128, 128, 255]) <= 1)


@pytest.mark.slow
def test_sky_view_puts_the_sun_where_the_camera_sees_it(ctx, tmp_path):
    # look east, a little up, with the sun due east at 8 degrees
    from seamirror.output import write_exr
    from seamirror.sky.preetham_map import sky_map

    cam = Camera(
        eye=(0, 0, 5.0),
        look_at=(100.0, 0.0, 5.0 + 100 * np.tan(np.radians(8))),
        fov_deg=40,
        width=W,
        height=H,
    )
    sky = tmp_path / "east.exr"
    # the disc is in this map's texels: loading takes it out, the sky pass draws it
    write_exr(sky, sky_map(90.0, 8.0, size=512).radiance)
    sc = Scene(camera=cam, sea=Sea(calm=True), render=RenderSettings(pipeline="classic"))
    sc.sun.azimuth_deg, sc.sun.elevation_deg = 90.0, 8.0
    looked_up = Session(
        dataclasses.replace(sc, sky=dataclasses.replace(sc.sky, env_path=str(sky))), ctx
    )
    built_in = Session(sc, ctx)  # draws the disc analytically instead
    try:
        views = [looked_up.frame(), built_in.frame()]
    finally:
        looked_up.close()
        built_in.close()
    for img in views:
        img = img[..., :3].astype(int).sum(axis=-1)
        img[pixel_rays(cam)[..., 2] < 0] = 0  # the calm sea mirrors the sun: the sky only
        row, col = np.unravel_index(np.argmax(img), img.shape)
        assert abs(col - (W - 1) / 2) <= 2 and abs(row - (H - 1) / 2) <= 2
    # and the polar map's own sun texel is in the east
    s_, t_ = polar_uv(direction(90.0, 8.0))
    assert s_ > 0.85 and abs(t_ - 0.5) < 1e-9


def test_the_sun_disc_has_its_angular_size(ctx):
    cam = Camera(
        eye=(0, 0, 5.0),
        look_at=(0.0, 100.0, 5.0 + 100 * np.tan(np.radians(30))),
        fov_deg=4.0,
        width=W,
        height=H,
    )  # 4 degrees over 108 rows
    sc = Scene(camera=cam, sea=Sea(calm=True), render=RenderSettings(pipeline="classic"))
    sc.sun.azimuth_deg, sc.sun.elevation_deg = 0.0, 30.0
    s = Session(sc, ctx)
    try:
        # the disc shows its transmitted colour held in the filmic shoulder (~ 245, 241, 232
        # at 30 degrees); the aureole around it clips whiter, the sky beyond it ~ 158
        colour = np.array(disc_colour(s.inputs.sun_radiance, s.inputs.exposure)) * 255
        img = s.frame()[..., :3].astype(int)
        white = (np.abs(img - colour).max(axis=-1) <= 2).sum()
    finally:
        s.close()
    px = H / 4.0  # pixels per degree
    disc = np.pi * (0.533 / 2 * px) ** 2
    assert disc * 0.8 < white < disc * 1.25


def test_pass_sequence_follows_the_blend_algebra(wavy):
    wavy.set_render(merged=False)
    f0, f1, f2, f3, f4 = (wavy.frame(last_pass=p, sky=False).astype(int) for p in range(5))
    sea = f1[..., 3] > 0
    assert sea.mean() > 0.3
    assert np.all(f1[sea] >= f0[sea])  # + bump elevation
    assert np.all(f2[..., :3] <= f1[..., :3])  # reverse subtract: dst - src
    assert (f2[..., :3] < f1[..., :3]).mean() > 0.3
    assert np.all(f3[..., :3] <= f2[..., :3] + 1)  # x environment (<= 1)
    assert np.array_equal(f3[..., 3], f2[..., 3])  # alpha keeps F for pass 4
    assert np.all(f4[..., :3] >= f3[..., :3])  # + sun term
    assert (f4[..., :3] > f3[..., :3]).any()
    # the bump-mapped Fresnel is not the per-vertex one: the emboss did something
    assert np.abs(f2[sea][:, 0] - f0[sea][:, 0]).mean() > 1.0


def test_merged_equals_unmerged_within_quantisation(wavy):
    wavy.set_render(merged=False)
    unmerged = wavy.frame().astype(int)
    wavy.set_render(merged=True)
    merged = wavy.frame().astype(int)
    assert np.abs(merged[..., :3] - unmerged[..., :3]).max() <= 2


def test_a_calm_sea_cancels_the_emboss(calm):
    calm.set_render(merged=False)
    f0 = calm.frame(last_pass=0, sky=False).astype(int)
    f2 = calm.frame(last_pass=2, sky=False).astype(int)
    assert np.abs(f2 - f0).max() <= 1


def test_moving_the_eye_never_rebuilds_the_environment(wavy):
    env = wavy.pipeline.renderer.env
    glo = env.glo

    def refuse(*args, **kwargs):
        raise AssertionError("environment texture re-uploaded")

    env.write = refuse
    images = []
    for eye in ((0, 0, 5.0), (40, -30, 12.0), (-80, 200, 3.0)):
        wavy.move_camera(eye=eye)
        images.append(wavy.frame())
    assert wavy.pipeline.renderer.env.glo == glo and wavy.pipeline.renderer.env_uploads == 1
    assert not np.array_equal(images[0], images[1])


@pytest.mark.slow
def test_same_scene_same_bytes(ctx):
    a = Session(scene(), ctx)
    b = Session(scene(), ctx)
    try:
        assert np.array_equal(a.frame(0.7), b.frame(0.7))
    finally:
        a.close()
        b.close()


def test_time_animates_the_sea(wavy):
    assert not np.array_equal(wavy.frame(0.0), wavy.frame(0.5))


def test_session_refuses_a_new_image_size(wavy):
    with pytest.raises(ValueError):
        wavy.move_camera(width=64)
    assert (wavy.camera.width, wavy.camera.height) == (
        wavy.scene.camera.width,
        wavy.scene.camera.height,
    )


def test_the_first_frame_of_a_session_is_like_any_other(wavy):
    # texture updates must not change filtering state (moderngl's build_mipmaps resets it)
    first = wavy.frame(0.3)
    assert np.array_equal(wavy.frame(0.3), first)
    assert wavy.pipeline.renderer.bump.filter[0] == moderngl.LINEAR_MIPMAP_NEAREST


@pytest.mark.slow
@pytest.mark.parametrize("fov", [50.0, 110.0])
def test_waves_never_open_gaps_at_the_screen_edges(ctx, fov):
    cam = Camera(eye=(0.0, 0.0, 5.0), look_at=(0.0, 100.0, -6.0), fov_deg=fov, width=W, height=H)
    s = Session(
        Scene(camera=cam, sea=Sea(wind_speed=10.0), render=RenderSettings(pipeline="classic")), ctx
    )
    try:
        below = pixel_rays(cam)[..., 2] < -0.05
        for t in (0.0, 2.5, 5.0, 7.5):
            assert np.all(s.frame(t, sky=False)[..., 3][below] > 0), f"sea gap at t = {t}"
    finally:
        s.close()


@pytest.mark.slow
def test_multisampling_smooths_edges_without_changing_the_picture(ctx):
    plain = Session(scene(), ctx)
    aa = Session(
        dataclasses.replace(scene(), render=RenderSettings(pipeline="classic", samples=4)), ctx
    )
    try:
        a, b = plain.frame(0.5).astype(int), aa.frame(0.5).astype(int)
        aa.set_render(merged=False)
        c = aa.frame(0.5).astype(int)
    finally:
        plain.close()
        aa.close()
    assert np.abs(a - b)[..., :3].mean() < 2.0  # the same scene
    assert not np.array_equal(a, b)  # but resolved from several samples a pixel
    assert np.abs(b - c)[..., :3].max() <= 2  # merged == unmerged holds per sample too


def test_water_colour_is_albedo_times_the_mean_sky():
    from seamirror.shading.water import water_colour

    env = np.zeros((64, 64, 4), np.uint8)
    env[..., :3] = (51, 102, 204)
    w = water_colour(env, (0.1, 0.2, 0.5), 0.29)
    np.testing.assert_allclose(w, (0.1 * 0.2, 0.2 * 0.4, 0.5 * 0.8), rtol=1e-12)


def test_final_pixels_are_the_blend_algebra_of_fresnel_env_and_water(ctx):
    from seamirror.gl.classic import ClassicRenderer
    from seamirror.sea.frame import sea_frame

    env = np.zeros((64, 64, 4), np.uint8)
    env[..., :3] = (180, 150, 120)  # uniform sky, no sun term
    r = ClassicRenderer(ctx, W, H, env)
    cam = scene().camera
    water = (0.05, 0.10, 0.20)
    try:
        frame = sea_frame(cam, (64, 48), None, 0.0)
        mvp = view_projection(cam)
        f = r.draw(frame, mvp, cam.eye, debug_view="fresnel")[..., 0] / 255.0
        img = r.draw(frame, mvp, cam.eye, water=water, sky=False)[..., :3].astype(float)
    finally:
        r.release()
    sea = f > 0
    want = f[..., None] * np.array([180, 150, 120]) + (1 - f[..., None]) * np.array(water) * 255
    assert np.abs(img[sea] - want[sea]).max() <= 2.0  # three 8-bit roundings


@pytest.mark.slow
def test_the_sun_term_spreads_with_the_seas_roughness(ctx):
    from seamirror.inputs import build_waves
    from seamirror.polar.classic import glint_sigma
    from seamirror.sea.frame import unresolved_mss

    spreads = []
    for wind in (3.0, 14.0):
        sc = scene()
        sc.sea.wind_speed = wind
        s = Session(sc, ctx)
        try:
            spreads.append((s.pipeline.env_rgba[..., 3] > 128).sum())
            mss = unresolved_mss(build_waves(sc))
        finally:
            s.close()
        # the lobe's half-maximum disc holds ~ pi (1.18 sigma)^2 sr; in texels of the map
        # near the sun, each of solid angle sin(theta) / (theta (n k)^2)
        from seamirror.polar.mapping import polar_uv, texel_solid_angle, uv_to_pixel

        n = s.pipeline.env_rgba.shape[0]
        col, row = np.round(uv_to_pixel(polar_uv(s.env.sun_direction), n)).astype(int)
        expected = np.pi * (1.1774 * glint_sigma(mss)) ** 2 / texel_solid_angle(n)[row, col]
        assert spreads[-1] == pytest.approx(expected, rel=0.15)
    assert spreads[1] > 1.5 * spreads[0]
