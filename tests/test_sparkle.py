"""Sparkles (shading/sparkle.py, gl/shaders/sparkle.glsl): the facet count's statistics, its mean
in modern's images (the smooth lobe), its persistence from frame to frame, and the reference's
traced facets against its own lobe."""

import math

import numpy as np
import pytest

from seamirror import Camera, RenderSettings, Scene, Sea, Session, Sun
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


def _near(pipeline: str = "modern", size=(160, 90), spp: int = 1, sparkles: bool = True) -> Scene:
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
        render=RenderSettings(pipeline=pipeline, spp=spp, sparkles=sparkles),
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
def test_modern_sparkles_average_to_the_lobe_and_persist(_gl_context):
    times = [0.2 * i for i in range(16)]
    with Session(_near(), _gl_context) as s:
        lit = np.array([s.frame_linear(t, debug_view="sun")[..., 1] for t in times])
        next_frame = s.frame_linear(times[5] + 1 / 60, debug_view="sun")[..., 1]
    # the pipeline's build option (bench times the frame both ways): the lobe alone
    with Session(_near(sparkles=False), _gl_context) as s:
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
    # a frame's core holds few lit facets: its sum over the lobe's scattered 0.74..1.52 over six
    # frames (flat facets), so six of them, within 15 % (about 1.5 sigma of their mean; 1.09)
    times = (0.0, 1.1, 2.3, 3.7, 5.3, 7.9)

    def sun_images():
        with Session(_near("reference", (64, 36), 64), _gl_context) as s:
            s.pipeline.quiet = True
            return np.array([s.frame_linear(t, debug_view="sun")[..., 1] for t in times])

    traced = sun_images()
    _smooth(monkeypatch, reference_pipeline)
    lobe = sun_images()
    core = lobe.mean(0) > 0.3 * lobe.mean(0).max()
    assert traced[:, core].sum() == pytest.approx(lobe[:, core].sum(), rel=0.15)
    assert traced[:, core].max() > 10 * lobe[:, core].mean()  # points of light
    # ... spread like the lobe: the facets' slopes have the residual's variance

    def spread(img):
        w = img.sum(0)
        y, x = np.mgrid[: w.shape[0], : w.shape[1]]
        my, mx = (w * y).sum() / w.sum(), (w * x).sum() / w.sum()
        return (w * ((y - my) ** 2 + (x - mx) ** 2)).sum() / w.sum()

    assert spread(traced) == pytest.approx(spread(lobe), rel=0.07)  # measured 1.2 %


class _Waves:
    """The two things sparkle_uniforms reads of a wind sea: the bump tile and the spectrum."""

    class bump:
        tile_m = 8.0

    class spectrum:
        class params:
            k_m, c_m = 370.0, 0.23

        downwind = (0.6, 0.8)


def test_count_cells_are_fixed_on_the_sea_and_do_not_repeat_with_the_lattice():
    size = 16.0
    at = sparkle.sparkle_uniforms(_Waves, (3.0, -2.0), 1.0, 5)
    # the eye moves across the lattice's period boundary: the same sea points, the same cells
    moved = sparkle.sparkle_uniforms(_Waves, (3.0 + 7.9, -2.0 - 8.3), 1.0, 5)
    rng = np.random.default_rng(3)
    world = rng.uniform(-40, 40, (5000, 2))
    a = sparkle.count_cell(world - (3.0, -2.0), size, at)
    b = sparkle.count_cell(world - (3.0 + 7.9, -2.0 - 8.3), size, moved)
    assert np.array_equal(a, b)
    # one period apart (8 m): other cells, other counts
    c = sparkle.count_cell(world + (8.0, 0.0) - (3.0, -2.0), size, at)
    assert np.all(np.any(a != c, axis=-1))
    # the cell is size facets an edge: points 0.2 facet apart along x mostly share it
    d = sparkle.count_cell(world + (0.2 * size * 8.0 / 2048, 0.0) - (3.0, -2.0), size, at)
    assert 0.7 < np.mean(np.all(a == d, axis=-1)) < 0.9


def test_counts_over_many_periods_average_to_lambda():
    """A view over a 200 m square of sea: its counts average to the lobe (mean k = lambda) to
    within their Poisson noise; cells taken modulo the 8 m period repeat 4096 counts (level 5)
    and miss it by their own sampling error."""
    at = sparkle.sparkle_uniforms(_Waves, (0.0, 0.0), 0.0, 1)
    edge = at["u_facet"][0]
    size = 32.0
    n = int(200 / (size * edge))
    g = (np.stack(np.meshgrid(np.arange(n), np.arange(n)), -1) + 0.5) * size * edge - 100.0
    c = sparkle.count_cell(g, size, at)
    lam = 0.05
    k = sparkle.poisson_count(sparkle.cell_uniform(c[..., 0], c[..., 1], 5, 1), lam)
    assert len(np.unique(c.reshape(-1, 2), axis=0)) == n * n
    assert k.mean() / lam == pytest.approx(1.0, abs=4 / math.sqrt(n * n * lam))


