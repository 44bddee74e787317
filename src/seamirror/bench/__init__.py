"""``seamirror bench``: every timing the project reports, in one package.

``frames`` times whole frames of each real-time pipeline (and the classic frame pass by pass),
``maps`` the environment maps, ``waves`` the wave synthesis, ``spheremap`` the sphere map the
spheremap baseline rebuilds per view, ``animate`` animate's throughput. :func:`run_all` puts
them into the one report ``seamirror bench --json`` prints (keys: results, machine, extras,
breakdown, animate).
"""

from __future__ import annotations

import dataclasses
from typing import Any

from ..pipelines import registry
from ..scene import Scene
from .air import time_air_table
from .frames import breakdown, machine, time_pipeline, time_weather
from .maps import time_maps
from .spheremap import time_rebuild
from .waves import time_model, time_synthesis

__all__ = ["extras", "realtime_pipelines", "run_all"]


def extras(scene: Scene | None = None) -> list[dict]:
    """CPU-side figures: building environment maps, synthesising waves, and the sphere map the
    spheremap baseline rebuilds whenever the view changes."""
    synth = time_synthesis()
    model = time_model()
    return [
        *time_maps(with_file=False),
        {
            "name": f"waves synthesis {synth['size']}^2 (h, hx, hy)",
            "ms_median": round(synth["median_ms"], 3),
            "target_ms": 5.0,
        },
        {
            "name": f"waves geometry {model['vertices']} vertices + bump tile",
            "ms_median": round(model["frame_ms"], 3),
            "target_ms": None,
        },
        time_rebuild(scene if scene is not None else Scene()),
    ]


def realtime_pipelines() -> list[str]:
    """The pipelines bench times: the real-time ones (``realtime = True``; the reference takes
    minutes a frame, and ``compare`` times it instead)."""
    return list(registry.realtime())


def run_all(
    scene: Scene, frames: int, with_extras: bool = True, with_breakdown: bool = False
) -> dict:
    results = [
        time_pipeline(
            dataclasses.replace(scene, render=dataclasses.replace(scene.render, pipeline=p)), frames
        )
        for p in realtime_pipelines()
    ]
    report: dict[str, Any] = {
        "results": results,
        "weather": time_weather(scene, frames),
        "machine": machine(),
    }
    w = report["weather"]
    # the whitecaps' cost, from the same alternating blocks (the modern row above draws the
    # scene as given: with foam unless it is switched off)
    report["foam"] = {
        "on_ms_median": w["ms_median_with_foam"],
        "off_ms_median": w["ms_median_without_swell"],
        "ratio": w["foam_ratio"],
    }
    report["glitter"] = w.pop("glitter")  # the sparkles' cost, from the same blocks
    air = w.pop("air")
    if air is not None:  # the air's and the round Earth's cost, from the same blocks
        report["air"] = {**air, "table_ms_median": round(time_air_table(scene), 3)}
    if with_extras:
        report["extras"] = extras(scene)
    if with_breakdown:
        report["breakdown"] = breakdown(scene, max(5, frames // 2))
    return report
