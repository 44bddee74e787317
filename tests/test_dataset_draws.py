"""Dataset configs: numbers drawn on a grid (``step``) and swell systems ([[sea.swell]]) drawn
like every other field, checked before anything renders."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from datasets import TINY
from seamirror.constants import EARTH
from seamirror.dataset.config import load_config, parse_config
from seamirror.dataset.draw import draw_scene, snapped
from seamirror.errors import SeamirrorError
from seamirror.scene import Sea, Swell
from seamirror.scene_file import load_scene, scene_to_dict
from seamirror.waves.ocean import OceanWaves, longest_swell_m
from seamirror.waves.spectrum import WindSea

SWELLS = """
[sea]
wind_speed = { uniform = [4.0, 10.0] }

[[sea.swell]]
probability = 0.3
hs_m = { uniform = [0.5, 2.5] }
tp_s = { uniform = [8.0, 14.0], step = 0.5 }
from_deg = { uniform = [0.0, 360.0] }
spreading = { choice = [20.0, 60.0] }

[[sea.swell]]
hs_m = 0.4
tp_s = 9.0
"""


# -- step ------------------------------------------------------------------------------------
def test_a_step_puts_every_draw_on_its_grid_inside_the_range():
    config = parse_config(
        "[sky]\nturbidity = { uniform = [2.05, 5.95], step = 0.1 }\n"
        "[camera]\nheight_m = { loguniform = [2.0, 50.0], step = 0.5 }\n"
        "pitch_deg = { normal = [-4.0, 3.0], within = [-9.0, 1.0], step = 1 }\n",
        "t",
    )
    scenes = [draw_scene(config, 3, i) for i in range(400)]
    turb = np.array([s.sky.turbidity for s in scenes])
    assert turb.min() == 2.1 and turb.max() == 5.9  # the multiples inside [2.05, 5.95]
    assert np.allclose(turb * 10, np.round(turb * 10), rtol=0, atol=1e-9)
    assert all(
        repr(s.sky.turbidity) == f"{s.sky.turbidity:.1f}" for s in scenes
    )  # short decimals in the records: 2.3
    assert len(set(turb.tolist())) == 39  # every value of the grid is drawn
    heights = np.array([s.camera.eye[2] for s in scenes])
    assert np.all(heights * 2 == np.round(heights * 2)) and heights.min() >= 2.0
    pitch = np.array(
        [math.degrees(math.asin((s.camera.look_at[2] - s.camera.eye[2]) / 1000.0)) for s in scenes]
    )
    assert np.allclose(pitch, np.round(pitch), atol=1e-6) and pitch.min() >= -9.0 - 1e-6
    # the step goes into the config the manifest keeps
    assert config.to_dict()["sky"]["turbidity"] == {"uniform": [2.05, 5.95], "step": 0.1}


def test_snapped_rounds_to_the_nearest_multiple_and_stays_inside():
    assert snapped(2.26, 0.1, 2.0, 6.0) == 2.3
    assert snapped(2.01, 0.25, 0.8, 22.0) == 2.0
    assert snapped(0.81, 0.25, 0.8, 22.0) == 1.0  # 0.75 is below the range
    assert snapped(21.99, 0.25, 0.8, 21.9) == 21.75  # 22.0 is above it


def test_the_default_config_keeps_few_turbidities_and_swell_under_half_the_seas():
    config = load_config()
    scenes = [draw_scene(config, 0, i) for i in range(400)]
    turb = {s.sky.turbidity for s in scenes}
    assert turb <= {round(2.0 + 0.1 * j, 1) for j in range(41)} and len(turb) > 30
    share = np.mean([bool(s.sea.swell) for s in scenes])
    assert abs(share - 0.5) < 0.08
    tp = [sw.tp_s for s in scenes for sw in s.sea.swell]
    assert 8.0 <= min(tp) and max(tp) <= 16.0


@pytest.mark.parametrize(
    "text, words",
    [
        ('[sky]\nmodel = { choice = ["atmosphere"], step = 1 }', "step belongs"),
        ("[sky]\nturbidity = { uniform = [2.0, 6.0], step = 0 }", "step must be > 0"),
        ("[sky]\nturbidity = { uniform = [2.0, 6.0], step = nan }", "step must be a number"),
        ("[sky]\nturbidity = { uniform = [2.1, 2.2], step = 1.0 }", "a multiple of it"),
        ("[sky]\nturbidity = { uniform = [2.0, 6.0], step = true }", "step must be a number"),
    ],
)
def test_bad_steps_are_one_line(text, words):
    with pytest.raises(SeamirrorError) as err:
        parse_config(text, "t.toml")
    assert words in str(err.value) and "\n" not in str(err.value)


# -- swell -----------------------------------------------------------------------------------
def test_swells_are_drawn_with_their_probability_and_laws():
    config = parse_config(SWELLS, "swells")
    scenes = [draw_scene(config, 2, i) for i in range(1500)]
    first = [s.sea.swell[0] for s in scenes if len(s.sea.swell) == 2]
    assert all(s.sea.swell[-1] == Swell(hs_m=0.4, tp_s=9.0) for s in scenes)  # always there
    assert abs(len(first) / len(scenes) - 0.3) < 0.04
    hs = np.array([sw.hs_m for sw in first])
    assert hs.min() >= 0.5 and hs.max() <= 2.5 and abs(hs.mean() - 1.5) < 0.06
    tp = np.array([sw.tp_s for sw in first])
    assert set(tp.tolist()) <= {8.0 + 0.5 * j for j in range(13)}
    assert {sw.spreading for sw in first} == {20.0, 60.0}
    assert all(sw.gamma == Swell().gamma for sw in first)  # fields not named keep the default
    az = np.array([sw.from_deg for sw in first])
    assert az.min() < 20.0 and az.max() > 340.0


def test_a_swell_field_has_its_own_stream():
    base = parse_config(SWELLS, "a")
    more = parse_config(SWELLS.replace("tp_s = 9.0", "tp_s = 9.0\ngamma = 5.0"), "b")
    for i in range(20):
        a, b = draw_scene(base, 4, i), draw_scene(more, 4, i)
        assert (a.camera, a.sun, a.sea.wind_speed) == (b.camera, b.sun, b.sea.wind_speed)
        assert len(a.sea.swell) == len(b.sea.swell)
        assert a.sea.swell[0].hs_m == b.sea.swell[0].hs_m
        assert b.sea.swell[-1].gamma == 5.0
    plain = parse_config(TINY, "plain")
    assert all(draw_scene(plain, 4, i).sea.swell == () for i in range(5))


def test_a_drawn_swell_reaches_the_waves_and_the_record(tmp_path):
    config = parse_config(SWELLS.replace("probability = 0.3", "probability = 1.0"), "s")
    scene = draw_scene(config, 1, 0)
    assert len(scene.sea.swell) == 2
    # the record's scene form (scene_to_dict) reads back as the same sea, swells included
    toml = _toml(scene_to_dict(scene))
    (tmp_path / "s.toml").write_text(toml)
    assert load_scene(tmp_path / "s.toml").sea == scene.sea
    # and the wave model carries each swell's variance on top of the wind sea's
    sea = scene.sea
    alone = WindSea(sea.wind_speed, sea.wind_direction_deg).hs()
    waves = OceanWaves.from_sea(sea)
    hs_expected = math.sqrt(alone**2 + sum(sw.hs_m**2 for sw in sea.swell))
    assert waves.spectrum.hs() == pytest.approx(hs_expected, rel=0.03)


def _toml(tables: dict) -> str:
    def value(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return f'"{v}"'
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return repr(v)

    lines = []
    for name, table in tables.items():
        lines.append(f"[{name}]")
        nested = []
        for k, v in table.items():
            if isinstance(v, list) and v and isinstance(v[0], dict):
                nested.append((k, v))
                continue
            lines.append(f"{k} = {value(v)}")
        for k, entries in nested:
            for e in entries:
                lines.append(f"[[{name}.{k}]]")
                lines.extend(f"{kk} = {value(vv)}" for kk, vv in e.items())
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize(
    "entry, words",
    [
        ("height = 1.0", "unknown key 'height'"),
        ("probability = 1.5", "probability must be in [0, 1]"),
        ("probability = nan", "probability must be in [0, 1]"),
        ("hs_m = { uniform = [0.0, 2.0] }", "hs_m"),
        ("spreading = { uniform = [0.5, 30.0] }", "spreading"),
        ("tp_s = { uniform = [8.0, 45.0] }", "longer than the cascades hold"),
        ('from_deg = "west"', "from_deg"),
    ],
)
def test_bad_swell_entries_are_one_line_naming_the_value(entry, words):
    with pytest.raises(SeamirrorError) as err:
        parse_config(f"[[sea.swell]]\n{entry}\n", "t.toml")
    msg = str(err.value)
    assert words in msg and "\n" not in msg and "[[sea.swell]] 1" in msg


def test_swell_must_be_tables():
    with pytest.raises(SeamirrorError, match="must be \\[\\[sea.swell\\]\\] tables"):
        parse_config("[sea]\nswell = 3\n", "t.toml")


def test_the_longest_period_allowed_is_the_one_the_cascades_hold():
    t_fit = math.sqrt(2.0 * math.pi * longest_swell_m() / EARTH.g)
    ok = math.floor(t_fit * 10) / 10
    parse_config(f"[[sea.swell]]\ntp_s = {ok}\n", "ok")  # fits: and the waves agree
    OceanWaves.from_sea(Sea(wind_speed=5.0, swell=(Swell(tp_s=ok),)))
    with pytest.raises(SeamirrorError):
        parse_config(f"[[sea.swell]]\ntp_s = {math.ceil(t_fit * 10) / 10}\n", "too long")


def test_the_documented_example_config_parses_and_draws():
    page = (Path(__file__).resolve().parents[1] / "docs" / "guide" / "dataset.md").read_text()
    text = page.split("An example of one's own", 1)[1].split("```toml", 1)[1].split("```", 1)[0]
    config = parse_config(text, "the documented example")
    scenes = [draw_scene(config, 0, i) for i in range(300)]
    assert {s.sky.turbidity * 4 % 1 for s in scenes} == {0.0}  # on its 0.25 grid
    share = np.mean([bool(s.sea.swell) for s in scenes])
    assert abs(share - 0.67) < 0.08
    assert all(180.0 <= sw.from_deg <= 360.0 for s in scenes for sw in s.sea.swell)
