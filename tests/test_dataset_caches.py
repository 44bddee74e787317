"""Every cache a dataset sample passes through gives the same bytes warm or cold: a sample
rendered first in a process with every cache emptied equals the same sample rendered after
others, and again right after itself (every cache then hits)."""

from __future__ import annotations

from seamirror import inputs
from seamirror.dataset.config import parse_config
from seamirror.dataset.sample import Options, SampleRenderer
from seamirror.polar import mapping
from seamirror.shading import foam
from seamirror.sky import atmosphere as atmosphere_module
from seamirror.sky import atmosphere_map, environment
from seamirror.sky.atmosphere import atmosphere
from seamirror.waves import synth

# a sun for every sample (sky-view tables and aureoles), whitecapping winds, a swell half
# the time (its per-|k| table), a small map (the small sky-view table)
CONFIG = """
[camera]
height_m = { loguniform = [3.0, 40.0] }
heading_deg = { uniform = [0.0, 360.0] }
pitch_deg = { uniform = [-12.0, -2.0] }
fov_deg = 50.0
[sun]
azimuth_deg = { uniform = [0.0, 360.0] }
elevation_deg = { uniform = [3.0, 40.0] }
[sky]
turbidity = { uniform = [2.0, 3.0], step = 0.5 }
[sea]
wind_speed = { uniform = [5.0, 16.0] }
wind_direction_deg = { uniform = [0.0, 360.0] }
[[sea.swell]]
probability = 0.5
hs_m = { uniform = [0.5, 2.0] }
tp_s = { uniform = [9.0, 13.0] }
from_deg = { uniform = [0.0, 360.0] }
[render]
size = "96x54"
grid = [32, 24]
"""


def _cold() -> None:
    for f in (
        environment._cached,
        inputs._ocean,
        atmosphere_map._sky_view,
        atmosphere_map.view_atmosphere,
        atmosphere_map._texel_coords,
        atmosphere_map._computed_texels,
        mapping.texel_solid_angle,
        synth.lattice_geometry,
        environment._observed,
    ):
        f.cache_clear()
    foam._CALIBRATIONS.clear()
    atmosphere_module._VIEW_GEOMETRY.clear()
    atmosphere_module._VIEW_POINTS.clear()
    atmosphere_map._LOOKUP_WEIGHTS.clear()
    for t in (2.0, 2.5, 3.0):
        atmosphere(t)._aureole_source.clear()


def test_a_sample_cold_is_the_sample_warm(ctx):
    config = parse_config(CONFIG, "caches")
    options = Options(seed=3, maps=("mask", "glint", "foam"))
    _cold()
    first = SampleRenderer(config, options)
    try:
        cold = first.render(4)
    finally:
        first.close()
    warm = SampleRenderer(config, options)
    try:
        for i in range(4):  # other suns, winds and swells before it
            warm.render(i)
        after_others = warm.render(4)
        again = warm.render(4)  # every cache hits
    finally:
        warm.close()
    assert set(cold) == {"png", "json", "mask.png", "glint.png", "foam.exr"}
    for name in cold:
        assert after_others[name] == cold[name], name
        assert again[name] == cold[name], name
