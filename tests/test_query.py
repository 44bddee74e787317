"""The surface as data: the query agrees with the reference tracer's hits, with the modern
mesh's distances read back, with its own forward map (the inversion) and with finite
differences of itself in space (normals) and time (velocity)."""

from __future__ import annotations

import numpy as np
import pytest

import seamirror
from seamirror.camera import pixel_rays
from seamirror.errors import SeamirrorError
from seamirror.inputs import _ocean, build_inputs
from seamirror.query import SurfaceQuery, surface_at
from seamirror.reference.surface import _sample, ocean_surface
from seamirror.reference.tracer import Tracer
from seamirror.scene import Camera, RenderSettings, Scene, Sea, Sky
from seamirror.shading.water import water_radiance


@pytest.fixture(scope="module")
def waves():
    return _ocean(10.0, 200.0, 1)


@pytest.mark.slow
def test_the_reference_tracers_hits_lie_on_the_queried_surface(ctx):
    scene = Scene(
        camera=Camera(width=48, height=27), sky=Sky(map_size=128), sea=Sea(wind_speed=10.0)
    ).validate()
    inputs = build_inputs(scene)
    env = inputs.env
    tr = Tracer(
        ctx,
        48,
        27,
        env,
        inputs.sun_direction,
        inputs.sun_radiance,
        water_radiance(env.radiance, scene.sea.water_albedo, env.k),
    )
    tr.set_surface(ocean_surface(inputs.waves, 1.3))
    _, _, depth = tr.render(scene.camera, 1, jitter=False)
    tr.release()
    hit = depth > 0
    assert hit.sum() > 0.3 * hit.size
    p = np.asarray(scene.camera.eye) + depth[hit][:, None] * pixel_rays(scene.camera)[hit]
    s = surface_at(inputs.waves, p[:, 0], p[:, 1], 1.3)
    gap = p[:, 2] - s.height
    # the tracer stops within 0.5 mm + 1e-4 of the distance of the surface; past ~500 m some
    # grazing rays run out of march steps and are "hit where they are" (the tracer's rule)
    dist = depth[hit]
    near = dist < 500.0
    assert near.sum() > 0.25 * hit.size
    assert np.all(np.abs(gap[near]) < 5e-4 + 1e-4 * dist[near]), np.abs(gap[near]).max()
    assert np.abs(gap[near]).max() < 2e-3


def test_the_modern_meshs_distances_lie_on_the_queried_mesh_surface(ctx):
    scene = Scene(
        camera=Camera(eye=(3.0, -2.0, 4.0), look_at=(3.0, 20.0, -2.0), width=96, height=54),
        sky=Sky(map_size=128),
        sea=Sea(wind_speed=10.0),
        render=RenderSettings(grid=(1024, 768), time=2.5),
    ).validate()
    with seamirror.Session(scene, ctx=ctx) as session:
        session.frame()
        r = session.pipeline.renderer
        w, h = r.size
        dist = r.read_distance()  # (with a coarse cascade the texel also holds its slope)
        cam = session.camera
        near = (dist > 0) & (dist < 25.0)
        assert near.sum() > 0.3 * near.size
        p = np.asarray(cam.eye) + dist[near][:, None].astype(np.float64) * pixel_rays(cam)[near]
        s = session.surface_at(p[:, 0], p[:, 1])  # the modern session: the mesh's surface
        gap = p[:, 2] - s.height
    # within millimetres (the mesh is flat between vertices a few cm apart here)
    assert np.percentile(np.abs(gap), 99) < 3e-3, np.percentile(np.abs(gap), 99)
    assert np.abs(gap).max() < 1e-2
    # the reference surface differs from the mesh's: the choppy displacement and the bump
    full = surface_at(session.inputs.waves, p[:, 0], p[:, 1], 2.5)
    assert np.abs(full.height - s.height).max() > 0.02


