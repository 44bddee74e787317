#!/usr/bin/env python3
"""How much of compare's FLIP is the reference's own noise; writes docs/data/reference_noise.json.

    python scripts/reference_noise.py                     # wind_20, steep_down; 16 and 128 rays
    python scripts/reference_noise.py --scenes calm --spp 16,64

For each scene of the compare suite (at compare's 160x90 and map size), the reference at each
ray count and modern once, all through the one tone map to 8 bits as compare writes them: the
FLIP of modern against each reference, and of each reference against the one with the most
rays (the nearest to converged there is). Where modern's FLIP falls as the reference's rays rise,
that part of the table's figure was the reference's noise, not modern's error.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "data" / "reference_noise.json"
SIZE = (160, 90)


def measure(scenes: list[str], spps: list[int]) -> dict:
    from seamirror.compare import metrics
    from seamirror.compare.run import map_size_for
    from seamirror.compare.suite import suite_scenes, write_hdri_map
    from seamirror.session import Session

    metrics.require_flip()
    size = map_size_for(*SIZE)
    out: dict = {}
    with tempfile.TemporaryDirectory() as tmp:
        hdri = write_hdri_map(Path(tmp), size)
        for entry, scene in suite_scenes(*SIZE, spps[0], hdri, size):
            if entry.name not in scenes:
                continue
            scene.render.pipeline = "modern"
            with Session(scene) as s:
                modern = s.frame()[..., :3]
            refs, seconds = {}, {}
            for spp in spps:
                scene.render.pipeline, scene.render.spp = "reference", spp
                start = time.perf_counter()
                with Session(scene) as s:
                    s.pipeline.quiet = True
                    refs[spp] = s.frame()[..., :3]
                seconds[spp] = time.perf_counter() - start
                print(f"{entry.name}: {spp} rays in {seconds[spp]:.0f} s", file=sys.stderr)
            top = spps[-1]
            out[entry.name] = {
                "modern_vs_reference": {
                    str(k): metrics.flip(v, modern)[0] for k, v in refs.items()
                },
                "reference_vs_most_rays": {
                    str(k): metrics.flip(refs[top], v)[0] for k, v in refs.items() if k != top
                },
                "seconds": {str(k): round(v, 1) for k, v in seconds.items()},
            }
            print(entry.name, out[entry.name], file=sys.stderr)
    return {"size": f"{SIZE[0]}x{SIZE[1]}", "spp": spps, "scenes": out}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--scenes", default="wind_20,steep_down")
    p.add_argument("--spp", default="16,128", help="ray counts, ascending")
    ns = p.parse_args()
    spps = sorted(int(v) for v in ns.spp.split(","))
    data = measure(ns.scenes.split(","), spps)
    DATA.parent.mkdir(parents=True, exist_ok=True)
    DATA.write_text(json.dumps(data, indent=1) + "\n")
    print(f"wrote {DATA}")


if __name__ == "__main__":
    main()
