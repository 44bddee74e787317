#!/usr/bin/env python3
"""Measure the sun at the horizon, the aureole and the stars; write docs/data/sun.json, then
docs/guide/sun.md from it.

    python scripts/measure_sun.py            # measure (about a minute) and write both
    python scripts/measure_sun.py --docs     # rewrite sun.md from the JSON only

Figures: the disc's mean radiance against the sky 1 deg beside it at 0, 2 and 10 deg; the
grazing path's optical depths against the closed forms; the aureole read back from a modern
linear frame against Buie et al.'s (2003) profile at the model's own circumsolar ratio; the
clipped blob around the sun in the default image; the stars' pixels.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "data" / "sun.json"
PAGE = ROOT / "docs" / "guide" / "sun.md"
LUMA = np.array([0.2126, 0.7152, 0.0722])
CD = 20_000.0


def buie(theta_mrad, csr):
    kappa = 0.9 * math.log(13.5 * csr) * csr**-0.3
    gamma = 2.2 * math.log(0.52 * csr) * csr**0.43 - 0.1
    return math.exp(kappa) * np.asarray(theta_mrad, float) ** gamma


def horizon() -> list[dict]:
    from seamirror.polar import mapping
    from seamirror.polar.below import sample_bilinear
    from seamirror.sky.atmosphere_map import atmosphere_map

    rows = []
    for el in (0.0, 2.0, 10.0):
        env = atmosphere_map(0.0, el, 3.0, size=512)
        disc = env.sun_radiance * CD
        e = max(el, 0.3)
        d = mapping.direction(1.0 / math.cos(math.radians(e)), e)
        sky = sample_bilinear(env.radiance, mapping.polar_uv(d, env.k)) * CD
        rows.append(
            {
                "elevation": el,
                "disc_cd_m2": float(disc @ LUMA),
                "sky_cd_m2": float(sky @ LUMA),
                "disc_rgb": [float(c) for c in disc / disc.max()],
            }
        )
    return rows


def grazing() -> dict:
    from seamirror.sky import atmosphere as atm

    a = atm.atmosphere(3.0)
    p = a.p
    r0 = a.r_obs
    depth = a.optical_depth(r0, 0.0)
    zenith = a.optical_depth(r0, 1.0)
    i = int(np.argmin(np.abs(atm.tables.WAVELENGTHS_NM - 560.0)))

    def chapman(h):
        return (
            math.sqrt(math.pi * r0 * h / 2)
            * (1 + h / (8 * r0))
            * math.exp(-(r0 - p.earth_radius_m) / h)
        )

    continental = atm.Atmosphere(3.0, replace(p, angstrom_alpha=1.3)).precompute()
    i550 = int(np.argmin(np.abs(atm.tables.WAVELENGTHS_NM - 550.0)))
    n = a.sizes.view_el - 1
    row = math.sqrt(10.0 / 90.0) * n  # the sky-view row at 10 deg up: el = 90 (i / n)^2
    return {
        "continental_tau_550": float(-np.log(continental.direct_transmittance(0.0))[i550]),
        "maritime_tau_550": float(-np.log(a.direct_transmittance(0.0))[i550]),
        "view_row_deg_at_10": 90.0 * ((row + 1) ** 2 - row**2) / n**2,
        "texel_deg_1024": math.degrees(1.0 / (1024 * 0.29)),
        "alpha": p.angstrom_alpha,
        "mie_g": p.mie_g,
        "peak_weight": p.mie_peak_weight,
        "peak_g": p.mie_peak_g,
        "cone_deg": math.degrees(atm.AUREOLE_CONE),
        "air_mass_rayleigh": float(depth[0] / zenith[0]),
        "air_mass_aerosol": float(depth[1] / zenith[1]),
        "air_mass_ozone": float(depth[2] / zenith[2]),
        "kasten_young_0": 38.0868,
        "chapman_rayleigh": float(chapman(p.rayleigh_scale_height_m) / zenith[0]),
        "chapman_aerosol": float(chapman(p.mie_scale_height_m) / zenith[1]),
        "tau_560": float(-np.log(a.direct_transmittance(0.0))[i]),
        "wavelength_nm": float(atm.tables.WAVELENGTHS_NM[i]),
    }


def aureole() -> dict:
    from seamirror import Camera, Scene, Sea, Session
    from seamirror.camera import pixel_rays
    from seamirror.polar import mapping
    from seamirror.sky import atmosphere as atm

    sc = Scene(sea=Sea(calm=True))
    sc.render.pipeline = "modern"
    sc.sun.azimuth_deg, sc.sun.elevation_deg = 0.0, 10.0
    eye = np.array([0.0, 0.0, 5.0])
    look = eye + 100 * mapping.direction(0.0, 15.0)
    sc.camera = Camera(eye=tuple(eye), look_at=tuple(look), fov_deg=24.0, width=480, height=480)
    with Session(sc) as s:
        lin = s.frame_linear().astype(np.float64) @ LUMA * CD
        env, cam = s.inputs.env, s.camera
    rays = pixel_rays(cam)
    theta = np.arccos(np.clip(rays @ env.sun_direction, -1.0, 1.0))
    above = rays[..., 2] > math.sin(math.radians(10.0))
    edges = np.radians(np.arange(0.3, 10.05, 0.1))
    mid = 0.5 * (edges[1:] + edges[:-1])
    rings = zip(edges[:-1], edges[1:], strict=True)
    prof = np.array([np.median(lin[above & (theta >= a) & (theta < b)]) for a, b in rings])
    disc = float(env.sun_radiance @ LUMA) * CD
    ring = mid < math.radians(2.5)
    circ = float(np.sum(prof[ring] * 2 * np.pi * np.sin(mid[ring]) * np.radians(0.1)))
    circ += float(prof[0] * 2 * np.pi * (math.cos(atm.SUN_RADIUS) - math.cos(edges[0])))
    csr = circ / (circ + disc * atm.sun_solid_angle())
    out = []
    for deg in (0.5, 1.0, 1.5, 2.0, 2.5, 4.0, 6.0, 9.5):
        j = int(np.argmin(np.abs(np.degrees(mid) - deg)))
        b = float(buie(mid[j] * 1000, csr) * disc) if deg <= 2.5 else None
        out.append({"deg": deg, "cd_m2": float(prof[j]), "buie_cd_m2": b})
    return {"disc_cd_m2": disc, "csr": float(csr), "profile": out}


def blob() -> dict:
    from seamirror import Scene, Session
    from seamirror.camera import pixel_rays
    from seamirror.shading.disc import DISC, disc_colour
    from seamirror.sky import atmosphere as atm
    from seamirror.tonemap import srgb_decode

    with Session(Scene()) as s:
        img = s.frame()[..., :3].astype(int)
        cam, env, exposure = s.camera, s.inputs.env, s.inputs.exposure
    rays = pixel_rays(cam)
    sky = rays[..., 2] > 0
    clipped = sky & (img.min(axis=-1) >= 254)
    angle = np.degrees(np.arccos(np.clip(rays @ env.sun_direction, -1, 1)))
    r, px = math.degrees(atm.SUN_RADIUS), cam.fov_deg / cam.height
    disc = img[angle < r - px]
    ring = img[(angle > r + px) & (angle < 2 * r)]

    def lum(x):
        return srgb_decode(np.asarray(x, float) / 255.0) @ LUMA

    glow = [
        {"deg": d, "rgb": [int(c) for c in np.median(img[sky & (abs(angle - d) < 0.1)], axis=0)]}
        for d in (1.0, 2.0, 4.0, 8.0, 16.0)
    ]
    return {
        "clipped_pixels": int(clipped.sum()),
        "disc_colour": [int(round(255 * c)) for c in disc_colour(env.sun_radiance, exposure)],
        "ring_colour": [int(c) for c in np.median(ring, axis=0)],
        "ring_max": [int(c) for c in ring.max(axis=0)],
        "contrast": float(lum(disc).min() / lum(ring).max()),
        "glow": glow,
        "knee": DISC.sky_knee,
        "ceiling": DISC.sky_ceiling,
        "shoulder": DISC.shoulder,
    }


def stars() -> dict:
    from seamirror import Camera, Scene, Sea, Session
    from seamirror.camera import pixel_rays
    from seamirror.shading.points import point_pixels

    def frame(on: bool):
        sc = Scene(sea=Sea(calm=True))
        sc.render.pipeline = "modern"
        sc.sun.elevation_deg = -30.0
        sc.sky.time_utc, sc.sky.latitude_deg, sc.sky.longitude_deg = "2026-01-15T22:00:00Z", 40, 0
        sc.sky.moon, sc.sky.stars, sc.sky.map_size = False, on, 1024
        look = (0.0, -100.0, 6.0 + 100 * math.tan(math.radians(35)))
        sc.camera = Camera(eye=(0, 0, 6.0), look_at=look, fov_deg=50.0, width=1280, height=720)
        with Session(sc) as s:
            return s.frame_linear().astype(np.float64), s.camera, s.inputs.env

    lit_frame, cam, env = frame(True)
    diff = (lit_frame - frame(False)[0]) @ LUMA
    sky = pixel_rays(cam)[..., 2] > 0.0
    lit = sky & (diff > 1e-3 * diff.max())
    rows, _, _ = point_pixels(cam, env.stars)
    return {"pixels_lit": int(lit.sum()), "stars_in_view": int(len(rows)), "size": "1280x720"}


def run() -> dict:
    return {
        "horizon": horizon(),
        "grazing": grazing(),
        "aureole": aureole(),
        "blob": blob(),
        "stars": stars(),
    }


def page(r: dict) -> str:
    hz = "\n".join(
        f"| {x['elevation']:g}° | {x['disc_cd_m2']:.3g} | {x['sky_cd_m2']:.3g} | "
        f"{x['disc_cd_m2'] / x['sky_cd_m2']:.3g} | "
        f"({', '.join(f'{c:.2f}' for c in x['disc_rgb'])}) |"
        for x in r["horizon"]
    )
    g = r["grazing"]
    a = r["aureole"]
    prof = "\n".join(
        f"| {x['deg']:g}° | {x['cd_m2']:.3g} | "
        + (
            f"{x['buie_cd_m2']:.3g} | {x['cd_m2'] / x['buie_cd_m2']:.2f} |"
            if x["buie_cd_m2"]
            else "— | — |"
        )
        for x in a["profile"]
    )
    b = r["blob"]
    glow = "\n".join(f"| {g['deg']:g}° from the sun | {tuple(g['rgb'])} |" for g in b["glow"])
    return f"""# The sun at the horizon, the aureole, the stars

