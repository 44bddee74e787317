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
from .frames import (
    GLITTER_BUDGET,
    breakdown,
    cost,
    feature_variants,
    machine,
    time_pipeline,
    time_variants,
    weather_report,
)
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
    # the weather's, the sparkles' and the air's costs from one run of alternating blocks
    timed = time_variants(feature_variants(scene), frames)
    report: dict[str, Any] = {
        "results": results,
        "weather": weather_report(scene, timed, frames),
        "machine": machine(),
    }
    # the whitecaps' cost (the modern row above draws the scene as given: with foam unless it
    # is switched off)
    foam = cost(timed, "foam", "plain")
    report["foam"] = {k: foam[k] for k in ("on_ms_median", "off_ms_median", "ratio")}
    report["glitter"] = {**cost(timed, "plain", "lobe"), "budget_ratio": GLITTER_BUDGET}
    if "seed_air" in timed:  # the air's and the round Earth's cost
        air = cost(timed, "plain", "seed_air")
        report["air"] = {**air, "table_ms_median": round(time_air_table(scene), 3)}
    if with_extras:
        report["extras"] = extras(scene)
    if with_breakdown:
        report["breakdown"] = breakdown(scene, max(5, frames // 2))
    return report