@pytest.mark.slow
def test_the_displacement_is_inverted(waves):
    surf = ocean_surface(waves, 0.4)
    rng = np.random.default_rng(5)
    x0 = rng.uniform(-200, 200, (3000, 2))
    disp = sum(_sample(b, x0, (1, 2)) for b in surf.geometry) * surf.choppiness
    h = sum(_sample(b, x0, (0,))[:, 0] for b in surf.geometry)
    x = x0 + disp  # where the water of each rest point is carried
    q = SurfaceQuery(waves, iterations=12)
    s = q.at(x[:, 0], x[:, 1], 0.4)
    assert np.abs(s.rest - x0).max() < 1e-3
    assert np.abs(s.displacement - disp).max() < 1e-3
    bump = _sample(surf.bump, x, (0,))[:, 0]
    assert np.abs(s.height - (h + bump)).max() < 1e-3
    assert s.residual.max() < 1e-4
    # the default (the tracer's three steps) is within millimetres of converged
    d = surface_at(waves, x[:, 0], x[:, 1], 0.4)
    assert np.abs(d.height - s.height).max() < 5e-3
    assert np.percentile(d.residual, 99) < 0.02


def test_the_geometry_surface_inverts_the_cpu_meshes_displacement(waves):
    rng = np.random.default_rng(8)
    x0 = rng.uniform(-100, 100, (500, 2))
    disp, _ = waves.geometry(x0, 1.1)
    x = x0 + disp[:, :2]
    s = SurfaceQuery(waves, "geometry", iterations=12).at(x[:, 0], x[:, 1], 1.1)
    assert np.abs(s.rest - x0).max() < 1e-3
    assert np.abs(s.height - disp[:, 2]).max() < 1e-3
    # the same sea as the reference's (whose tiles are sampled twice as finely: centimetres)
    ref = SurfaceQuery(waves, iterations=12).at(x[:, 0], x[:, 1], 1.1)
    assert np.abs(ref.rest - s.rest).max() < 0.05


def test_normals_and_velocity_are_the_derivatives_of_the_surface(waves):
    q = SurfaceQuery(waves, iterations=12)
    rng = np.random.default_rng(2)
    x, y = rng.uniform(-50, 50, (2, 200))
    t, e = 3.0, 1e-3
    s = q.at(x, y, t)
    hx = (q.at(x + e, y, t).height - q.at(x - e, y, t).height) / (2 * e)
    hy = (q.at(x, y + e, t).height - q.at(x, y - e, t).height) / (2 * e)
    n = np.stack([-hx, -hy, np.ones_like(hx)], -1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    assert np.percentile(np.degrees(np.arccos(np.clip((n * s.normal).sum(-1), -1, 1))), 90) < 1.0
    # velocity: the same rest points' positions a moment apart
    surf = [ocean_surface(waves, t + d) for d in (-e, e)]
    pos = []
    for sf in surf:
        disp = sum(_sample(b, s.rest, (1, 2)) for b in sf.geometry) * sf.choppiness
        h = sum(_sample(b, s.rest, (0,))[:, 0] for b in sf.geometry)
        pos.append(np.column_stack([s.rest + disp, h]))
    fd = (pos[1] - pos[0]) / (2 * e)
    bump_rate = (
        _sample(surf[1].bump, np.column_stack([x, y]), (0,))[:, 0]
        - _sample(surf[0].bump, np.column_stack([x, y]), (0,))[:, 0]
    ) / (2 * e)
    fd[:, 2] += bump_rate
    assert np.abs(s.velocity - fd).max() < 2e-3 * (1 + np.abs(fd).max())
    assert np.abs(s.velocity).max() > 0.2  # a 10 m/s sea moves


def test_shapes_flat_seas_and_bad_input():
    calm = surface_at(None, np.zeros((3, 4)), 1.0, 0.0)
    assert calm.height.shape == (3, 4) and calm.normal.shape == (3, 4, 3)
    assert np.all(calm.height == 0) and np.all(calm.normal[..., 2] == 1)
    with pytest.raises(SeamirrorError, match="'sideways'"):
        SurfaceQuery(None, "sideways")
    with pytest.raises(SeamirrorError, match="finite"):
        surface_at(_ocean(7.0, 200.0, 1), np.nan, 0.0, 0.0)


@pytest.mark.slow
def test_the_guides_examples_run(ctx):
    import re
    from pathlib import Path

    page = Path(__file__).resolve().parents[1] / "docs" / "guide" / "surface.md"
    blocks = re.findall(r"```python\n(.*?)```", page.read_text(), re.S)
    assert len(blocks) == 2
    for block in blocks:
        env: dict = {}
        exec(compile(block, str(page), "exec"), env)
    track = np.array(env["track"])
    assert np.ptp(track[:, 1]) > 0.2  # the buoy bobs