*Generated by `scripts/measure_sun.py` from `docs/data/sun.json`; do not edit.*

The atmosphere sky (the default) carries the sun down to its last sliver, the glow around it
as measured clear skies have it, and the stars as points. All three are the same model in the
modern and reference pipelines; the classic pipeline reads them from the polar map.

## The setting sun

The disc's light is the top-of-atmosphere sun through the air along each chord's own grazing
path: the Rayleigh, aerosol and ozone optical depths of the straight path through the
spherical atmosphere (the transmittance table), per spectral bin. Near the horizon that changes
across the disc, so the disc is drawn in 16 horizontal strips (`PolarEnvMap.disc_rows`): the
lower limb redder and dimmer than the upper, the part below the sea horizon cut, and
`sun_radiance` the mean of the part that is up (what the glitter and the foam are lit by, over
that part's solid angle). The aerosol is maritime (Ångström exponent {g["alpha"]:g}, sea
salt): with Preetham's continental 1.3 the grazing path held {g["continental_tau_550"]:.1f}
optical depths at 550 nm at turbidity 3 and the sun set into the haze before it reached the
sea; now {g["maritime_tau_550"]:.1f}.

Turbidity 3, the disc's mean radiance and the sky 1° beside it along the horizon:

| sun | disc, cd/m² | sky, cd/m² | disc / sky | disc colour (linear, max 1) |
|---|---|---|---|---|
{hz}

