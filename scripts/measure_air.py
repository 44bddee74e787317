#!/usr/bin/env python3
"""Measure the air and the round Earth and write docs/data/air.json, then docs/guide/air.md.

    python scripts/measure_air.py            # measure (about a minute) and write both
    python scripts/measure_air.py --docs     # rewrite air.md from the JSON only

The horizon's dip read from rendered pixels (the modern pipeline's sea/sky boundary in the
central column of a level camera, 0.02 degrees a row) from 6 m to 10 km, against the sphere's
arccos(R / (R + h)); the transmittance to the horizon against its closed form; the in-scatter of
a long path against the sky's horizon radiance; the aerial table's build time; the tables of
an eye that changes height (grid heights blended) against the exact ones; the in-scatter from
a high eye against the brute-force quadrature of tests/test_air_aerosol.py; the sky seen from
the eye's height (zenith transmittance against its closed form, zenith colour).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "data" / "air.json"
PAGE = ROOT / "docs" / "guide" / "air.md"
HEIGHTS = (6.0, 100.0, 1000.0, 10_000.0)


def horizon_dips() -> list[dict]:
    import numpy as np

    from seamirror.scene import Camera, RenderSettings, Scene, Sea
    from seamirror.sea.earth import EARTH_RADIUS_M
    from seamirror.session import Session

    rows = []
    for h in HEIGHTS:
        cam = Camera(eye=(0.0, 0.0, h), look_at=(0.0, 1000.0, h), fov_deg=8.0, width=48, height=400)
        scene = Scene(camera=cam, sea=Sea(calm=True), render=RenderSettings(debug_view="fresnel"))
        with Session(scene) as s:
            sea = s.frame_linear()[:, cam.width // 2, 0] > 0.0
        first = int(np.argmax(sea))
        f = 0.5 * cam.height / math.tan(math.radians(cam.fov_deg) / 2)
        # the boundary lies between the centres of the last sky row and the first sea row
        el = [
            -math.degrees(math.atan((y + 0.5 - 0.5 * cam.height) / f)) for y in (first - 1, first)
        ]
        rows.append(
            {
                "eye_m": h,
                "sphere_dip_deg": math.degrees(math.acos(EARTH_RADIUS_M / (EARTH_RADIUS_M + h))),
                "sqrt_2h_over_r_deg": math.degrees(math.sqrt(2 * h / EARTH_RADIUS_M)),
                "measured_dip_deg": -0.5 * (el[0] + el[1]),
                "row_deg": el[0] - el[1],
                "horizon_km": math.sqrt(2 * h * EARTH_RADIUS_M) / 1000.0,
            }
        )
    return rows


def air_checks() -> dict:
    import numpy as np

    from seamirror.polar.envmap import CD_PER_UNIT
    from seamirror.polar.mapping import direction
    from seamirror.sea.earth import curvature, horizon_distance
    from seamirror.sky import atmosphere_tables as tables
    from seamirror.sky.aerial import AERIAL, build_aerial, optical_depth_along, path_samples
    from seamirror.sky.atmosphere import atmosphere

    atm = atmosphere(3.0)
    c = curvature("round")
    p = atm.p
    green = int(np.argmin(abs(tables.WAVELENGTHS_NM - 550.0)))
    out: dict = {"horizon_paths": []}
    for h in HEIGHTS:
        q = horizon_distance(h, c)
        _, alt, ds, length = path_samples(h, np.array([q]), c, AERIAL.transmittance_steps)
        _, tau = optical_depth_along(atm, alt, ds)
        # the tangent path's closed form: altitude h (1 - u)^2 along it
        col = {
            hh: length[0] * 0.5 * math.sqrt(math.pi * hh / h) * math.erf(math.sqrt(h / hh))
            for hh in (p.rayleigh_scale_height_m, p.mie_scale_height_m)
        }
        closed = (
            atm.rayleigh[green] * col[p.rayleigh_scale_height_m]
            + atm.mie_ext[green] * col[p.mie_scale_height_m]
        )
        out["horizon_paths"].append(
            {
                "eye_m": h,
                "path_km": float(length[0]) / 1000.0,
                "tau_550": float(tau[0, green]),
                "tau_550_closed_form": closed,
                "aerosol_transmittance_550": math.exp(
                    -atm.mie_ext[green] * col[p.mie_scale_height_m]
                ),
                "transmittance_550": math.exp(-closed),
            }
        )
    sun = direction(0.0, 10.0)
    table = build_aerial(atm, p.observer_height_m, sun, 0.0)
    sky = atm.sky_view(10.0)
    n = table.inscatter.shape[1]
    y = np.array([0.2126, 0.7152, 0.0722])  # luminance of linear sRGB
    out["long_path"] = [
        {
            "azimuth_from_sun_deg": 180.0 * (i / (n - 1)) ** 2,
            "inscatter_cd_m2": float(table.inscatter[-1, i] @ y * CD_PER_UNIT),
            "horizon_sky_cd_m2": float(sky[0, j] @ y),
        }
        for i, j in ((0, 0), (5, 21), (n - 1, 63))
    ]
    sun = direction(8.0, 10.0)
    build_aerial(atm, 6.0, sun, c)
    times = []
    for _ in range(21):
        t0 = time.process_time()
        build_aerial(atm, 6.0, sun, c)
        times.append((time.process_time() - t0) * 1000.0)
    out["table_ms_cpu_median"] = sorted(times)[10]
    out["table_size"] = [AERIAL.distance, AERIAL.azimuth, AERIAL.steps]
    return out


def height_checks() -> dict:
    """The aerial tables of an eye that changes height, the in-scatter from a high eye, and the
    sky seen from the eye's height."""
    import numpy as np

    sys.path.insert(0, str(ROOT / "tests"))  # the quadrature the test holds the table to
    from seamirror import Scene
    from seamirror.pipelines.air import HEIGHT_STEPS, AirModel, height_bracket
    from seamirror.polar.below import sample_bilinear
    from seamirror.polar.mapping import polar_uv
    from seamirror.scene import Sky, Sun
    from seamirror.sky import atmosphere_tables as tables
    from seamirror.sky.aerial import build_aerial
    from seamirror.sky.atmosphere import atmosphere, atmosphere_at
    from seamirror.sky.atmosphere_map import atmosphere_map
    from seamirror.sky.environment import SKY_STEPS, eye_sky
    from test_air_aerosol import SUN_EL, brute_inscatter

    out: dict = {"height_steps": HEIGHT_STEPS, "sky_steps": SKY_STEPS}
    air = AirModel(Scene())
    atm = atmosphere(air.turbidity)
    worst_t = worst_l = 0.0
    for h in (0.7, 2.3, 3.3, 30.0, 173.0, 1000.0, 4321.0, 10000.0):
        got, want = air.table(h), build_aerial(atm, h, air.sun, air.curv)
        worst_t = max(worst_t, float(np.abs(got.transmittance - want.transmittance).max()))
        err = np.abs(got.inscatter - want.inscatter).max() / want.inscatter.max()
        worst_l = max(worst_l, float(err))
    out["blend_t_abs"], out["blend_l_rel"] = worst_t, worst_l
    buoy = AirModel(Scene())
    heights = 3.0 + 0.8 * np.sin(np.linspace(0.0, 20.0 * math.pi, 400))
    for h in heights:
        buoy.table(float(h))
    out["buoy"] = {
        "frames": len(heights),
        "builds": buoy.builds,
        "cells": len({height_bracket(float(h))[0] for h in heights}),
    }
    sun = np.array([0.0, math.cos(SUN_EL), math.sin(SUN_EL)])
    high = []
    for h in (3000.0, 8000.0):
        table = build_aerial(atm, h, sun, 0.0)
        rows = table.inscatter.shape[0]
        for row in (1, 3):
            q = table.q_max * (row / (rows - 1)) ** 2
            want = brute_inscatter(atm, h, q, 0.0)
            high.append(
                {
                    "eye_m": h,
                    "q_km": q / 1000.0,
                    "ratio": float((table.inscatter[row, 0] / want).max()),
                    "ratio_min": float((table.inscatter[row, 0] / want).min()),
                }
            )
    out["high_inscatter"] = high
    sky, sun_s = Sky(), Sun()
    sky.map_size = 256
    y = np.array([0.2126, 0.7152, 0.0722])
    base = atmosphere_map(sun_s.azimuth_deg, sun_s.elevation_deg, sky.turbidity, size=256)
    zenith = polar_uv(np.array([0.0, 0.0, 1.0]), base.k)
    views = []
    for h in (10.0, 1000.0, 3000.0, 10000.0):
        a = atmosphere_at(sky.turbidity, h)
        p = a.p
        top = p.top_radius_m - p.earth_radius_m
        col = {
            hh: hh * (math.exp(-h / hh) - math.exp(-top / hh))
            for hh in (p.rayleigh_scale_height_m, p.mie_scale_height_m)
        }
        green = int(np.argmin(abs(tables.WAVELENGTHS_NM - 550.0)))
        closed = (
            a.rayleigh[green] * col[p.rayleigh_scale_height_m]
            + a.mie_ext[green] * col[p.mie_scale_height_m]
            + a.ozone[green] * p.ozone_half_width_m
        )
        img = eye_sky(sun_s, sky, h)
        z = sample_bilinear(base.radiance if img is None else img, zenith) * 20_000.0
        views.append(
            {
                "eye_m": h,
                "tau_550": float(-np.log(a.direct_transmittance(90.0))[green]),
                "tau_550_closed_form": closed,
                "zenith_cd_m2": float(z @ y),
                "zenith_b_over_r": float(z[2] / z[0]),
            }
        )
    out["sky_views"] = views
    t0 = time.perf_counter()
    atmosphere_map(
        sun_s.azimuth_deg, sun_s.elevation_deg, sky.turbidity, size=1024, observer_height_m=1234.0
    )
    out["sky_map_s"] = time.perf_counter() - t0
    return out


