#!/usr/bin/env python3
"""The far band (0-4 degrees below the horizon) of modern and the reference, term by term and
row by row, for compare-suite scenes:

    python scripts/far_band_terms.py low_sun_ahead storm_25 [--size 160x90 --spp 16]
        [--reuse-reference DIR]

Each pipeline renders the scene as compare does, then with the air off, then also with the
water body off (water albedo 0) and then also the foam off; the sun's term is each pipeline's
"sun" output. The terms: sun, sky (reflected sky: the last render less its sun), water, foam,
air (the full render less the airless one). Prints per-row luminance ratios modern /
reference, and a JSON line of the band means; ``-o FILE`` writes them and the rows (the page
docs/guide/water.md reads docs/data/far_band_terms.json).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import numpy as np

LUMA = np.array([0.2126, 0.7152, 0.0722])
TERMS = {  # what each term is, for the page (scripts/water_figures.py)
    "total": "the image",
    "sun": "the sun's glitter (each pipeline's sun output)",
    "sky": "the reflected sky, the aureole's rings included",
    "water": "the water body's light",
    "foam": "what the whitecaps change",
    "air": "what the air between changes",
}


def variants(scene):
    sea, sky = scene.sea, scene.sky
    noair = dataclasses.replace(scene, sky=dataclasses.replace(sky, aerial_perspective=False))
    nowater = dataclasses.replace(
        noair, sea=dataclasses.replace(sea, water="albedo", water_albedo=(0.0, 0.0, 0.0))
    )
    nofoam = dataclasses.replace(nowater, sea=dataclasses.replace(nowater.sea, foam=False))
    return {"full": scene, "noair": noair, "nowater": nowater, "nofoam": nofoam}


def render(scene, cache: Path | None = None):
    """Luminance (total, sun) of each pipeline, and each pixel's dip below the horizontal;
    ``cache``: a file holding the reference's (written when missing: only modern changed)."""
    from seamirror.camera import pixel_rays
    from seamirror.session import Session

    s = Session(scene)
    d = pixel_rays(s.camera)
    dip = np.degrees(np.arcsin(np.clip(-d[..., 2], -1, 1)))
    out = {}
    for name in ("reference", "modern"):
        if name == "reference" and cache is not None and cache.exists():
            with np.load(cache) as z:
                out[name] = (z["rad"], z["sun"])
            continue
        s.set_pipeline(name)
        if name == "reference":
            s.pipeline.quiet = True
            rad, sun = s.pipeline.trace(s.camera, 0.0)
            if cache is not None:
                lum = np.asarray(rad, float) @ LUMA, np.asarray(sun, float) @ LUMA
                np.savez(cache, rad=lum[0], sun=lum[1])
        else:
            rad = s.pipeline.draw_linear(s.camera, 0.0)
            sun = s.pipeline.draw_linear(s.camera, 0.0, "sun")
        out[name] = (np.asarray(rad, float) @ LUMA, np.asarray(sun, float) @ LUMA)
    s.close()
    return dip, out


def main() -> None:
    from seamirror.compare.suite import SUITE, base_scene

    p = argparse.ArgumentParser()
    p.add_argument("scenes", nargs="+")
    p.add_argument("--size", default="160x90")
    p.add_argument("--spp", type=int, default=16)
    p.add_argument(
        "--reuse-reference",
        metavar="DIR",
        type=Path,
        help="keep the reference's renders in DIR and reuse them (when only modern changed)",
    )
    p.add_argument(
        "-o", "--output", type=Path, help="also write the band means and rows to this JSON file"
    )
    ns = p.parse_args()
    w, h = (int(v) for v in ns.size.split("x"))
    base = base_scene(w, h, ns.spp)
    summary = {}
    for entry in SUITE:
        if entry.name not in ns.scenes:
            continue
        imgs = {}
        for key, scene in variants(entry.build(base)).items():
            cache = None
            if ns.reuse_reference is not None:
                ns.reuse_reference.mkdir(parents=True, exist_ok=True)
                cache = ns.reuse_reference / f"{entry.name}_{key}_{w}x{h}_{ns.spp}.npz"
            dip, imgs[key] = render(scene, cache)
        band = (dip > 0.0) & (dip < 4.0)
        terms = {}
        for pipe in ("reference", "modern"):
            full, noair, nowater, nofoam = (imgs[k][pipe] for k in variants(base))
            terms[pipe] = {
                "total": full[0],
                "air": full[0] - noair[0],
                "water": noair[0] - nowater[0],
                "foam": nowater[0] - nofoam[0],
                "sun": nofoam[1],
                "sky": nofoam[0] - nofoam[1],
                "sun_foam": nowater[1],
            }
        rows = sorted(set(np.nonzero(band)[0]))
        print(f"== {entry.name}")
        print("row  dip    " + "  ".join(f"{t:>17}" for t in terms["modern"]))
        for r in rows:
            m = band[r]
            cells = []
            for t in terms["modern"]:
                a = terms["modern"][t][r][m].mean()
                b = terms["reference"][t][r][m].mean()
                cells.append(f"{a:7.3f}/{b:7.3f}={a / b if b else float('nan'):4.2f}")
            print(f"{r:3d} {dip[r][m].mean():5.2f}  " + " ".join(cells))
        means = {
            t: (float(terms["modern"][t][band].mean()), float(terms["reference"][t][band].mean()))
            for t in terms["modern"]
        }
        print("band " + " ".join(f"{t}={a:.3f}/{b:.3f}" for t, (a, b) in means.items()))
        per_row = [
            {
                "dip_deg": float(dip[r][band[r]].mean()),
                **{
                    t: [float(terms[k][t][r][band[r]].mean()) for k in ("modern", "reference")]
                    for t in terms["modern"]
                },
            }
            for r in rows
        ]
        summary[entry.name] = {"band": means, "rows": per_row}
    print(json.dumps({k: v["band"] for k, v in summary.items()}), file=sys.stderr)
    if ns.output is not None:
        out = {"size": ns.size, "spp": ns.spp, "terms": TERMS, "scenes": summary}
        ns.output.write_text(json.dumps(out, indent=1) + "\n")
        print(f"wrote {ns.output}", file=sys.stderr)


if __name__ == "__main__":
    main()
