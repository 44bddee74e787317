#!/usr/bin/env python3
"""Measure the water body and the facet-averaged Fresnel; write docs/data/water.json.

    python scripts/water_figures.py            # all figures (a few minutes: the reference)
    python scripts/water_figures.py --quick    # the spectra and nadir colours only

1. R_rs of case-1 water (seamirror.water.optics) at the ocean-colour bands for chlorophyll
   0.03..3 mg/m^3, and the chlorophyll OC4v4 (O'Reilly et al. 2000, the global empirical
   band-ratio relation fitted to in-situ spectra) retrieves from it.
2. The nadir colour the modern pipeline renders of a calm sea, per chlorophyll.
3. The band 0-4 degrees below the horizon: modern's mean luminance over the reference's, with
   the facet-averaged Fresnel on and off, in the compare suite's wind seas (whitecaps off),
   also with each pipeline's sun term taken out (the glint model's, not the water's).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "data" / "water.json"
BANDS_NM = (412, 443, 490, 510, 555, 670)
CHLOROPHYLLS = (0.03, 0.1, 0.3, 1.0, 3.0)
OC4V4 = (0.366, -3.067, 1.930, 0.649, -1.532)  # log10 Chl = sum a_i x^i, x = log10 ratio
LUMA = np.array([0.2126, 0.7152, 0.0722])
FAR_SCENES = ("low_sun_ahead", "high_sun", "sun_behind", "wind_10", "wind_20")


def oc4(rrs: dict) -> float:
    """Chlorophyll (mg/m^3) OC4v4 retrieves from R_rs at 443, 490, 510 and 555 nm."""
    x = np.log10(max(rrs[443], rrs[490], rrs[510]) / rrs[555])
    return float(10.0 ** sum(a * x**i for i, a in enumerate(OC4V4)))


def spectra() -> dict:
    from seamirror.water.optics import remote_sensing_reflectance

    out = {}
    for chl in CHLOROPHYLLS:
        r = remote_sensing_reflectance(chl, np.array(BANDS_NM, float))
        rrs = {b: float(v) for b, v in zip(BANDS_NM, r, strict=True)}
        out[f"{chl:g}"] = {"rrs": {str(b): v for b, v in rrs.items()}, "oc4_chl": oc4(rrs)}
    return out


def nadir_scene(chl: float, size=(64, 36)):
    from seamirror.scene import Camera, RenderSettings, Scene, Sea, Sky, Sun

    return Scene(
        camera=Camera(
            eye=(0.0, 0.0, 5.0),
            look_at=(0.0, 0.01, 0.0),
            fov_deg=10.0,
            width=size[0],
            height=size[1],
        ),
        sun=Sun(azimuth_deg=180.0, elevation_deg=45.0),
        sky=Sky(map_size=256, exposure=14.0),
        sea=Sea(calm=True, chlorophyll_mg_m3=chl),
        render=RenderSettings(pipeline="modern"),
    )


def nadir() -> dict:
    from seamirror.session import Session

    out = {}
    for chl in (0.03, 0.3, 3.0):
        s = Session(nadir_scene(chl))
        lin = s.pipeline.draw_linear(s.camera, 0.0)
        rgb = lin[lin.shape[0] // 2, lin.shape[1] // 2].astype(float)
        out[f"{chl:g}"] = {"rgb": rgb.tolist(), "normalised": (rgb / rgb.max()).tolist()}
        s.close()
    return out


def far_band(size=(160, 90), spp=16) -> dict:
    from seamirror.camera import pixel_rays
    from seamirror.compare.suite import SUITE
    from seamirror.scene import RenderSettings, Scene, Sky
    from seamirror.session import Session

    base = Scene(render=RenderSettings(spp=spp), sky=Sky(map_size=512))
    base.camera.width, base.camera.height = size
    out = {}
    for entry in SUITE:
        if entry.name not in FAR_SCENES:
            continue
        row = {}
        for facets in (True, False):
            scene = entry.build(base)
            # whitecaps off: the foam hides glitter differently in the two (the weather's)
            scene = dataclasses.replace(
                scene, sea=dataclasses.replace(scene.sea, facet_fresnel=facets, foam=False)
            )
            s = Session(scene)
            d = pixel_rays(s.camera)
            dip = np.degrees(np.arcsin(np.clip(-d[..., 2], -1, 1)))
            band = (dip > 0.0) & (dip < 4.0)
            sky = (dip < 0.0) & (dip > -1.0)
            imgs = {}
            for name in ("reference", "modern"):
                s.set_pipeline(name)
                if name == "reference":
                    s.pipeline.quiet = True
                sun = s.pipeline.draw_linear(s.camera, 0.0, "sun") @ LUMA
                total = s.pipeline.draw_linear(s.camera, 0.0) @ LUMA
                imgs[name] = (total, total - sun)
            lum = {k: (float(v[0][band].mean()), float(v[0][sky].mean())) for k, v in imgs.items()}
            # the sun's glitter is the glint model's, not the water's: also without it
            dark = {k: float(v[1][band].mean()) for k, v in imgs.items()}
            s.close()
            key = "facets" if facets else "mean_normal"
            row[key] = {
                "modern_over_reference": lum["modern"][0] / lum["reference"][0],
                "without_sun": dark["modern"] / dark["reference"],
                "sea_over_sky_modern": lum["modern"][0] / lum["modern"][1],
                "sea_over_sky_reference": lum["reference"][0] / lum["reference"][1],
            }
            print(entry.name, key, row[key], file=sys.stderr)
        out[entry.name] = row
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--quick", action="store_true")
    ns = p.parse_args()
    data = json.loads(DATA.read_text()) if DATA.exists() else {}
    data["spectra"] = spectra()
    data["nadir"] = nadir()
    if not ns.quick:
        data["far_band"] = far_band()
    DATA.parent.mkdir(parents=True, exist_ok=True)
    DATA.write_text(json.dumps(data, indent=1) + "\n")
    print(f"wrote {DATA}")


if __name__ == "__main__":
    main()