def _cells_hit(a: float, b: float, theta: float, rng, trials: int = 4000) -> float:
    """Monte Carlo: unit lattice cells an a x b rectangle at angle theta, placed at random,
    overlaps (points on a fine grid over it, their cells counted)."""
    u, v = np.meshgrid(np.linspace(0, a, 80), np.linspace(0, b, 80))
    pts = np.stack([u.ravel(), v.ravel()], -1)
    rot = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    pts = pts @ rot.T
    total = 0
    for _ in range(trials):
        cells = np.floor(pts + rng.uniform(0, 1, 2)).astype(int)
        total += len(np.unique(cells[:, 0] * 100003 + cells[:, 1]))
    return total / trials


@pytest.mark.parametrize(
    "a, b, theta", [(3.8, 11.3, 0.0), (3.8, 11.3, 0.6), (0.3, 0.5, 1.1), (2.0, 2.0, 0.78)]
)
def test_facets_overlapped_is_the_mean_count_of_cells_a_footprint_cuts(a, b, theta):
    # the footprint's long side lies along the view's azimuth, theta from the lattice's x axis
    want = _cells_hit(b, a, theta, np.random.default_rng(7), trials=1500)
    got = sparkle.facets_overlapped(a * b, a, (math.cos(theta), math.sin(theta)))
    assert got == pytest.approx(want, rel=0.03)


def test_count_cell_and_facets_overlapped_glsl_twins(ctx):
    from gltwin import evaluate

    at = sparkle.sparkle_uniforms(_Waves, (1234.5, -987.25), 3.3, 9)
    rng = np.random.default_rng(11)
    offset = rng.uniform(-30, 30, (512, 2))
    size = np.exp2(rng.integers(0, 8, 512)).astype(float)
    across = rng.uniform(0.1, 60, 512)
    n = across * across / rng.uniform(0.05, 1.0, 512)
    a = np.stack([offset[:, 0], offset[:, 1], size, across], -1)
    b = np.stack([n, np.zeros(512), np.zeros(512), np.zeros(512)], -1)
    # the cell's index in two 12-bit halves (a float holds integers exactly to 2^24 only)
    body = (
        "ivec2 c = count_cell(a.xy, a.z);"
        " return vec4(float(c.x & 4095), float(c.x >> 12), float(c.y & 4095), float(c.y >> 12));"
    )
    got = evaluate(ctx, body, a, b, uniforms=at, includes=("sparkle.glsl",))
    cell = np.stack([got[:, 0] + 4096 * got[:, 1], got[:, 2] + 4096 * got[:, 3]], -1)
    want = np.array([sparkle.count_cell(o, s, at) for o, s in zip(offset, size, strict=True)])
    # float32 on the GPU: a point within a hair of a cell's edge may fall on either side
    assert np.mean(np.all(cell == want, axis=-1)) > 0.99
    body = "return vec4(facets_overlapped(b.x, a.w, normalize(a.xy)));"
    got = evaluate(ctx, body, a, b, uniforms=at, includes=("sparkle.glsl",))
    ovl = sparkle.facets_overlapped(n, across, offset)
    assert got[:, 0] == pytest.approx(ovl, rel=1e-4)


@pytest.mark.slow
def test_reference_facets_are_flat(_gl_context):
    """Pixels of 0.2 mm on the reference's 3.9 mm facets: what a facet reflects (sky, Fresnel,
    its weight) is one value over the facet, so between neighbouring pixels the radiance
    barely moves (the ray's own turn) and jumps at the facets' edges; with the resolved normal
    of each hit point instead (curved facets) it changes between every pair of pixels."""
    mirror = EYE / math.sin(math.radians(SUN_EL))  # metres to the sun's mirror point
    fov = math.degrees(54 * 0.2e-3 / mirror)
    eye = np.array([0.0, 0.0, EYE])
    cam = Camera(
        eye=tuple(eye),
        look_at=tuple(eye + 10 * direction(0.0, -SUN_EL)),
        fov_deg=fov,
        width=96,
        height=54,
    )
    scene = Scene(
        camera=cam,
        sun=Sun(azimuth_deg=0.0, elevation_deg=SUN_EL),
        sea=Sea(wind_speed=7.0, foam=False),
        render=RenderSettings(pipeline="reference", spp=1),
    )
    with Session(scene, _gl_context) as s:
        s.pipeline.quiet = True
        img = np.asarray(s.frame_linear(0.3))[..., 1].astype(np.float64)
    step = np.abs(np.diff(img, axis=1)).ravel()
    # the median step over the median radiance: measured 1.1e-4 flat, 3.8e-3 curved
    assert np.median(step) < 1e-3 * np.median(img)