def run() -> dict:
    return {"horizon": horizon_dips(), **air_checks(), **height_checks()}


def page(d: dict) -> str:
    dips = "\n".join(
        f"| {r['eye_m']:g} m | {r['horizon_km']:.1f} km | {r['sqrt_2h_over_r_deg']:.3f}° | "
        f"{r['sphere_dip_deg']:.3f}° | {r['measured_dip_deg']:.3f}° ± {r['row_deg'] / 2:.3f}° |"
        for r in d["horizon"]
    )
    paths = "\n".join(
        f"| {r['eye_m']:g} m | {r['path_km']:.1f} km | {r['tau_550']:.3f} | "
        f"{r['tau_550_closed_form']:.3f} | {r['aerosol_transmittance_550']:.2f} | "
        f"{r['transmittance_550']:.3g} |"
        for r in d["horizon_paths"]
    )
    long = "\n".join(
        f"| {r['azimuth_from_sun_deg']:.0f}° | {r['inscatter_cd_m2']:.0f} | "
        f"{r['horizon_sky_cd_m2']:.0f} | {r['inscatter_cd_m2'] / r['horizon_sky_cd_m2']:.3f} |"
        for r in d["long_path"]
    )
    q, a, s = d["table_size"]
    ship = d["horizon_paths"][0]
    high = "\n".join(
        f"| {r['eye_m']:g} m | {r['q_km']:.0f} km away | {r['ratio_min']:.4f}–{r['ratio']:.4f} |"
        for r in d["high_inscatter"]
    )
    views = "\n".join(
        f"| {r['eye_m']:g} m | {r['tau_550']:.4f} | {r['tau_550_closed_form']:.4f} | "
        f"{r['zenith_cd_m2']:.0f} | {r['zenith_b_over_r']:.2f} |"
        for r in d["sky_views"]
    )
    return f"""# The air and the round Earth

*Generated by `scripts/measure_air.py` from `docs/data/air.json`; do not edit.*

The modern and reference pipelines draw the sea on a round Earth and through the air between
the eye and every sea point. Both are on by default and each can be switched off:

| Effect | On (default) | Off |
|---|---|---|
| the round Earth | `[sea] earth = "round"` | `earth = "flat"` or `--earth flat`: the plane z = 0 |
| aerial perspective | `[sky] aerial_perspective = true` | `= false` or `--no-aerial` |

With both off (`--earth flat --no-aerial`) every pixel is the one the seed's flat sea gave,
bit for bit: the shaders compile the old code (`scripts/golden.py check --seed-air`). Aerial
perspective needs the physical atmosphere sky (`[sky] model = "atmosphere"`, the default): a
Preetham sky or a map file has no model of the air, so there it is off. The classic pipeline
stays the seed's: flat, no air.

## The round Earth

The sea's mean surface drops d²/2R at horizontal distance d from the point under the eye
(R = 6371 km), so the horizon lies √(2hR) away and dips by atan(√(2h/R)) below the horizontal.
The mesh's rest points, the screen pass beyond the mesh, the horizon rows, the reference's rays
(marched under the crests' curved bound) and the dataset's horizon label all use that surface.
Each sea point is shaded in its own frame: its view ray tilted by the surface's slope 2d/2R
there, so a ray that grazes the sphere reflects the horizon's sky, as the sea at the horizon
does. The sun keeps the eye's frame (its elevation at a point d away differs by d/R: 0.08° at
the horizon from 6 m, 3° from 10 km). The sky between the horizontal and the dipped horizon is
the horizon's sky. From a high eye that looks up or down the horizon's image is a curve, not a
row: the dataset's `horizon_curve` label holds it.

The dip measured from rendered pixels (the modern pipeline's sea/sky boundary in the central
column, a level camera at 0.02° a row; ± half a row):

| Eye | Horizon | √(2h/R) | Sphere, arccos(R/(R+h)) | Rendered |
|---|---|---|---|---|
{dips}

## Aerial perspective

Between the eye and a sea point the air removes light (transmittance T) and scatters sunlight
in (L_in): the eye sees T·L_sea + L_in. Every sea point lies on the mean surface, so for one
eye height and one sun both depend only on the point's distance q and its azimuth from the sun.
`sky.aerial` builds a table of {q} distances (q = q_max·x², to just past the horizon) by {a}
azimuths (dense toward the sun's glow) per scene from the physical atmosphere's own
coefficients and tables, as Hillaire (2020) builds his aerial-perspective volume: each path is
marched in {s} segments, each integrated exactly as uniform air (the sun's transmittance with
the Earth's shadow, Rayleigh and Cornette–Shanks phase functions, and the multiple-scattering
table), the transmittance on a finer march of its own. It takes about
{d["table_ms_cpu_median"]:.0f} ms of CPU; each pixel reads it with one bilinear lookup.
Spectral on the atmosphere's 16 bins, converted once:
L_in to linear sRGB, T as the transmittance of white light.

The transmittance of the path to the horizon at 550 nm against its closed form (the tangent
path's altitude is h(1 − u)² along it, so each layer's column is L·√(πH/h)/2·erf(√(h/H))):

| Eye | Path | τ (table's march) | τ (closed form) | T of the aerosol alone | T |
|---|---|---|---|---|---|
{paths}

From a ship (6 m) the default aerosol alone passes {ship["aerosol_transmittance_550"]:.2f}
of the light over the 8.7 km to the horizon and all the air together
{ship["transmittance_550"]:.2f} (a continental aerosol of optical depth 0.2 would pass about a
quarter): distant sea loses its contrast and takes the colour of the haze, and the haze
thickens toward the horizon. A path long enough to be opaque scatters in the sky's own horizon
radiance (the sky-view table, from the same 10 m), which checks the two against each other
(luminance, sun at 10°):

| Azimuth from the sun | L_in of a 200 km path (cd/m²) | Horizon sky (cd/m²) | Ratio |
|---|---|---|---|
{long}

## An eye that changes height

An eye riding a buoy (`--ride buoy`) or flying a path changes height every frame, and a table
per frame would cost its {d["table_ms_cpu_median"]:.0f} ms every frame. Tables are built only at
grid heights, {d["height_steps"]} per octave through the default eye's 6 m
(6 m · 2^(i/{d["height_steps"]}): the default view's table is exact), kept (64 of them, 12 kB
each), and the eye's table is the blend, linear in log height, of the two that bracket it,
entry by entry: every table's row x lies at the same fraction x² of its reach, and the blend
takes the eye's own reach. Its error is linear interpolation's, w(1 − w)/2 · Δ² f'' with
Δ = ln 2/{d["height_steps"]}: against the exact table from 0.7 m to 10 km at most
{d["blend_t_abs"]:.1e} in T and {d["blend_l_rel"]:.1e} of the table's brightest L_in, far below a
display step (1/255). A buoy heaving 3 ± 0.8 m for {d["buoy"]["frames"]} frames built
{d["buoy"]["builds"]} tables ({d["buoy"]["cells"]} grid cells), once each. A table is a function of
its grid height alone and the blend of the eye's height alone, so a frame's bytes do not depend
on what was rendered before (tested cold against warm, and a buoy frame rendered first or after
others). Tested: `tests/test_air_cache.py`.

From a high eye most of the path lies above the thin maritime aerosol (scale height 1.2 km,
the air's 8 km), so there each layer's own scale height decides how much light the path
scatters in. The table's L_in from a high eye over a flat sea (sun 60° up) against a
brute-force quadrature of the same integral (20 000 midpoints, each layer's density and the
optical depths in closed form; `tests/test_air_aerosol.py`, within 1.5 %):

| Eye | Sea point | L_in / quadrature (per channel) |
|---|---|---|
{high}

## The sky from the eye's height

The sky the eye sees directly is the sky from its own height; the sea reflects the sky seen
from the sea (a reflected ray starts at the sea point), the scene's map. The atmosphere's
transmittance and multiple-scattering tables hold every altitude, so an observer h up
(`sky.atmosphere.atmosphere_at`) shares them and only its sky-view table is marched from
there; `atmosphere_map(observer_height_m=h)` is that sky as a map. Maps are built at grid
heights 10 m · 2^(i/{d["sky_steps"]}) and blended in log height like the aerial tables
(`sky.environment.eye_sky`; a 1024² map takes {d["sky_map_s"]:.1f} s here); at 10 m or lower the
scene's map serves unchanged, so every view from a ship or a buoy keeps its pixels. The modern
pipeline's sky pass, the reference's rays that miss the sea and the auto-exposure meter read
it.

Toward the zenith the transmittance from h is exp(−τ(h)), τ(h) the column above h: each
exponential layer's β·H·(e^(−h/H) − e^(−top/H)) and the ozone's whole tent. At 550 nm, and the
zenith's colour (sun at 10°):

| Eye | τ (the tables) | τ (closed form) | zenith, cd/m² | zenith blue / red |
|---|---|---|---|---|
{views}

Tested (`tests/test_sky_altitude.py`): τ within 0.5 % from 10 m to 10 km, the zenith darker and
bluer with height, the blend against the exact map at the eye's height, and the sky pixels of
both pipelines from 5 km against the eye's map read back (from 6 m: the scene's map).

Not modelled: light of the moon and the night glow scattered in the path (at night the air
still dims the sea); from a high eye the sky between the horizontal and the dipped horizon is
the horizon's sky from that height (the sky-view table starts at 0°), and the sun's disc
keeps its sea-level radiance and hue. Auto exposure meters the sky the eye sees (tested: a
view 45° up from 8 km meters the eye's darker sky, not the sea-level one).
"""


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--docs", action="store_true", help="rewrite the page from the JSON only")
    ns = ap.parse_args(argv)
    if not ns.docs:
        DATA.write_text(json.dumps(run(), indent=1) + "\n")
    PAGE.write_text(page(json.loads(DATA.read_text())))
    print(f"wrote {PAGE.relative_to(ROOT)} from {DATA.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
