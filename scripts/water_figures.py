#!/usr/bin/env python3
"""Measure the water body and the facet-averaged Fresnel; write docs/data/water.json.

    python scripts/water_figures.py            # all figures (minutes: the reference), the page
    python scripts/water_figures.py --quick    # the spectra and nadir colours only, the page
    python scripts/water_figures.py --docs     # rewrite docs/guide/water.md from the JSON only

1. R_rs of case-1 water (seamirror.water.optics) at the ocean-colour bands for chlorophyll
   0.03..3 mg/m^3, and the chlorophyll OC4v4 (O'Reilly et al. 2000, the global empirical
   band-ratio relation fitted to in-situ spectra) retrieves from it.
2. The nadir colour the modern pipeline renders of a calm sea, per chlorophyll.
3. The band 0-4 degrees below the horizon: modern's mean luminance over the reference's, with
   the facet-averaged Fresnel on and off, in the compare suite's wind seas (whitecaps off),
   also with each pipeline's sun term taken out (the glint model's, not the water's).
4. Backlit crests (seamirror.water.crest): the per-channel attenuation and scattering per
   chlorophyll, and the glow per unit sun irradiance looking into the refracted sun.
The page also reads docs/data/reference_noise.json (scripts/reference_noise.py) when present.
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
PAGE = ROOT / "docs" / "guide" / "water.md"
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


def crest_figures() -> dict:
    from seamirror.water import crest

    out = {}
    sun_rgb = (1.0, 0.75, 0.45)  # a low sun's light
    for chl in (0.03, 0.3, 3.0):
        c_rgb, b_rgb = crest.crest_coefficients(chl, sun_rgb)
        rows = {}
        for chord in (0.5, 2.0, 8.0):
            # G / E_sun with psi = 0: b p(0) l exp(-c l), the far face at normal incidence
            rows[str(chord)] = list(
                b_rgb * crest.henyey_greenstein(1.0) * chord * np.exp(-c_rgb * chord)
            )
        out[str(chl)] = {"c_rgb": list(c_rgb), "b_rgb": list(b_rgb), "glow": rows}
    return out


def crest_section(d: dict) -> str:
    rows = "\n".join(
        f"| {chl} | "
        + ", ".join(f"{v:.3f}" for v in r["c_rgb"])
        + " | "
        + ", ".join(f"{v:.3f}" for v in r["b_rgb"])
        + " | "
        + " | ".join(
            ", ".join(f"{v:.3f}" for v in np.asarray(g) / max(max(g), 1e-30))
            for g in r["glow"].values()
        )
        + " |"
        for chl, r in d.get("crest", {}).items()
    )
    return f"""## Backlit crests

A low sun behind the waves shines through their crests: the light enters the far face, crosses
the crest's water and leaves through the face the eye sees, green-blue because the water has
taken the red. Both HDR pipelines add it to the water body's light, under the eye's (1 − F):

G = E_sun (1 − F(μ_in)) b p(ψ) l exp(−c l)

single scattering along the path: E_sun the disc's irradiance, μ_in its cosine on the far face
(the near face mirrored across the sun's azimuth: a symmetric crest), b and c = a + b the
water's scattering and beam attenuation (case-1: the particles' b = b_bp / 0.0183, Petzold's
backscattering ratio; sea water's own), p Henyey-Greenstein with Petzold's mean cosine 0.924, ψ
the angle between the sun's beam refracted into the far face and the eye's ray refracted out of
the near one, and l the crest's chord: a sinusoid of the sea's peak wavenumber through the
point's height above the mean and its slope along the sun, 0 at the top, no glow below the
mean. Where the eye looks into the refracted sun (a sun a few degrees up, steep crest faces) it
is brightest. Modern takes the height of its mesh's point (the far sea without a mesh is at the
mean: no glow), the reference the exact height of its hit. It comes with case-1 water: the
albedo model, a calm sea and a sky without the analytic disc (an HDRI) have none. The RGB
channels take b and c for the sun's own spectrum (c from the sunlight's RGB after 2 m of
water, within 5 % of the spectral result from 0.5 to 6 m in green and blue).