The grazing path (0°, from 10 m): air masses {g["air_mass_rayleigh"]:.2f} (Rayleigh),
{g["air_mass_aerosol"]:.1f} (aerosol), {g["air_mass_ozone"]:.2f} (ozone); Chapman's grazing
closed form gives {g["chapman_rayleigh"]:.2f} and {g["chapman_aerosol"]:.1f}; Kasten & Young's
(1989) table {g["kasten_young_0"]:.2f} for the whole refracting atmosphere (the straight path
through one 8 km exponential layer is 7 % shorter). Optical depth at {g["wavelength_nm"]:.0f}
nm: {g["tau_560"]:.2f}. Tested: the per-bin optical depths against the closed forms (Chapman
for the exponential layers, the ozone tent's exact line integral) within 1 %, the Rayleigh air
mass against Kasten & Young within 8 % from 0 to 30°.

## The aureole

The aerosol's phase function has two terms: a broad Cornette–Shanks lobe (g = {g["mie_g"]:g})
and {100 * g["peak_weight"]:g} % in a narrow Henyey–Greenstein forward lobe (g =
{g["peak_g"]:g}), the diffraction peak of the coarse sea-salt particles. The sky-view table
cannot hold that lobe (its rows are {g["view_row_deg_at_10"]:.2f}° apart 10° up), so it holds
it flat within {g["cone_deg"]:g}° of the sun, and each polar-map texel there gets the rest at
its own angle from the sun (`sky/aureole.py`). A texel of the default 1024² map is
{g["texel_deg_1024"]:.2f}°, fine enough for the profile from the limb out; modern reads it
at level 0.

Read back from a modern linear frame (sun at 10°, rings of 0.1° over the sun), against the
measured clear-sky profile of Buie, Monger & Dey (2003, *Solar Energy* 74, 113; defined from
the limb to 2.5°) at the model's own circumsolar ratio, CSR = {a["csr"]:.3f}:

| from the sun | sky, cd/m² | Buie, cd/m² | ratio |
|---|---|---|---|
{prof}

The disc: {a["disc_cd_m2"]:.3g} cd/m². Tested within a factor 1.5 of Buie from 0.5 to 2.5°,
and falling more than five-fold from 1° to 4°.

## The disc in the default image

The display image holds the disc's brightest channel at the tone curve's shoulder (exposed
{b["shoulder"]:g}), so it keeps its hue, here {tuple(b["disc_colour"])}; the disc hides the
aureole's core behind it. The sky around it is held the same way, softly: where the exposed
sky's brightest channel m passes a knee ({b["knee"]:g}) the whole colour is scaled so that m
rolls off toward a ceiling ({b["ceiling"]:g}) under the disc's shoulder,
h(m) = k + (c − k)·v/(1 + v) with v = ln(m/k)·k/(c − k) (value and slope continuous at the
knee, rising with log m over the aureole's decades and never reaching c). The aureole's core,
10²–10⁴ times the knee, keeps its warm hue and a gradient instead of clipping white, and the
disc stands out of it as the brightest thing in the sky. In the default image (clipped sky
pixels: {b["clipped_pixels"]}):

| | sRGB |
|---|---|
| the disc | {tuple(b["disc_colour"])} |
| the ring 1–2 disc radii out (median) | {tuple(b["ring_colour"])} |
{glow}

The disc's display luminance is {b["contrast"]:.2f}× the brightest pixel of that ring. Tested
(`tests/test_sun_display.py`): the roll-off's closed form and its GLSL twin, the sky's pixels
read back against the NumPy twin (within 1/255), and in the default image the disc's
luminance over 1.15× the ring's, each channel above it, the ring's hue warm (red − blue > 25),
and no other sky pixel as bright. The reference pipeline's image is drawn the same way (its
pixels wholly sky held, those on the disc at the shoulder), so `compare` measures rendering
error, not a display policy. The sea's glitter is not held (its sparkles clip white).

## The stars

Each star's light (Hipparcos magnitude, black-body colour, dimmed by the air at its
elevation) is one point: the modern pipeline draws it as one GL point in the pixel its
direction falls in, the reference adds it to its traced sky pixel, each with the star's whole
energy (radiance = illuminance / the pixel's solid angle); stars sharing a pixel are summed. The
polar map still holds them (splatted bilinearly into four texels, energy exact), for the sea's
reflections and the classic pipeline. A night view south at {r["stars"]["size"]} (Sirius,
Orion): {r["stars"]["pixels_lit"]} sky pixels lit, for
{r["stars"]["stars_in_view"]} pixels that hold stars (those the sea hides excepted).
Tested: every star's pixel holds its energy within 0.2 %, nothing around it changes, in
modern and the reference.
"""


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--docs", action="store_true", help="rewrite the page from the JSON only")
    args = ap.parse_args()
    if not args.docs:
        report = run()
        DATA.write_text(json.dumps(report, indent=1, sort_keys=True) + "\n")
    report = json.loads(DATA.read_text())
    PAGE.write_text(page(report))
    return 0


if __name__ == "__main__":
    sys.exit(main())