**Per channel** (for a low sun's light), and the glow per unit sun irradiance in each channel
(over its largest) looking into the refracted sun through chords of 0.5, 2 and 8 m:

| Chl mg/m³ | c (R, G, B) /m | b (R, G, B) /m | 0.5 m | 2 m | 8 m |
|---|---|---|---|---|---|
{rows}
"""


def noise_section() -> str:
    path = ROOT / "docs" / "data" / "reference_noise.json"
    if not path.exists():
        return ""
    n = json.loads(path.read_text())
    spp = n["spp"]
    top = spp[-1]
    rows = "\n".join(
        f"| {name} | "
        + " | ".join(f"{r['modern_vs_reference'][str(k)]:.3f}" for k in spp)
        + " | "
        + " | ".join(f"{r['reference_vs_most_rays'][str(k)]:.3f}" for k in spp[:-1])
        + " |"
        for name, r in n["scenes"].items()
    )
    heads = " | ".join(f"modern vs {k} rays" for k in spp)
    heads2 = " | ".join(f"{k} rays vs {top}" for k in spp[:-1])
    return f"""## How much of the table is the reference's noise

`scripts/reference_noise.py` renders scenes of the compare suite ({n["size"]}) with the
reference at several ray counts: modern's FLIP against each, and each reference's against the
one with the most rays. Where modern's FLIP barely falls as the reference's rays rise while
the references differ from each other by much less than modern does from them, what the table
charges modern is its own model's difference from the reference's, not the reference's noise.

| scene | {heads} | {heads2} |
|---|{"---|" * (2 * len(spp) - 1)}
{rows}
"""


def far_terms_section() -> str:
    path = ROOT / "docs" / "data" / "far_band_terms.json"
    if not path.exists():
        return ""
    t = json.loads(path.read_text())
    names = list(t["terms"])
    rows = "\n".join(
        f"| {name} | "
        + " | ".join(
            f"{m:.3f} / {r:.3f} = {m / r:.2f}" if abs(r) > 5e-3 else f"{m:.3f} / {r:.3f}"
            for m, r in (r["band"][k] for k in names)
        )
        + " |"
        for name, r in t["scenes"].items()
    )
    what = "; ".join(f"{k}: {v}" for k, v in t["terms"].items())
    return f"""## The far band term by term

`scripts/far_band_terms.py` splits the band 0-4° below the horizon of compare-suite scenes
({t["size"]}, {t["spp"]} rays a pixel, whitecaps as the scene has them) into its terms, each
pipeline rendered with the air, then also the water body, then also the foam switched off
({what}). Mean luminance, modern / reference:

| scene | {" | ".join(names)} |
|---|{"---|" * len(names)}
{rows}
"""


def page(d: dict) -> str:
    spectra_rows = "\n".join(
        f"| {chl} | "
        + " | ".join(f"{1000 * row['rrs'][str(b)]:.2f}" for b in BANDS_NM)
        + f" | {row['oc4_chl']:.3g} |"
        for chl, row in d["spectra"].items()
    )
    nadir_rows = "\n".join(
        f"| {chl} | " + ", ".join(f"{c:.2f}" for c in row["normalised"]) + " |"
        for chl, row in d["nadir"].items()
    )
    far_rows = "\n".join(
        f"| {name} | {r['mean_normal']['modern_over_reference']:.2f} | "
        f"{r['facets']['modern_over_reference']:.2f} | {r['mean_normal']['without_sun']:.2f} | "
        f"{r['facets']['without_sun']:.2f} | {r['facets']['sea_over_sky_modern']:.2f} | "
        f"{r['facets']['sea_over_sky_reference']:.2f} |"
        for name, r in d.get("far_band", {}).items()
    )
    bands = " | ".join(f"{b} nm" for b in BANDS_NM)
    return f"""# The water body and the facets a pixel does not resolve

*Generated by `scripts/water_figures.py` from `docs/data/water.json`; do not edit.*

## The colour of the sea from the water's optics

Light that crosses the surface is scattered back up by the water and what it holds. The
modern and reference pipelines compute it for **case-1 water** (the open ocean, where
everything in the water but the water itself follows the chlorophyll concentration), on the
sky's 16 spectral bins (400-700 nm), once per scene:

- absorption: pure water (Pope & Fry 1997), phytoplankton a_ph = A(λ) Chl^E(λ) (Bricaud et
  al. 1998), and dissolved and detrital matter as large as the phytoplankton's at 440 nm,
  falling as exp(−0.018 (λ − 440)) (about half the non-water absorption in the open ocean);
- backscattering: sea water's b_w = 0.00288 (λ/500)^−4.32 /m (Morel 1974), half of it
  backward, and particles' (Morel & Maritorena 2001);
- reflectance below the surface r_rs = 0.089 u + 0.125 u², u = b_b/(a + b_b), and above it
  R_rs = 0.52 r_rs/(1 − 1.7 r_rs) (Lee et al. 2002).

The water is lit by the sun **and** the sky: the irradiance that crosses the surface into the
sea, E_t = E_sun cos θ_s (1 − F(θ_s)) + ∫ L_sky (1 − F) cos θ dω, and the light leaves through
the surface again, (1 − F) at the eye's angle. With the sun overhead and the eye looking
straight down this is L_w = R_rs E_d exactly. The map holds RGB, so a light's spectrum is the
sun's times the quadratic in wavelength that gives exactly its RGB (sunlight is the solar
spectrum itself); a channel the sRGB gamut cannot hold (clear water's red) is 0.

| option | scene file | what |
|---|---|---|
| `--chlorophyll MG/M3` | `[sea] chlorophyll_mg_m3 = 0.1` | 0.01-30 mg/m³: 0.03 clear blue, \
0.3 blue-green, 3 green |
| `--water albedo` | `[sea] water = "albedo"` | the fixed model: `water_albedo` × the sky's \
mean (a scene file that sets `water_albedo` alone means this) |

The classic pipeline's pass 6 reads this light through the tone map as its display colour
(`water = "albedo"`: the fixed model); spheremap keeps the fixed model.

**R_rs (10⁻³ sr⁻¹)** of the model, and the chlorophyll the global empirical band-ratio relation
OC4v4 (O'Reilly et al. 2000) retrieves from it (published clear-ocean values: R_rs(443) ≈ 10,
R_rs(555) ≈ 1-2):

| Chl mg/m³ | {bands} | OC4v4 Chl |
|---|{"---|" * len(BANDS_NM)}---|
{spectra_rows}

**The nadir colour** the modern pipeline renders of a calm sea from 5 m (sun 45° up, the
atmosphere sky), linear RGB over its largest channel:

| Chl mg/m³ | linear RGB, normalised |
|---|---|
{nadir_rows}

## Fresnel over the facets a pixel does not resolve

A far pixel holds many wave facets. The eye sees each in proportion to its projected area, so
the facets tilted toward it dominate, and they reflect far less than the pixel's mean normal
would: 1° above grazing F is 0.9 at the mean normal, 0.3-0.5 averaged over a 7 m/s sea's
unresolved slopes. The modern pipeline takes Fresnel and the reflected sky as their expectation
over the visible facets (Gaussian slopes of the variance the pixel's footprint and the residual
leave, Smith masking): a table of E[F] over (view cosine, slope deviation), and the reflected
sky read at the Fresnel-weighted mean facet (``seamirror.shading.facets``), from the map's
mip level whose spread (its box, 4^lod/12 texels², and the bilinear tent between its texels,
4^lod/6) equals the reflected rays' (``seamirror.shading.filtering``). The reference
weights its sub-bump facets the same way, by their visible area. Near the horizon the
reference's shading normals (the chop's folds, the sub-bump slopes) can face away from the eye at
a hit although the traced height, hit from above, faces it (a quarter of the hits just below
the horizon of a 20 m/s sea). A facet facing away has no projected area, so the reference bends
such a normal to the eye's grazing plane and shades the residual facets about it by their
visible area, E[F] at a view cosine of 0, as modern's clamp of E·N does; shaded as mirrors of
the sea band (F = 1) they had darkened its far band. `--no-facet-fresnel` or
`[sea] facet_fresnel = false` takes both at the mean normal again; a calm sea is unchanged
either way.

**The band 0-4° below the horizon**: modern's mean luminance over the reference's (160×90, 16
rays a pixel, whitecaps off), the Fresnel at the mean normal and over the facets, then with each
pipeline's sun term taken out (the glitter is the glint model's), and the sea/sky luminance
ratio at the horizon with the facets:

| scene | mean normal | facets | mean normal, no sun | facets, no sun | sea/sky modern | \
sea/sky reference |
|---|---|---|---|---|---|---|
{far_rows}

{far_terms_section()}
{crest_section(d)}
{noise_section()}"""


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--quick", action="store_true")
    p.add_argument("--docs", action="store_true")
    ns = p.parse_args()
    data = json.loads(DATA.read_text()) if DATA.exists() else {}
    if not ns.docs:
        data["spectra"] = spectra()
        data["nadir"] = nadir()
        data["crest"] = crest_figures()
        if not ns.quick:
            data["far_band"] = far_band()
        DATA.parent.mkdir(parents=True, exist_ok=True)
        DATA.write_text(json.dumps(data, indent=1) + "\n")
        print(f"wrote {DATA}")
    PAGE.write_text(page(data))
    print(f"wrote {PAGE}")


if __name__ == "__main__":
    main()
