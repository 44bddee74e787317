#!/usr/bin/env python3
"""A small mutation sweep: inject plausible bugs one at a time and check the tests notice.

Each mutant replaces one exact snippet of one source file (a sign, a constant, a dropped
weight, a swapped axis), runs the tests most likely to notice (or the whole suite with --full)
under a timeout, and always restores the file. A mutant is *caught* when the tests fail; the
score is caught/total. A survivor is a bug today's tests would not see: write a test for it.

    .venv/bin/python scripts/mutate.py               # every mutant, its own tests (~3 min)
    .venv/bin/python scripts/mutate.py --full        # every mutant against the whole suite
    .venv/bin/python scripts/mutate.py -k jonswap    # mutants whose description matches
    .venv/bin/python scripts/mutate.py --list

It refuses to start on a dirty source tree (a crash mid-mutant could otherwise lose work), and
restores the file on Ctrl-C too.
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "seamirror"


@dataclass(frozen=True)
class Mutant:
    file: str  # relative to src/seamirror
    original: str  # must occur exactly once in the file
    mutated: str
    description: str
    tests: tuple[str, ...]  # test files (relative to tests/) most likely to catch it


M = Mutant


def H(name: str) -> str:
    """One test of tests/test_hostile.py (a node id: the file's other tests take minutes)."""
    return f"test_hostile.py::test_{name}"


MUTANTS = [
    # -- the survivors the sweep of issue 9 found -------------------------------------------
    M(
        "waves/synth.py",
        "w = np.maximum(1.0, np.round(w / w0)) * w0",
        "w = w",
        "period: frequency quantisation removed (t % period alone)",
        ("test_period_wrap.py", "test_waves_tiles.py"),
    ),
    M(
        "output.py",
        "            yield tmp_path\n",
        "            yield target\n",
        "atomic_path writes the target directly",
        ("test_output.py", "test_cli_folders.py"),
    ),
    M(
        "sky/preetham.py",
        "[0.11693, -0.21196, 0.06052, 0.25886]",
        "[0.11693, -0.21196, 0.06052, 0.27886]",
        "Preetham zenith x constant",
        ("test_preetham.py", "test_preetham_chromaticity.py"),
    ),
    M(
        "sky/preetham.py",
        "(-0.0950, 0.0092)",
        "(-0.0950, 0.0192)",
        "Preetham Perez y coefficient B",
        ("test_preetham.py", "test_preetham_chromaticity.py"),
    ),
    M(
        "waves/params.py",
        "gamma: float = 3.3",
        "gamma: float = 1.0",
        "JONSWAP without peak enhancement",
        ("test_waves_spectrum.py", "test_spectrum_closed_forms.py"),
    ),
    M(
        "waves/spectrum.py",
        "np.where(w <= wp, p.sigma_low, p.sigma_high)",
        "np.where(w <= wp, p.sigma_high, p.sigma_low)",
        "JONSWAP widths swapped",
        ("test_waves_spectrum.py", "test_spectrum_closed_forms.py"),
    ),
    M(
        "waves/params.py",
        "s_high_exp: float = -2.5",
        "s_high_exp: float = -1.5",
        "Mitsuyasu exponent above the peak",
        ("test_waves_spectrum.py", "test_spectrum_closed_forms.py"),
    ),
    M(
        "hdri/resample.py",
        "omega = (2 * math.pi * f / w) * (math.pi / h) * np.cos(np.radians(el))",
        "omega = (2 * math.pi * f / w) * (math.pi / h) * np.ones_like(el)",
        "HDRI pixel solid angle without cos(elevation)",
        ("test_hdri.py", "test_solid_angle_weights.py"),
    ),
    M(
        "shading/water.py",
        "w = texel_solid_angle(n, k) * np.clip(d[..., 2], 0.0, None)",
        "w = texel_solid_angle(n, k) * (d[..., 2] > 0)",
        "water colour (every pipeline's) without the cosine weight",
        ("test_classic.py", "test_solid_angle_weights.py", "test_modern.py"),
    ),
    # -- more of the same kinds: constants, signs, axes, weights --------------------------
    M(
        "constants.py",
        "k: float = 0.29",
        "k: float = 0.30",
        "polar map radius constant",
        ("test_mapping.py", "test_shaders_and_mesh.py"),
    ),
    M(
        "polar/mapping.py",
        "phi = np.arctan2(d[..., 1], d[..., 0])",
        "phi = np.arctan2(d[..., 0], d[..., 1])",
        "polar map: x and y swapped",
        ("test_mapping.py", "test_sky_map.py"),
    ),
    M(
        "constants.py",
        "water_ior: float = 1.333",
        "water_ior: float = 1.5",
        "index of refraction of water",
        ("test_fresnel.py", "test_classic.py"),
    ),
    M(
        "vertex/fresnel.py",
        "return np.sqrt(n * n - 1.0 + c * c)",
        "return np.sqrt(n * n - 1.0 + c)",
        "Fresnel g term",
        ("test_fresnel.py",),
    ),
    M(
        "gl/shaders/fresnel.glsl",
        "float b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);",
        "float b = (c * (g + c) - 1.0) / (c * (g - c) - 1.0);",
        "GLSL Fresnel sign",
        ("test_fresnel.py", "test_classic.py"),
    ),
    M(
        "constants.py",
        "sun_diameter_deg: float = 0.533",
        "sun_diameter_deg: float = 0.6",
        "sun diameter",
        ("test_classic.py", "test_preetham.py", "test_sky_map.py"),
    ),
    M(
        "constants.py",
        "g: float = 9.80665",
        "g: float = 9.0",
        "gravity",
        ("test_waves_spectrum.py", "test_waves_tiles.py"),
    ),
    M(
        "tonemap.py",
        "SRGB_GAMMA = 2.4",
        "SRGB_GAMMA = 2.2",
        "sRGB gamma exponent",
        ("test_classic_map.py", "test_sky_map.py"),
    ),
    M(
        "astro/sun.py",
        "azimuth = math.degrees(math.atan2(east, north)) % 360.0",
        "azimuth = math.degrees(math.atan2(north, east)) % 360.0",
        "sun azimuth axes swapped",
        ("test_sunpos.py",),
    ),
    M(
        "astro/sun.py",
        "hour_angle = math.radians((minutes + eot + 4.0 * lon_deg) / 4.0 - 180.0)",
        "hour_angle = math.radians((minutes - eot + 4.0 * lon_deg) / 4.0 - 180.0)",
        "equation of time sign",
        ("test_sunpos.py",),
    ),
    M(
        "sky/preetham.py",
        "- 0.2155 * turbidity + 2.4192",
        "- 0.2155 * turbidity + 2.5192",
        "Preetham zenith luminance constant",
        ("test_preetham.py",),
    ),
    M(
        "polar/below.py",
        "w = smoothstep(depth / blend_deg) if",
        "w = (depth / blend_deg) if",
        "below band: linear instead of smoothstep blend",
        ("test_below.py",),
    ),
    M(
        "hdri/resample.py",
        "w = np.cos(np.radians(90.0 - 180.0 * (np.arange(h) + 0.5) / h)).astype(np.float32)",
        "w = np.ones(h, np.float32)",
        "HDRI pyramid rows without cos(elevation)",
        ("test_hdri.py", "test_solid_angle_weights.py"),
    ),
    M(
        "camera.py",
        "r = np.cross(f, (0.0, 0.0, 1.0))",
        "r = np.cross((0.0, 0.0, 1.0), f)",
        "camera right vector flipped",
        ("test_classic.py", "test_shaders_and_mesh.py"),
    ),
    M(
        "waves/spectrum.py",
        "return np.sqrt(self.g * k * (1.0 + (k / self.params.k_m) ** 2))",
        "return np.sqrt(self.g * k * (1.0 + (k / self.params.k_m)))",
        "capillary dispersion term",
        ("test_waves_spectrum.py", "test_waves_tiles.py"),
    ),
    M(
        "waves/spectrum.py",
        "az = math.radians(wind_direction_deg + 180.0)",
        "az = math.radians(wind_direction_deg)",
        "waves travel into the wind",
        ("test_waves_tiles.py", "test_waves_spectrum.py"),
    ),
    M(
        "output.py",
        "            os.chmod(tmp_path, new_file_mode())\n",
        "",
        "outputs keep mkstemp's 0600",
        ("test_output.py",),
    ),
    M(
        "output.py",
        '    spec.attribute("DateTime", EXR_DATETIME)\n',
        "",
        "EXR stamped with the time of writing",
        ("test_output.py",),
    ),
    M(
        "gl/context.py",
        "    for obj in attachments:\n        if obj is not None:\n            obj.release()\n",
        "",
        "framebuffer attachments leaked",
        ("test_gl_release.py",),
    ),
    M(
        "imagefile.py",
        "        if w * h > max_pixels:",
        "        if w * h > max_pixels * 4:",
        "declared image size not checked",
        ("test_bad_input.py",),
    ),
    M(
        "fieldcheck.py",
        "        if not math.isfinite(f):",
        "        if False:",
        "NaN accepted in scene fields",
        ("test_bad_input.py",),
    ),
    # -- the modules of the modern pipeline, the atmosphere, moon, stars and HDRI sun --------
    M(
        "pipelines/modern.py",
        "res = (float(res_along), float(res_across))",
        "res = (float(res_across), float(res_along))",
        "modern: residual slope variance along / across the wind swapped (the residual is "
        "only ~0.1 % anisotropic, Mitsuyasu's s << 1 there: no image shows it, the split does)",
        ("test_modern_anisotropy.py", "test_modern.py"),
    ),
    M(
        "pipelines/modern.py",
        "return wind, res, (along * scale, across * scale)",
        "return wind, res, (across * scale, along * scale)",
        "modern: whole-sea variance (Smith masking) along / across swapped",
        ("test_modern_anisotropy.py", "test_modern_glint.py"),
    ),
    M(
        "shading/glint.py",
        "(4 * eye_dir[..., 2] * h[..., 2] ** 4 * masking)",
        "(4 * eye_dir[..., 2] * h[..., 2] ** 3 * masking)",
        "glint twin: h_z^3 instead of h_z^4",
        ("test_modern_twins.py",),
    ),
    M(
        "shading/moments.py",
        "return hx * u[0] + hy * u[1], hx * c[0] + hy * c[1]",
        "return hx * c[0] + hy * c[1], hx * u[0] + hy * u[1]",
        "band moments: along / across the wind swapped",
        ("test_modern_anisotropy.py", "test_modern_glint.py"),
    ),
    M(
        "shading/moments.py",
        "return np.maximum(m[..., 2:] - m[..., :2] ** 2, 0.0)",
        "return np.maximum(m[..., 2:] - m[..., :2], 0.0)",
        "moments twin: unresolved variance E[s^2] - E[s] (square dropped)",
        ("test_modern_twins.py",),
    ),
    M(
        "shading/moments.py",
        "[MOMENT_ZERO + 0.5, MOMENT_ZERO + 0.5, 0.5, 0.5]",
        "[MOMENT_ZERO, MOMENT_ZERO, 0.0, 0.0]",
        "moment codes truncated instead of rounded",
        ("test_modern_twins.py", "test_modern.py"),
    ),
    M(
        "shading/filtering.py",
        "ang2 = 2.0 * (var[..., 0] + var[..., 1])",
        "ang2 = 1.0 * (var[..., 0] + var[..., 1])",
        "sky lod twin: reflected spread 1 sigma per slope sigma",
        ("test_modern_twins.py",),
    ),
    M(
        "sea/gpu_grid.py",
        "dz = np.minimum(d[..., 2], -np.hypot(d[..., 0], d[..., 1]) * frame.tan_dip)",
        "dz = d[..., 2]",
        "GPU grid twin: rays not held below the horizon",
        ("test_modern_twins.py", "test_view_parts.py"),
    ),
    M(
        "gl/shaders/glint.glsl",
        "float v = 0.25 * r * r;",
        "float v = 0.5 * r * r;",
        "GLSL sun disc covariance r^2/2 instead of r^2/4",
        ("test_modern_twins.py", "test_modern.py"),
    ),
    M(
        "gl/shaders/modern_shade.glsl",
        "vec2 slope = mean.x * u_wind + mean.y * vec2(-u_wind.y, u_wind.x);",
        "vec2 slope = mean.x * u_wind + mean.y * vec2(u_wind.y, -u_wind.x);",
        "GLSL world normal: across-wind axis clockwise",
        ("test_modern_twins.py", "test_modern.py"),
    ),
    M(
        "gl/shaders/modern_shade.glsl",
        "s.var += max(m.zw * scale * scale - mean * mean, 0.0);",
        "s.var += max(m.zw * scale * scale, 0.0);",
        "GLSL unresolved variance keeps the resolved mean^2",
        ("test_modern.py",),
    ),
    M(
        "gl/shaders/tonemap.glsl",
        "x * (ACES_A * x + ACES_B)",
        "x * (ACES_A * x + 10.0 * ACES_B)",
        "GLSL filmic curve constant",
        ("test_modern.py",),
    ),
    M(
        "gl/shaders/filtering.glsl",
        "across / max(abs(vz), 1.0e-6) / FOOTPRINT_ANISO",
        "across / max(abs(vz), 1.0e-6) / (2.0 * FOOTPRINT_ANISO)",
        "GLSL footprint anisotropy cap",
        ("test_modern_twins.py", "test_modern.py"),
    ),
    M(
        "sky/atmosphere.py",
        "mie_scale_height_m: float = 1200.0",
        "mie_scale_height_m: float = 2000.0",
        "atmosphere aerosol scale height",
        ("test_atmosphere.py",),
    ),
    M(
        "sky/atmosphere.py",
        "return 3.0 / (16.0 * np.pi) * (1.0 + cos_gamma * cos_gamma)",
        "return 3.0 / (8.0 * np.pi) * (1.0 + cos_gamma * cos_gamma)",
        "Rayleigh phase function normalisation",
        ("test_atmosphere.py",),
    ),
    M(
        "sky/atmosphere.py",
        "cos_gamma) / (1.0 + g * g - 2.0 * g * cos_gamma) ** 1.5",
        "cos_gamma) / (1.0 + g * g + 2.0 * g * cos_gamma) ** 1.5",
        "Cornette-Shanks phase scatters backward",
        ("test_atmosphere.py",),
    ),
    M(
        "sky/atmosphere_tables.py",
        "KM_LM_PER_W = 683.0",
        "KM_LM_PER_W = 638.0",
        "luminous efficacy constant",
        ("test_atmosphere.py", "test_exposure.py"),
    ),
    M(
        "astro/moon.py",
        "(3.84 + 0.026 * a + 4e-9 * a**4)",
        "(3.84 + 0.026 * a)",
        "moon illuminance without the a^4 term",
        ("test_moon.py",),
    ),
    M(
        "astro/moon.py",
        "fraction = (1.0 + math.cos(i)) / 2.0",
        "fraction = (1.0 - math.cos(i)) / 2.0",
        "moon illuminated fraction inverted",
        ("test_moon.py",),
    ),
    M(
        "sky/starlight.py",
        "lux = ZERO_MAG_LX * 10.0 ** (-0.4 * mag) * survive",
        "lux = ZERO_MAG_LX * 10.0 ** (-0.4 * mag)",
        "stars not dimmed by the atmosphere",
        ("test_stars.py",),
    ),
    M(
        "exposure.py",
        "comp = c.night_ev_per_decade * (decades - deep)",
        "comp = c.night_ev_per_decade * decades",
        "night compensation counts deep night twice",
        ("test_exposure.py",),
    ),
    M(
        "exposure.py",
        "meter_k: float = 12.5",
        "meter_k: float = 14.0",
        "light meter calibration constant K",
        ("test_exposure.py",),
    ),
    M(
        "polar/sunextract.py",
        "moment = 2.0 / 3.0 * (radius * radius - t * t) ** 1.5",
        "moment = 1.0 / 3.0 * (radius * radius - t * t) ** 1.5",
        "HDRI sun: circular segment centroid moment",
        ("test_sun_extract.py",),
    ),
    M(
        "polar/sunextract.py",
        "    centre = disc_centre(centroid)\n",
        "    centre = centroid\n",
        "HDRI sun: the centroid is not lowered to the disc's centre",
        ("test_sun_extract.py",),
    ),
    M(
        "hdri/resample.py",
        "rows[below] = h - 1 - rows[below]",
        "rows[below] = h - rows[below]",
        "HDRI mirrored ground reads one row off",
        ("test_hdri_horizon.py", "test_hdri.py"),
    ),
    M(
        "animate/path.py",
        "(s3 - 2 * s2 + s) * h * m[i]",
        "(s3 - 2 * s2 + s) * m[i]",
        "Catmull-Rom: start tangent not scaled by the key interval",
        ("test_animate_path.py",),
    ),
    M(
        "animate/path.py",
        "seam = (values[1] - values[-2])",
        "seam = (values[1] - values[0])",
        "Catmull-Rom: closed loop's seam tangent one-sided",
        ("test_animate_path.py",),
    ),
    # -- issue 19: the folder rule, the cache, the reader, the life cycle ------------------
    M(
        "output.py",
        "            os.chmod(self.stage, mode)\n",
        "",
        "folder rule: a new output folder keeps mkdtemp's 0700",
        ("test_output.py",),
    ),
    M(
        "output.py",
        "        if stat.S_ISREG(st.st_mode) and rel in ours_files:",
        "        if stat.S_ISREG(st.st_mode):",
        "folder rule dropped: any file under a written name is replaced",
        (H("1_a_users_file_under_a_written_name_is_refused_before_any_work"),),
    ),
    M(
        "output.py",
        "            if not stat.S_ISDIR(st.st_mode):\n                raise FolderConflict",
        "            if False:\n                raise FolderConflict",
        "folder rule: a symlinked subfolder is written through",
        (
            H("1_a_symlinked_subfolder_is_not_written_through"),
            H("1_a_symlink_inside_the_folder_is_never_followed"),
        ),
    ),
    M(
        "output.py",
        '        gone = set(record["files"]) - set(files)',
        "        gone = set(os.listdir(self.target)) - set(files) - {MANIFEST}",
        "folder rule: files the record does not list are removed",
        (
            H("1_a_second_run_replaces_its_own_files_and_keeps_the_rest"),
            H("1_waves_keep_a_users_file_that_matches_its_names"),
        ),
    ),
    M(
        "output.py",
        "        return now is None or now == start",
        "        return True",
        "temporary-name rule: a reused pid keeps a dead run's temporary",
        (H("1_a_reused_pid_does_not_keep_a_dead_runs_temporary"),),
    ),
    M(
        "output.py",
        '    return f"{head}{_safe(stem)[:room]}."',
        '    return f"{head}{_safe(stem)}."',
        "temporary-name rule: the name may exceed the file system's length",
        (H("7_a_legal_240_byte_name_is_written"),),
    ),
    M(
        "cache.py",
        "    if array.size and (array.min() < spec.lo or array.max() > spec.hi):",
        "    if False:",
        "cache check removed: values outside the tables' range are used",
        (H("2_a_bad_cache_file_is_set_aside_with_one_line"),),
    ),
    M(
        "cache.py",
        "    if dtype.hasobject or dtype != np.dtype(spec.dtype):",
        "    if False:",
        "cache check removed: a member's dtype is not checked",
        (H("2_a_bad_cache_file_is_set_aside_with_one_line"),),
    ),
    M(
        "cache.py",
        "    if info.file_size > spec.nbytes + _OVERHEAD:",
        "    if False:",
        "cache check removed: a member's declared size is not checked (zip bomb)",
        (H("2_a_bad_cache_file_is_set_aside_with_one_line"),),
    ),
    M(
        "cache.py",
        "        os.replace(path, bad)\n",
        "        pass\n",
        "cache: a bad file is not set aside",
        (H("2_a_bad_cache_file_is_set_aside_with_one_line"),),
    ),
    M(
        "cache.py",
        "        fd, tmp = tempfile.mkstemp(\n"
        '            prefix=output.temporary_prefix(path.stem), suffix=".npz", dir=path.parent\n'
        "        )",
        '        tmp = str(path.with_name(f".{path.name}.{os.getpid()}.tmp"))\n'
        "        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)",
        "cache: a predictable temporary name (the symlink attack)",
        (H("3_a_planted_symlink_is_never_written_through"),),
    ),
    M(
        "reading.py",
        "        if not stat.S_ISREG(st.st_mode):\n            raise "
        'SeamirrorError(f"{what} {name!r} is not a regular file")\n',
        "",
        "reader: devices and FIFOs are read",
        (H("5_devices_and_fifos_are_refused_without_reading"),),
    ),
    M(
        "reading.py",
        "    if nesting_depth(text) > MAX_DEPTH:",
        "    if False:",
        "reader: nesting is not bounded before parsing",
        (H("5_hostile_path_files_are_one_line_without_warnings"),),
    ),
    M(
        "animate/path.py",
        "        or abs(value) > MAX_VALUE\n",
        "",
        "path file: keyed values of any magnitude",
        (H("5_hostile_path_files_are_one_line_without_warnings"),),
    ),
    M(
        "compare/run.py",
        '    if h.hexdigest() != entry["sha256"]:',
        "    if False:",
        "--reuse-reference: a swapped reference image is trusted",
        (H("6_a_reference_image_swapped_after_the_run_is_refused"),),
    ),
    M(
        "session.py",
        "        if self._closed:\n            raise SeamirrorError",
        "        if False:\n            raise SeamirrorError",
        "life cycle: a closed session is used",
        (H("8_a_closed_session_says_so_and_closes_twice"),),
    ),
    M(
        "gl/context.py",
        "    if _GL_PID is not None and _GL_PID != os.getpid():",
        "    if False:",
        "life cycle: a forked child renders with its parent's GL (hangs)",
        (H("8_a_forked_child_is_refused_not_hung"),),
    ),
    M(
        "animate/sinks.py",
        '            "-fflags",\n            "+bitexact",\n',
        "",
        "webm: random container UIDs",
        (H("9_webm_is_the_same_bytes_twice"),),
    ),
    M(
        "cli/__init__.py",
        "        _interrupted(args.command)\n        return INTERRUPTED",
        "        raise",
        "Ctrl-C: a traceback again",
        (H("4_ctrl_c_in_waves_is_exit_130_and_one_line"),),
    ),
    M(
        "hdri/panorama.py",
        "    if rgb.max() > MAX_RADIANCE:",
        "    if False:",
        "panorama: values near float32's maximum accepted",
        (H("10_a_panorama_of_3e38_is_one_line"),),
    ),
    # -- whitecaps (issue 15) ---------------------------------------------------------------
    M(
        "shading/foam.py",
        "    want = params.koepke / params.albedo",
        "    want = 0.31 / params.albedo",
        "foam: fading calibrated to 0.31 instead of Koepke's 0.22",
        ("test_foam.py",),
    ),
    M(
        "shading/foam.py",
        "        self.decay = self.calibration.decay",
        "        self.decay = decay_weights(params)",
        "foam: the fixed 1.6 s fading instead of the calibrated one (Koepke off at high wind)",
        ("test_foam.py",),
    ),
    M(
        "gl/shaders/modern_shade.glsl",
        "    s.mean += m.xy;",
        "    s.mean -= m.xy;",
        "grid cascades: the coarse slope read from the grid with its sign flipped",
        ("test_sea_weather.py",),
    ),
    M(
        "bench/frames.py",
        "        return round(timed[on].cpu_min_ms / max(timed[off].cpu_min_ms, 1e-9), 4)",
        "        return round(timed[on].cpu_ms / max(timed[off].cpu_min_ms, 1e-9), 4)",
        "bench: the fastest frames' ratio from a median",
        ("test_bench_variants.py",),
    ),
    M(
        "cli/cmd_bench.py",
        '    if ns.only == "weather":',
        "    if False:",
        "bench: --only weather ignored (the whole bench runs)",
        ("test_sea_weather.py",),
    ),
    M(
        "gl/shaders/grid_stats.frag",
        "    vec4 var = u_foam_floor2;",
        "    vec4 var = 4.0 * u_foam_floor2;",
        "foam: grid points' spread floor 4x (edges blurred)",
        ("test_foam.py",),
    ),
    M(
        "query.py",
        '            names = ("h", "hx", "hy")',
        '            names = ("hx", "h", "hy")',
        "clearance: the query synthesises tiles of its own instead of the frame's",
        ("test_ride.py",),
    ),
    M(
        "gl/modern.py",
        "        if geometry is None or geometry.size != shape or len(self.moments) != per_pixel:",
        "        if True:",
        "modern: band textures re-made every frame",
        ("test_modern.py",),
    ),
    M(
        "gl/shaders/foam.glsl",
        "    return z >= 0.0 ? h : 1.0 - h;",
        "    return z >= 0.0 ? 1.0 - h : h;",
        "foam: erf sign (P(J > eps) instead of P(J < eps)) in the shader",
        ("test_foam.py",),
    ),
    M(
        "shading/foam.py",
        "    return np.where(z >= 0.0, half, 1.0 - half)",
        "    return np.where(z >= 0.0, 1.0 - half, half)",
        "foam: erf sign in the twin (and the calibration)",
        ("test_foam.py",),
    ),
    M(
        "shading/foam.py",
        "return 3.84e-6 * np.asarray(u10, np.float64) ** 3.41",
        "return 3.84e-5 * np.asarray(u10, np.float64) ** 3.41",
        "foam: Monahan law constant (the eps law's target) 10x",
        ("test_foam.py",),
    ),
    M(
        "shading/foam.py",
        "CALLAGHAN_WEIGHT = 2.0 / 3.0",
        "CALLAGHAN_WEIGHT = 0.0",
        "foam: eps law aimed at Monahan alone (the band's edge)",
        ("test_foam.py",),
    ),
    M(
        "shading/foam.py",
        "return np.exp(-np.arange(CHANNELS) * params.step_s / tau)",
        "return np.exp(np.arange(CHANNELS) * params.step_s / tau)",
        "foam: decay sign (older foam brighter)",
        ("test_foam.py",),
    ),
    M(
        "shading/foam.py",
        "big_w = np.asarray(omega, np.float64) - (kx * drift[0] + ky * drift[1])",
        "big_w = np.asarray(omega, np.float64) + (kx * drift[0] + ky * drift[1])",
        "foam: advection upwind instead of downwind",
        ("test_foam.py",),
    ),
    M(
        "gl/shaders/foam.glsl",
        "    return (1.0 - wr.x) * sea + wr.y * u_foam_light;",
        "    return (1.0 - 0.5 * wr.x) * sea + wr.y * u_foam_light;",
        "foam: coverage mixing weight halved (foam no longer hides the glitter)",
        ("test_foam.py",),
    ),
    M(
        "shading/foam.py",
        "    sinc = np.sinc(x / math.pi)  # sin(x) / x",
        "    sinc = np.sinc(x)  # sin(x) / x",
        "foam: channel average's sinc argument",
        ("test_foam.py",),
    ),
    # -- issue 15: depth, swell, Beaufort, the surface as data, the eye and the sea ---------
    M(
        "waves/spectrum.py",
        "return np.sqrt(self.g * k * np.tanh(k * self.depth_m) * (1.0 + (k / self.params.k_m)",
        "return np.sqrt(self.g * k * (1.0 + (k / self.params.k_m)",
        "finite depth: tanh(k h) dropped from the dispersion",
        ("test_sea_weather.py",),
    ),
    M(
        "waves/depth.py",
        "np.where(wh <= 1.0, 0.5 * wh**2, np.where(wh < 2.0, 1.0 - 0.5 * (2.0 - wh) ** 2, 1.0))",
        "np.where(wh <= 1.0, 1.0 - 0.5 * (2.0 - wh) ** 2, np.where(wh < 2.0, 0.5 * wh**2, 1.0))",
        "TMA: Kitaigorodskii factor's branches swapped",
        ("test_sea_weather.py",),
    ),
    M(
        "waves/swell.py",
        "az = math.radians(from_deg + 180.0)",
        "az = math.radians(from_deg)",
        "swell: travels toward where it comes from",
        ("test_sea_weather.py",),
    ),
    M(
        "waves/swell.py",
        "self.scale = (swell.hs_m / 4.0) ** 2 / m0",
        "self.scale = (swell.hs_m / 2.0) ** 2 / m0",
        "swell: H_s = 2 sqrt(m0)",
        ("test_sea_weather.py",),
    ),
    M(
        "waves/ocean.py",
        "k_p = spectrum.k_peak_min if spectrum is not None",
        "k_p = spectrum.k_p if spectrum is not None",
        "layout: the cascades sized for the wind sea alone, not its swell",
        ("test_sea_weather.py",),
    ),
    M(
        "waves/beaufort.py",
        "return round(0.5 * (lo + hi), 3)",
        "return round(hi, 3)",
        "Beaufort: the top of the force's wind range",
        ("test_sea_weather.py",),
    ),
    M(
        "reference/surface.py",
        "x0 = xy - self.choppiness * d",
        "x0 = xy + self.choppiness * d",
        "choppy inversion: fixed-point step of the wrong sign",
        ("test_query.py",),
    ),
    M(
        "query.py",
        "x0 = xy - disp[:, :2]",
        "x0 = xy + disp[:, :2]",
        "query geometry: inversion step of the wrong sign",
        ("test_query.py",),
    ),
    M(
        "query.py",
        "p = xy - 0.5 * b.tile_m / b.size",
        "p = xy",
        "query mesh: GL texel centres forgotten",
        ("test_query.py",),
    ),
    M(
        "ride.py",
        "lift = max(0.0, surface + camera.clearance_m - float(eye[2]))",
        "lift = max(0.0, surface - float(eye[2]))",
        "clearance: no margin above the surface",
        ("test_ride.py",),
    ),
    M(
        "ride.py",
        "new_eye = base + camera.mast_m * n",
        "new_eye = base + np.array([0.0, 0.0, camera.mast_m])",
        "buoy: the mast does not tilt with the hull",
        ("test_ride.py",),
    ),
    # -- the pipeline registry (issue 14): capabilities read from declarations -----------
    M(
        "pipelines/registry.py",
        "return tuple(c.name for c in pipelines() if c.realtime)",
        "return tuple(c.name for c in pipelines())",
        "registry: the realtime filter dropped (bench and the P key take the reference)",
        ("test_plugins.py", "test_baselines.py"),
    ),
    M(
        "pipelines/registry.py",
        "return tuple(c.name for c in pipelines() if not c.ground_truth)",
        "return tuple(c.name for c in pipelines())",
        "registry: compare measures the ground truth against itself",
        ("test_plugins.py",),
    ),
    M(
        "pipelines/registry.py",
        "        for ep in sorted(entry_points(group=ENTRY_POINT_GROUP), key=lambda e: e.name):",
        "        for ep in sorted([], key=lambda e: e.name):",
        "registry: entry points never loaded",
        ("test_plugins.py",),
    ),
    M(
        "pipelines/registry.py",
        "    except Exception as exc:  # noqa: BLE001",
        "    except ImportError as exc:  # noqa: BLE001",
        "registry: a plug-in whose import raises takes the command down",
        ("test_plugins.py",),
    ),
    M(
        "pipelines/registry.py",
        'first = str(exc).splitlines()[0] if str(exc) else ""',
        "first = str(exc)",
        "registry: a plug-in's error is not cut to one line",
        ("test_plugins.py",),
    ),
    M(
        "cli/__init__.py",
        "        warnings.showwarning = _warning_line\n",
        "",
        "CLI: a plug-in warning printed as Python's two lines",
        ("test_plugins.py",),
    ),
    M(
        "pipelines/registry.py",
        "    if view is not None and view not in debug_views():",
        "    if False:",
        "registry: scene debug views unchecked",
        ("test_plugins.py",),
    ),
    M(
        "pipelines/base.py",
        "    if cls.hdr and cls.draw_linear is Pipeline.draw_linear:",
        "    if False:",
        "base: an hdr pipeline without draw_linear is accepted",
        ("test_plugins.py",),
    ),
    M(
        "inputs.py",
        "    own = tuple(getattr(r, o.field) for o in registry.get(r.pipeline).options)",
        "    own = ()",
        "a pipeline's declared options ignored by its rebuild key",
        ("test_plugins.py",),
    ),
    M(
        "inputs.py",
        "    prepared = registry.get(scene.render.pipeline).prepare(base)",
        "    prepared = None",
        "prepare_pipeline drops the prepared part",
        ("test_plugins.py",),
    ),
    M(
        "session.py",
        "        kind = surface or self.pipeline.surface",
        '        kind = surface or "reference"',
        "session: the pipeline's declared surface ignored (rides the wrong sea)",
        ("test_plugins.py",),
    ),
    M(
        "cli/cmd_render.py",
        "    if exr and not registry.get(scene.render.pipeline).hdr:",
        "    if False:",
        "render: an 8-bit pipeline's .exr not refused up front",
        ("test_plugins.py", "test_cli.py"),
    ),
    M(
        "viewer/app.py",
        "        if not pipeline.blits:\n            return None\n",
        "",
        "viewer: blits ignored (a pipeline without a framebuffer is blitted)",
        ("test_view.py", "test_plugins.py"),
    ),
    # -- one source for the constants GLSL shares with Python (issue 14) --------------------
    M(
        "gl/shared.py",
        '"MIN_GAIN": MIN_GAIN,',
        '"MIN_GAIN": 0.03,',
        "shared constants: MIN_GAIN injected with a value other than Python's",
        ("test_shared_constants.py",),
    ),
    M(
        "gl/shaders.py",
        "return VERSION + define_lines(SHARED) + define_lines(defines) + text",
        "return VERSION + define_lines(defines) + text",
        "shared constants: the loader does not inject them",
        ("test_shared_constants.py",),
    ),
    M(
        "gl/shaders/glint.glsl",
        "#define PI 3.141592653589793",
        "#define PI 3.14159",
        "shared constants: a shader's default drifts from Python",
        ("test_shared_constants.py",),
    ),
    M(
        "gl/shaders/tonemap.glsl",
        "SRGB_SLOPE * a",
        "12.92 * a",
        "shared constants: a shader spells one as a literal",
        ("test_shared_constants.py",),
    ),
    # -- datasets (issue 18): determinism, label conventions, shard bytes, resume ------------
    M(
        "dataset/draw.py",
        "np.random.SeedSequence(seed, spawn_key=(index, tag))",
        "np.random.SeedSequence(seed + __import__('os').getpid() % 7, spawn_key=(index, tag))",
        "dataset: a sample's seed depends on the worker process",
        ("test_dataset_engines.py",),
    ),
    M(
        "dataset/labels.py",
        "m[0, :3], m[1, :3], m[2, :3] = r, -u, f",
        "m[0, :3], m[1, :3], m[2, :3] = r, u, f",
        "dataset: world_to_camera y axis up, not down",
        ("test_dataset.py",),
    ),
    M(
        "dataset/labels.py",
        "[f, 0.0, 0.5 * cam.width - 0.5],",
        "[f, 0.0, 0.5 * cam.width],",
        "dataset: intrinsics principal point half a pixel off",
        ("test_dataset.py",),
    ),
    M(
        "dataset/labels.py",
        "return None if b[2] == 0.0 else float(-a[2] / b[2])",
        "return None if b[2] == 0.0 else float(a[2] / b[2])",
        "dataset: horizon row mirrored about the centre",
        ("test_dataset.py",),
    ),
    M(
        "dataset/shards.py",
        "TAR_MTIME = 0 ",
        "TAR_MTIME = int(__import__('time').time()) ",
        "dataset: tar mtime not fixed",
        ("test_dataset.py",),
    ),
    M(
        "dataset/shards.py",
        'return sorted(f"{key}.{ext}" for key, files in samples.items()',
        'return list(f"{key}.{ext}" for key, files in samples.items()',
        "dataset: tar members in arrival order, not sorted",
        ("test_dataset.py",),
    ),
    M(
        "dataset/run.py",
        'if complete and entry is not None and entry.get("sha256") != digest:',
        "if False:",
        "dataset: resume trusts a complete shard without its SHA-256",
        ("test_dataset.py",),
    ),
    M(
        "dataset/sample.py",
        "* session.inputs.exposure >= threshold",
        "* session.inputs.exposure <= threshold",
        "dataset: glint mask inverted",
        ("test_dataset.py",),
    ),
    M(
        "dataset/draw.py",
        "u = a + (b - a) * rng.random()",
        "u = rng.random()",
        "dataset: truncated normal not truncated",
        ("test_dataset.py",),
    ),
    # -- issue 17: the spreading, the glitter estimator, sparkles -----------------------------
    M(
        "waves/spectrum.py",
        "return np.maximum(self.mitsuyasu_s(k, w), s_elf)",
        "return self.mitsuyasu_s(k, w)",
        "spreading: Elfouhaily's short-wave spreading dropped (Mitsuyasu alone)",
        ("test_waves_spectrum.py",),
    ),
    M(
        "compare/glitter.py",
        "            cov = cov + (cov_obs - m_cov)\n",
        "            cov = cov + 0.0 * (cov_obs - m_cov)\n",
        "glitter estimator: the clipped-Gaussian fit never moves",
        ("test_compare.py",),
    ),
    M(
        "shading/sparkle.py",
        "        cdf = cdf + term\n",
        "        cdf = cdf + 0.9 * term\n",
        "sparkle: the Poisson inverse CDF's terms",
        ("test_sparkle.py",),
    ),
    M(
        "gl/shaders/sparkle.glsl",
        "    float k = poisson_count(cell_uniform(c, int(log2(size) + 0.5)), lam) / lam;",
        "    float k = poisson_count(cell_uniform(c, int(log2(size) + 0.5)), lam) / (1.5 * lam);",
        "sparkle: modern's count no longer averages to the lobe",
        ("test_sparkle.py",),
    ),
    M(
        "gl/shaders/sparkle.glsl",
        "    float u1 = max(cell_uniform(c, 100), 1.0e-7);",
        "    float u1 = max(cell_uniform(c, 100), 0.6);",
        "sparkle: the reference's facet slopes too narrow",
        ("test_sparkle.py",),
    ),
    M(
        "gl/shaders/sparkle.glsl",
        "    return ivec2(inner) + ((u_facet_tile + ivec2(tile)) & 0xFFFF) * int(per + 0.5);",
        "    return ivec2(inner);",
        "sparkle: the count's cells repeat with the lattice's period",
        ("test_sparkle.py::test_count_cell_and_facets_overlapped_glsl_twins",),
    ),
    M(
        "shading/sparkle.py",
        "    return inner.astype(np.int64) + wrapped * int(round(per))",
        "    return inner.astype(np.int64)",
        "sparkle: the twin's count cells repeat with the lattice's period",
        (
            "test_sparkle.py::"
            "test_count_cells_are_fixed_on_the_sea_and_do_not_repeat_with_the_lattice",
        ),
    ),
    M(
        "gl/shaders/sparkle.glsl",
        "    return n + (a + n / a) * (abs(dir.x) + abs(dir.y)) + 1.0;",
        "    return max(n, 1.0);",
        "sparkle: the count over the footprint's facets alone, not those its edges cut",
        ("test_sparkle.py::test_count_cell_and_facets_overlapped_glsl_twins",),
    ),
    M(
        "shading/sparkle.py",
        "    return n + (a + n / a) * (np.abs(d[..., 0]) + np.abs(d[..., 1])) + 1.0",
        "    return n + (a + n / a) * 2.0 + 1.0",
        "sparkle: facets overlapped without the footprint's angle to the lattice",
        ("test_sparkle.py::test_facets_overlapped_is_the_mean_count_of_cells_a_footprint_cuts",),
    ),
    M(
        "gl/shaders/reference.frag",
        "        nf = visible_normal(normal_at(p.xy + to_centre, x0 + to_centre), -d);",
        "        nf = n;",
        "sparkle: the reference's facets curved (the resolved normal of each hit point)",
        ("test_sparkle.py::test_reference_facets_are_flat",),
    ),
    M(
        "shading/circumsolar.py",
        "    out[r0:r1, c0:c1] = (box - excess).astype(np.float32)",
        "    out[r0:r1, c0:c1] = box.astype(np.float32)",
        "circumsolar: the map keeps the aureole the rings reflect (counted twice)",
        ("test_circumsolar.py::test_rings_hold_the_light_they_take_from_the_map",),
    ),
    M(
        "shading/circumsolar.py",
        "        a, b, c = jj[..., 0] * s2 + var[..., 0], jj[..., 1] * s2, "
        "jj[..., 2] * s2 + var[..., 1]",
        "        a, b, c = var[..., 0], 0.0 * s2, var[..., 1]",
        "circumsolar: the twin's rings without their own spread",
        ("test_circumsolar.py::test_ring_glint_is_the_sky_convolved_with_the_facet_lobe",),
    ),
    M(
        "shading/circumsolar.py",
        "        slope = mean + var * cd  # where the ring's and the facets' Gaussians overlap",
        "        slope = mean + d  # where the ring's and the facets' Gaussians overlap",
        "far band: the ring glint's facet weight at the sun-mirroring slope (grazing blow-up)",
        ("test_circumsolar.py",),
    ),
    M(
        "gl/shaders/glint.glsl",
        "* ring_facet_weight(mean + var * cd, wind, E, ior));",
        "* ring_facet_weight(mean + d, wind, E, ior));",
        "far band: the GLSL ring glint's facet weight at the sun-mirroring slope",
        ("test_circumsolar.py",),
    ),
    M(
        "gl/shaders/glint.glsl",
        "        vec3 c = jj * u_ring_variance[i] + vec3(var.x, 0.0, var.y);",
        "        vec3 c = jj * 0.0 + vec3(var.x, 0.0, var.y);",
        "circumsolar: the shader's rings without their own spread",
        ("test_circumsolar.py::test_circumsolar_glint_glsl_twin",),
    ),
    M(
        "gl/modern.py",
        "        if (stars is not None and len(stars)) or "
        "(sky_env is not None and sky_env is not env):",
        "        if stars is not None and len(stars):",
        "circumsolar: the sky seen directly loses the aureole the sea's map gave the rings",
        ("test_circumsolar.py::test_the_sky_seen_directly_keeps_the_aureole",),
    ),
    M(
        "dataset/draw.py",
        "random() < entry.probability",
        "random() > entry.probability",
        "dataset: a swell present with the complement of its probability",
        ("test_dataset_draws.py",),
    ),
    M(
        "dataset/draw.py",
        "math.ceil(lo / step - 1e-9)",
        "math.floor(lo / step - 1e-9)",
        "dataset: a stepped draw snaps below its range",
        ("test_dataset_draws.py",),
    ),
    M(
        "dataset/config.py",
        '        _check_swell_fits(dict(specs).get("tp_s"), table)',
        "        pass",
        "dataset: a swell too long for the cascades accepted by the config",
        ("test_dataset_draws.py",),
    ),
    M(
        "dataset/engine_ray.py",
        "                        ticked += self._log_done(ray.get(take), tick)\n",
        "                        pass\n",
        "dataset: ray ticks only at the end",
        ("test_dataset_engines.py",),
    ),
    M(
        "dataset/engine_ray.py",
        "WORKER_NICENESS = 0",
        "WORKER_NICENESS = 15",
        "dataset: ray renders at nice 15",
        ("test_dataset_engines.py",),
    ),
    M(
        "waves/synth.py",
        "np.abs(ux[:, None] + offsets)",
        "np.abs(ux[:, None] - offsets)",
        "waves: the lattice's |k| table built from mirrored offsets",
        ("test_waves_synth_lattice.py",),
    ),
    # -- issue 16: the air and the round Earth ----------------------------------------------
    M(
        "sea/earth.py",
        "return 0.5 / EARTH_RADIUS_M if earth",
        "return 1.0 / EARTH_RADIUS_M if earth",
        "round Earth: curvature twice too strong",
        ("test_air.py",),
    ),
    M(
        "gl/shaders/earth.glsl",
        "return vec3(ray.xy, ray.z + 2.0 * sea_drop(ray.xy));",
        "return vec3(ray.xy, ray.z + sea_drop(ray.xy));",
        "round Earth: the local frame tilted half as much (GLSL)",
        ("test_air.py",),
    ),
    M(
        "gl/shaders/reference.frag",
        "    if (c >= VISIBLE_COS) return n;",
        "    return n;",
        "farband: the reference shades a normal facing away from the eye as an F = 1 mirror",
        ("test_reference.py::test_a_shading_normal_facing_away_shows_only_its_visible_facets",),
    ),
    M(
        "gl/shaders/reference.frag",
        "    return normalize(g * sqrt(1.0 - VISIBLE_COS * VISIBLE_COS) + VISIBLE_COS * e);",
        "    return normalize(g * sqrt(1.0 - 0.09) + 0.3 * e);",
        "farband: a normal facing away is bent to 73 deg from the eye, not to grazing",
        ("test_reference.py::test_a_shading_normal_facing_away_shows_only_its_visible_facets",),
    ),
    M(
        "gl/shaders/reference.frag",
        "    d = normalize(local_ray(p - u_eye));  // shaded in the sea point's own frame",
        "",
        "round Earth: the reference shades in the eye's frame",
        ("test_air.py",),
    ),
    M(
        "gl/shaders/reference.frag",
        "        if (d.z < 0.0) d = normalize(vec3(d.xy, 0.0));\n",
        "",
        "round Earth: the reference's sky below the horizontal is the reflection band",
        ("test_air.py",),
    ),
    M(
        "gl/shaders/aerial.glsl",
        ".rgb + texture(u_air_tables, vec3(uv, 1.0)).rgb;",
        ".rgb;",
        "aerial perspective: in-scatter dropped (GLSL)",
        ("test_air.py",),
    ),
    M(
        "gl/shaders/reference.frag",
        "o_rad = vec4(aerial(total, p.xy - u_eye.xy), 1.0);",
        "o_rad = vec4(total, 1.0);",
        "aerial perspective: the reference sees no air",
        ("test_air.py",),
    ),
    M(
        "sky/aerial.py",
        "gain = np.where(dtau > 1e-6, -np.expm1(-dtau) / np.maximum(dtau, 1e-6), 1.0 - 0.5 * dtau)",
        "gain = np.exp(-0.5 * dtau)",
        "aerial perspective: midpoint rule instead of exact segments",
        ("test_air.py",),
    ),
    M(
        "sky/aerial.py",
        "mie_sca = np.exp(-hh / p.mie_scale_height_m)[..., None] * atm.mie_sca",
        "mie_sca = np.exp(-hh / p.rayleigh_scale_height_m)[..., None] * atm.mie_sca",
        "aerial perspective: aerosol in-scatter with the air's scale height",
        ("test_air.py", "test_air_aerosol.py"),
    ),
    M(
        "sky/aerial.py",
        "(np.exp(-h / p.mie_scale_height_m) * ds).sum(axis=-1),",
        "(np.exp(-h / p.mie_scale_height_m) * ds).mean(axis=-1),",
        "aerial perspective: transmittance's aerosol column wrong",
        ("test_air.py",),
    ),
    M(
        "dataset/labels.py",
        "return earth.horizon_dip(scene.camera.eye[2], earth.scene_curvature(scene))",
        "return 0.0",
        "dataset: horizon label on a flat sea",
        ("test_air.py",),
    ),
    M(
        "pipelines/air.py",
        'and not sky.env_path and sky.model == "atmosphere"',
        "and not sky.env_path",
        "aerial perspective drawn for a Preetham sky",
        ("test_air.py",),
    ),
    # -- issue 16, the sun at the horizon, the aureole, the stars (helper sun) --------------
    M(
        "sky/atmosphere.py",
        "w = np.sqrt(1.0 - y * y) * (el > 0.0)",
        "w = np.sqrt(1.0 - y * y) * (el > -1.0)",
        "sunset: the disc below the sea horizon not cut",
        ("test_sun_horizon.py",),
    ),
    M(
        "sky/atmosphere.py",
        "el = elevation_deg + math.degrees(SUN_RADIUS) * y",
        "el = elevation_deg - math.degrees(SUN_RADIUS) * y",
        "sunset: the disc's strips upside down",
        ("test_sun_horizon.py",),
    ),
    M(
        "sky/atmosphere.py",
        "angstrom_alpha: float = 0.5",
        "angstrom_alpha: float = 1.3",
        "sunset: continental aerosol (the sun sets into the haze)",
        ("test_sun_horizon.py", "test_atmosphere.py"),
    ),
    M(
        "sky/atmosphere_map.py",
        "        add_aureole(rad, k, computed, dirs, atm, sun, sun_el, source=seen.aureole)\n",
        "        pass\n",
        "sunset: the aureole's excess never added to the texels",
        ("test_sun_horizon.py",),
    ),
    M(
        "sky/atmosphere.py",
        "peak = henyey_greenstein(np.minimum(c, math.cos(cone)), p.mie_peak_g)",
        "peak = henyey_greenstein(c, p.mie_peak_g)",
        "sunset: the forward lobe in the table as well as in the texels",
        ("test_sun_horizon.py",),
    ),
    M(
        "gl/shaders/disc.glsl",
        "float f = clamp((y + 1.0) * (0.5 * float(DISC_STRIPS)) - 0.5",
        "float f = clamp((1.0 - y) * (0.5 * float(DISC_STRIPS)) - 0.5",
        "sunset: the GLSL strips read upside down",
        ("test_sun_horizon.py", "test_modern_disc.py"),
    ),
    M(
        "gl/shaders/sky_radiance.glsl",
        "max(rgb * u_disc_behind, disc_strip(d, u_sun, u_disc_display))",
        "max(rgb, disc_strip(d, u_sun, u_disc_display))",
        "sunset: the held disc lost in the aureole's clipped core",
        ("test_sun_horizon.py", "test_modern_disc.py"),
    ),
    M(
        "gl/shaders/modern_star.frag",
        "v_energy / (u_pitch2 * c * c * c)",
        "v_energy / (u_pitch2 * c * c)",
        "sunset: a star's pixel solid angle without one cosine",
        ("test_sun_horizon.py",),
    ),
    M(
        "shading/points.py",
        "row = np.floor((1.0 - y) * 0.5 * h)",
        "row = np.round((1.0 - y) * 0.5 * h)",
        "sunset: stars in the nearest pixel row, not the one they fall in",
        ("test_sun_horizon.py",),
    ),
    M(
        "reference/tracer.py",
        "radiance[rows, cols] += (energy / omega[:, None]).astype(radiance.dtype)",
        "radiance[rows, cols] += (energy / omega[:, None] / 2).astype(radiance.dtype)",
        "sunset: the reference's stars with half their energy",
        ("test_sun_horizon.py",),
    ),
    # -- issue 16: the water body and the facet-averaged Fresnel ------------------------------
    M(
        "water/optics.py",
        "a_cdm = c.cdm_fraction * a_ph440",
        "a_cdm = 0.0 * a_ph440",
        "water: no dissolved and detrital absorption",
        ("test_water.py",),
    ),
    M(
        "water/optics.py",
        "return CASE1.g1 * u + CASE1.g2 * u * u",
        "return CASE1.g1 * u",
        "water: Lee's quadratic term dropped",
        ("test_water.py",),
    ),
    M(
        "water/optics.py",
        "0.416 * chl**0.766",
        "0.416 * chl**0.666",
        "water: particle backscatter exponent",
        ("test_water.py",),
    ),
    M(
        "water/lighting.py",
        "w = (texel_solid_angle(n, k) * c * (1.0 - fresnel(c))).astype(np.float32)",
        "w = (texel_solid_angle(n, k) * c).astype(np.float32)",
        "water: sky light not transmitted through the surface",
        ("test_water.py",),
    ),
    M(
        "water/lighting.py",
        "solid_angle * mu * (1.0 - float(fresnel(mu)))",
        "solid_angle * (1.0 - float(fresnel(mu)))",
        "water: sun irradiance without its cosine",
        ("test_water.py",),
    ),
    M(
        "water/lighting.py",
        "b @ np.linalg.solve(bins.SPECTRUM_TO_SRGB.T @ b, np.asarray(rgb, np.float64))",
        "b @ np.linalg.solve(bins.SPECTRUM_TO_SRGB.T @ b, np.asarray(rgb, np.float64)[::-1])",
        "water: light spectrum from the wrong RGB",
        ("test_water.py",),
    ),
    M(
        "shading/facets.py",
        "vis = np.maximum(m + a, 0.0) * gauss",
        "vis = gauss",
        "water: facets not weighted by their visible area",
        ("test_facets.py",),
    ),
    M(
        "gl/shaders/facets.glsl",
        "return texture(u_facets, (x * (n - 1.0) + 0.5) / n).rg;",
        "return texture(u_facets, x).rg;",
        "water: facet table read off its texel centres",
        ("test_facets.py",),
    ),
    M(
        "gl/shaders/modern_shade.glsl",
        "    F *= facet.x;\n",
        "    F *= 1.0;\n",
        "water: modern's Fresnel at the mean normal despite FACETS",
        ("test_facets.py",),
    ),
    M(
        "gl/shaders/reference.frag",
        "return max(dot(e, mt), 0.0) / (cv * (1.0 + smith_lambda(cv, s2)));",
        "return max(dot(e, mt), 0.0) / cv;",
        "water: reference facet weights without Smith's normalisation",
        ("test_facets.py",),
    ),
    # -- the sun's disc stands out of a hue-held aureole (sky helper) ------------------------
    M(
        "gl/shaders/sky_radiance.glsl",
        "    rgb = hue_hold(rgb, u_sky_hold);\n",
        "",
        "sun display: the sky's hue-held roll-off never applied (the aureole clips white)",
        ("test_sun_display.py",),
    ),
    M(
        "shading/disc.py",
        "sky_ceiling: float = 0.5 * shoulder",
        "sky_ceiling: float = 1.0 * shoulder",
        "sun display: the sky's ceiling at the disc's shoulder (the disc no brighter)",
        ("test_sun_display.py",),
    ),
    M(
        "tonemap.py",
        "h = knee + span * v / (1.0 + v)",
        "h = knee + span * v / (2.0 + v)",
        "sun display: the roll-off's slope at the knee wrong (a kink in the sky)",
        ("test_sun_display.py",),
    ),
    M(
        "gl/shaders/tonemap.glsl",
        "return x * ((hold.x + span * v / (1.0 + v)) / m);",
        "return x * ((hold.x + span * v / (1.0 + v)) / max(x.r, x.g));",
        "sun display: the GLSL roll-off scales by a channel that is not the brightest",
        ("test_sun_display.py",),
    ),
    # -- the aerial tables of an eye that changes height (sky helper) ------------------------
    M(
        "pipelines/air.py",
        "t = t + w * (high.transmittance - t)",
        "t = t + 0.5 * (high.transmittance - t)",
        "air cache: the blend's weight not the eye's height's",
        ("test_air_cache.py",),
    ),
    M(
        "pipelines/air.py",
        "if self._table is not None and self._table[0] == h:",
        "if self._table is not None and abs(self._table[0] - h) < 0.5:",
        "air cache: a near height reuses the last table (a frame depends on its history)",
        ("test_air_cache.py",),
    ),
    M(
        "pipelines/air.py",
        "            table_reach(h, self.curv),\n",
        "            low.q_max,\n",
        "air cache: the blend keeps the grid table's reach, not the eye's",
        ("test_air_cache.py",),
    ),
    M(
        "pipelines/air.py",
        "    i = math.floor(x)\n",
        "    i = round(x)\n",
        "air cache: the bracket's lower height above the eye",
        ("test_air_cache.py",),
    ),
    # -- the sky seen from the eye's height (sky helper) ---------------------------------------
    M(
        "sky/atmosphere.py",
        "    other.r_obs = other.p.earth_radius_m + h\n",
        "    other.r_obs = atm.r_obs\n",
        "sky from altitude: the observer never leaves 10 m",
        ("test_sky_altitude.py",),
    ),
    M(
        "sky/environment.py",
        "    blend = (sky_grid_height(i + 1), w) if w > 0.0 else None\n",
        "    blend = None\n",
        "sky from altitude: the grid map below the eye, not the blend",
        ("test_sky_altitude.py",),
    ),
    M(
        "pipelines/modern.py",
        "            self.renderer.set_sky(eye_sky(scene.sun, scene.sky, camera.eye[2]))",
        "            self.renderer.set_sky(None)",
        "sky from altitude: modern's sky pass keeps the sea-level map",
        ("test_sky_altitude.py",),
    ),
    M(
        "pipelines/reference.py",
        "            self.tracer.set_sky(eye_sky(scene.sun, scene.sky, camera.eye[2]))",
        "            self.tracer.set_sky(None)",
        "sky from altitude: the reference's sky rays keep the sea-level map",
        ("test_sky_altitude.py",),
    ),
    M(
        "pipelines/reference.py",
        "            rgb = to_uint8(tone_map(self._display(lin, camera), self.inputs.exposure))",
        "            rgb = to_uint8(tone_map(lin, self.inputs.exposure))",
        "sun display: the reference's image neither holds its sky nor its disc",
        ("test_sun_display.py",),
    ),
    # -- issue 16 (optics): the reflected sky's level, backlit crests ------------------------
    M(
        "shading/filtering.py",
        "    sky_spread: float = 4.0",
        "    sky_spread: float = 12.0",
        "optics: sky level sized by the box alone (the bilinear tent forgotten)",
        ("test_modern_twins.py",),
    ),
    M(
        "gl/shaders/crest.glsl",
        "float mu_in = dot(L, far);",
        "float mu_in = dot(L, n);",
        "optics: crest lit through the near face, not the far one",
        ("test_crest.py",),
    ),
    M(
        "gl/shaders/crest.glsl",
        "return u_crest_b * w * exp(-u_crest_c * chord);",
        "return u_crest_b * w * exp(-0.5 * u_crest_c * chord);",
        "optics: crest attenuation halved in GLSL",
        ("test_crest.py",),
    ),
    M(
        "water/crest.py",
        "    return np.where(eta > 0.0, 2.0 * np.arccos",
        "    return np.where(eta > 0.0, 1.0 * np.arccos",
        "optics: crest chord halved",
        ("test_crest.py",),
    ),
    M(
        "water/crest.py",
        "    c_rgb = -np.log(rgb_l / rgb0) / CREST.fit_m",
        "    c_rgb = -np.log(rgb_l / rgb0) / (2.0 * CREST.fit_m)",
        "optics: crest channel attenuation from the wrong path",
        ("test_crest.py",),
    ),
    M(
        "gl/shaders/modern_shade.glsl",
        "vec3 water = u_water + crest_glow(",
        "vec3 water = u_water + 0.0 * crest_glow(",
        "optics: modern drops the crest glow",
        ("test_crest.py",),
    ),
    M(
        "gl/shaders/reference.frag",
        "vec3 water = u_water + crest_glow(",
        "vec3 water = u_water - crest_glow(",
        "optics: reference subtracts the crest glow",
        ("test_crest.py",),
    ),
    M(
        "pipelines/classic.py",
        "np.clip(tone_map(w, inputs.exposure), 0.0, 1.0)",
        "np.clip(tone_map(w), 0.0, 1.0)",
        "optics: classic's water colour without the exposure",
        ("test_classic_water.py",),
    ),
    # -- the foam's streaks (issue 15: crisp near-field foam) ------------------------------
    M(
        "shading/foam_detail.py",
        "    low = np.sqrt(2.0 * d * w) - 0.5 * d\n",
        "    low = np.sqrt(2.0 * d * w) - 0.25 * d\n",
        "foam streaks: the level's low branch off (E[h] != W near W = 0)",
        ("test_foam_detail.py",),
    ),
    M(
        "gl/shaders/foam_detail.glsl",
        "    float s = w.x < 0.5 ? sm : 1.0 - sm;\n",
        "    float s = w.x < 0.5 ? sm : sm;\n",
        "foam streaks: GLSL level not mirrored for W > 1/2",
        ("test_foam_detail.py",),
    ),
    M(
        "gl/shaders/foam_detail.glsl",
        "    float cov = mix(h, w.x, clamp(2.0 * q - 1.0, 0.0, 1.0));\n",
        "    float cov = h;\n",
        "foam streaks: no hand-over to W as the footprint grows",
        ("test_foam_detail.py",),
    ),
    M(
        "gl/shaders/foam_detail.glsl",
        "    return k * (255.0 / 256.0) + 0.5 / 256.0;\n",
        "    return k;\n",
        "foam streaks: the texel's value read as n without the half-level offset",
        ("test_foam_detail.py",),
    ),
    M(
        "shading/foam_detail.py",
        "    return (rank * 256 // (n * n)).astype(np.uint8).reshape(n, n)\n",
        "    return np.clip(field * 60.0 + 128.0, 0, 255).astype(np.uint8).reshape(n, n)\n",
        "foam streaks: the texture's levels not rank-transformed (not uniform)",
        ("test_foam_detail.py",),
    ),
    M(
        "shading/foam_detail.py",
        "        speed = tiles * params.tile_m / period\n",
        "        speed = speed\n",
        "foam streaks: the drift not rounded to whole tiles a period (the loop breaks)",
        ("test_foam_detail.py",),
    ),
    M(
        "gl/shaders/reference.frag",
        "        vec2 wr = foam_detail(foam_cover(fo), x0, 0.0);\n",
        "        vec2 wr = foam_cover(fo);\n",
        "foam streaks: the reference traces the filtered W, not the streaks",
        ("test_foam_detail.py",),
    ),
    # -- the swell through the mesh, the swell's foam (issue 15: cost) ----------------------
    M(
        "gl/shaders/grid_slope.glsl",
        "    return vec2(dot(grad, u_wind), dot(grad, vec2(-u_wind.y, u_wind.x)));\n",
        "    return vec2(dot(grad, u_wind), dot(grad, vec2(u_wind.y, -u_wind.x)));\n",
        "swell slope: the across-wind axis flipped in the grid pass",
        ("test_sea_weather.py",),
    ),
    M(
        "gl/shaders/grid_slope.glsl",
        "    vec2 grad = textureLod(u_grid_slopes, vec3(uv, float(i)), lod).rg;  // per metre\n",
        "    vec2 grad = textureLod(u_grid_slopes, vec3(uv, float(i)), lod).rg * 0.9;\n",
        "swell slope: the grid cascades' slopes off by 10 %",
        ("test_sea_weather.py",),
    ),
    M(
        "pipelines/modern.py",
        'np.stack([b.fields["hx"], b.fields["hy"]], axis=-1)',
        'np.stack([b.fields["hy"], b.fields["hx"]], axis=-1)',
        "swell slope: the grid cascades' slope texture with x and y swapped",
        ("test_sea_weather.py",),
    ),
    M(
        "gl/shaders/modern_shade.glsl",
        "        m = texture(u_grid_points, g_grid_uv).xyz;",
        "        m = vec3(0.0, 0.0, texture(u_grid_points, g_grid_uv).z);",
        "swell slope: the sea pass ignores the grid points' coarse slope",
        ("test_sea_weather.py",),
    ),
    M(
        "gl/shaders/modern_shade.glsl",
        "    g_grid_uv = grid_uv(p);  // grid_of's point, in texel units / size",
        "    g_grid_uv = grid_uv(p) + 1.0 / u_grid;  // grid_of's point, in texel units / size",
        "grid location: the sea pass reads the grid points one point off",
        ("test_sea_weather.py",),
    ),
    M(
        "shading/foam.py",
        "            and 2.0 * math.pi / waves.cascades[first].k_hi >= FOLD_WAVE_M\n",
        "            and 2.0 * math.pi / waves.cascades[first].k_hi >= 0.0\n",
        "swell foam: a wind sea's coarsest cascade dropped too (no wavelength rule)",
        ("test_foam_detail.py",),
    ),
    # -- the whitecaps' calibration bracket (issue 15) --------------------------------------
    M(
        "shading/foam.py",
        "        while f(hi) > target:",
        "        while False:",
        "foam calibration: z bisected on [0, 8] only (a floor-dominated sea returns z = 8)",
        ("test_bisection_comparisons.py",),
    ),
    M(
        "shading/foam.py",
        "            lo, hi, width, went_up = hi, hi + width, 2.0 * width, True\n",
        "            lo, hi, width, went_up = hi, hi + width, width, True\n",
        "foam calibration: the bracket moves up without doubling",
        ("test_bisection_comparisons.py",),
    ),
    M(
        "shading/foam.py",
        "    if not (0.0 < target < 1.0):\n",
        "    if not (0.0 <= target <= 1.0):\n",
        "foam calibration: a target of 0 or 1 (no threshold gives it) accepted",
        ("test_bisection_comparisons.py",),
    ),
    M(
        "gl/shaders/foam.glsl",
        "    return u_foam_sky + u_foam_sun * max(dot(n, u_foam_sun_dir), 0.0);\n",
        "    return u_foam_sky + u_foam_sun * max(u_foam_sun_dir.z, 0.0);\n",
        "foam light: the layer lit as if flat (grey cut-outs on the waves)",
        ("test_foam.py",),
    ),
    # -- the modern grid's foam hand-over (issue 15: cost) -----------------------------------
    # -- issue 18, dataset throughput (helper speed) -------------------------------------------
    M(
        "shading/bisection.py",
        "        if v > self.target + clear:",
        "        if v > self.target - clear:",
        "speed: a known point at the target counts as above it (the bisection's path changes)",
        ("test_bisection_comparisons.py",),
    ),
    M(
        "shading/bisection.py",
        "(x >= over if self.increasing else x <= over)",
        "(x >= over if self.increasing else x >= over)",
        "speed: a falling f's known point decides the wrong side",
        ("test_bisection_comparisons.py",),
    ),
    M(
        "shading/bisection.py",
        "                a, ha = b, hb\n                b = min(hi, b + step)",
        "                a, ha = b, hb\n                b = min(hi, b + 0.5 * step)",
        "speed: the guess widened by half steps (more evaluations, never the root missed)",
        ("test_bisection_comparisons.py",),
    ),
    M(
        "shading/foam.py",
        "    mu = 1.0 + a\n",
        "    mu = 1.0 + 0.5 * a\n",
        "speed: the calibration's samples of the Jacobian at half their spread",
        ("test_bisection_comparisons.py",),
    ),
    M(
        "waves/synth.py",
        "            theta_s = np.arctan2(ds[0] * py - ds[1] * px, ds[0] * px + ds[1] * py)",
        "            theta_s = np.arctan2(d[0] * py - d[1] * px, d[0] * px + d[1] * py)",
        "speed: the lattice table spreads the swell about the wind",
        ("test_waves_synth_lattice.py",),
    ),
    M(
        "waves/synth.py",
        "        radial = [sea.f_wind(k, w), norm, exponent]",
        "        radial = [sea.f_wind(k, w), norm, exponent * 0.5]",
        "speed: the lattice table's cos-2s exponent halved",
        ("test_waves_synth_lattice.py",),
    ),
    M(
        "waves/spectrum.py",
        "        out[~low] = ratio[~low] ** p.s_high_exp",
        "        out[~low] = ratio[~low] ** p.s_low_exp",
        "speed: Mitsuyasu's s above the peak with the exponent below it",
        ("test_waves_spectrum.py", "test_waves_synth_lattice.py"),
    ),
    M(
        "sky/atmosphere_map.py",
        "    view._aureole_source = {}\n",
        "    pass\n",
        "speed: a small sky-view table's aureole sources shared with the full-size one's",
        ("test_atmosphere_view_size.py",),
    ),
    M(
        "sky/atmosphere_map.py",
        "round(full * n / 1024)",
        "round(full * n / 4096)",
        "speed: the sky-view table a quarter of the map's share",
        ("test_atmosphere_view_size.py",),
    ),
    M(
        "inputs.py",
        "        return meter(env, scene.camera, scene.sea.water_albedo, sky=sky)",
        "        return meter(env, scene.camera, scene.sea.water_albedo)",
        "sky from altitude: auto exposure meters the sea-level sky from a high eye",
        ("test_sky_altitude.py",),
    ),
    # -- the lobe-only frame bench times the sparkles against (issue 17's cost) ----------------
    M(
        "pipelines/modern.py",
        "            params = SPARKLE if self.sparkles else LOBE_ONLY\n",
        "            params = SPARKLE\n",
        "bench's lobe-only frame keeps the facet lattice's sparkles",
        ("test_sparkle.py",),
    ),
    M(
        "pipelines/modern.py",
        "            and whitecapping(waves)\n",
        "",
        "foam: a glassy sea below the whitecaps' onset still calibrated (the floor whitens it)",
        ("test_sea_weather.py",),
    ),
    # -- dataset speed (issue 18): what a rebuilt pipeline reuses ---------------------------
    M(
        "gl/modern.py",
        "            _zero_uniforms(prog)",
        "            pass",
        "speed: an adopted program keeps the last sample's uniforms",
        ("test_pipeline_reuse.py",),
    ),
    M(
        "session.py",
        "            _adopt(pipeline, self.pipeline)\n",
        "",
        "speed: set_scene's new pipeline compiles its programs again",
        ("test_pipeline_reuse.py",),
    ),
    M(
        "sky/atmosphere_map.py",
        "        seen = seen.blend(_tables(t, sun_el, moon, view_n, blend[0]), blend[1])",
        "        seen = seen.blend(_tables(t, sun_el, moon, view_n, blend[0]), 0.0)",
        "speed: the eye's sky between grid heights is the lower height's",
        ("test_eye_sky_blend.py",),
    ),
    M(
        "sky/atmosphere_map.py",
        "            mix(self.aureole, other.aureole),",
        "            self.aureole,",
        "speed: the eye's sky blends every table but the aureole's source",
        ("test_eye_sky_blend.py",),
    ),
    M(
        "sky/atmosphere_map.py",
        "    if observer_m is not None and float(observer_m) == DEFAULT.observer_height_m:",
        "    if observer_m is None:",
        "speed: the eye's lowest grid height computes the sea level's tables again",
        ("test_eye_sky_blend.py",),
    ),
    M(
        "waves/synth.py",
        "NO_BIT = 2.0**-54",
        "NO_BIT = 2.0**-30",
        "speed: a swell's share left out where it still changes the sum's last bits",
        ("test_waves_synth_lattice.py",),
    ),
    M(
        "waves/synth.py",
        "            out[at] = out[at] + part",
        "            out[at] = out[at] + part * 0.5",
        "speed: the swell's share halved where the lattice table adds it",
        ("test_waves_synth_lattice.py",),
    ),
    M(
        "dataset/sample.py",
        'if "foam" not in opts.maps and not getattr(session.pipeline, "whitecaps", True):',
        'if "foam" not in opts.maps:',
        "speed: a whitecapping sample's foam view skipped (its whitecap fraction 0)",
        ("test_pipeline_reuse.py",),
    ),
    M(
        "bench/dataset.py",
        "    last = len(log) - 1 - (workers - 1) * shard",
        "    last = len(log) - 1",
        "speed: the engines' steady window runs into the last shards' tail",
        ("test_dataset_bench_window.py",),
    ),
    M(
        "bench/dataset.py",
        "        if len(seen) == workers:",
        "        if len(seen) >= 1:",
        "speed: the engines' steady window starts before every worker is warm",
        ("test_dataset_bench_window.py",),
    ),
    M(
        "pipelines/modern.py",
        "        out[rows, cols] = plane",
        "        out[rows, cols] = 0.0",
        "speed: sea_distance leaves the pixels the mesh missed at 0",
        ("test_dataset.py",),
    ),
    M(
        "sky/atmosphere.py",
        "        key = (self.turbidity, self.r_obs, self.p, self.sizes)",
        "        key = (self.r_obs, self.p, self.sizes)",
        "speed: sky_view's kept geometry shared across turbidities",
        ("test_eye_sky_blend.py",),
    ),
    # -- quality: the reference's horizon display, the two-scale glint ------------------------
    M(
        "pipelines/reference.py",
        "out[mixed] += f * sky_display(s_part / f, e) - s_part",
        "out[mixed] += 0.0 * s_part",
        "reference display: a horizon pixel's sky part not held (only whole-sky pixels)",
        ("test_reference_display.py",),
    ),
    M(
        "gl/shaders/reference.frag",
        "        o_sky = o_rad;  // the sky part of the pixel",
        "        o_sky = vec4(o_rad.rgb, 0.5);  // the sky part of the pixel",
        "reference: the share of rays that miss the sea miscounted",
        ("test_reference_display.py",),
    ),
    M(
        "gl/shaders/two_scale.glsl",
        "float mv = dot(E, n), ml = dot(L, n);",
        "float mv = E.z, ml = L.z;",
        "two-scale glsl: the ripples' Smith at the mean plane's angles, not the patch's",
        ("test_two_scale.py",),
    ),
    M(
        "shading/two_scale.py",
        "g0 = mean + share * (facet_slope(sun, eye, downwind) - mean)",
        "g0 = mean + 0.0 * share",
        "two-scale: the patch under the glint facet taken at the resolved slope",
        ("test_two_scale.py",),
    ),
    M(
        "shading/two_scale.py",
        "return total / (1.0 + patch_lambda(mn, eye, downwind, big))",
        "return total",
        "two-scale: the filtered slopes' masking dropped",
        ("test_two_scale.py",),
    ),
    M(
        "gl/shaders/two_scale.glsl",
        "    return max(dot(E, n), 1.0e-3) / n.z;",
        "    return E.z;",
        "two-scale glsl: the mean plane's cosine for the resolved patch's projected area",
        ("test_two_scale.py",),
    ),
    # -- the sparkles a build option, bench's runner of named variants (tidy) ----------------
    M(
        "pipelines/modern.py",
        "        self.sparkles = scene.render.sparkles  # a build option: a new value rebuilds\n",
        "        self.sparkles = True\n",
        "sparkles option: the modern pipeline ignores [render] sparkles",
        ("test_bench_variants.py::test_the_sparkles_are_a_build_option_on_by_default",),
    ),
    M(
        "bench/frames.py",
        "                _frame_at if v.clearance else _draw_at,\n",
        "                _frame_at,\n",
        "bench runner: the frame without the clearance query drawn with it",
        ("test_bench_variants.py::test_time_variants_draws_each_variant_at_its_own_times",),
    ),
    M(
        "bench/frames.py",
        "                t0 + VARIANT_GAP_S * n,\n",
        "                t0,\n",
        "bench runner: every variant at the same times (the later ones find the tiles made)",
        ("test_bench_variants.py::test_time_variants_draws_each_variant_at_its_own_times",),
    ),
    M(
        "bench/frames.py",
        "            for i in range(-WARMUP, 0):\n",
        "            for i in range(WARMUP):\n",
        "bench runner: the warm-up draws the first timed frames' times",
        ("test_bench_variants.py::test_time_variants_draws_each_variant_at_its_own_times",),
    ),
    M(
        "bench/frames.py",
        "render=dataclasses.replace(today.render, sparkles=False)",
        "render=dataclasses.replace(today.render, sparkles=True)",
        "bench variants: the lobe-only frame keeps its sparkles",
        ("test_bench_variants.py::test_the_feature_variants_are_the_frames_they_name",),
    ),
    M(
        "bench/frames.py",
        'render = dataclasses.replace(scene.render, pipeline="modern", sparkles=True)',
        'render = dataclasses.replace(scene.render, pipeline="modern")',
        "bench variants: today's frame takes the scene's --no-sparkles (the glitter's cost 1)",
        ("test_bench_variants.py::test_the_feature_variants_are_the_frames_they_name",),
    ),
    M(
        "bench/frames.py",
        '        "both": sea(True, swell),\n',
        '        "both": sea(True, ()),\n',
        "bench variants: foam and swell timed without the swell",
        ("test_bench_variants.py::test_the_feature_variants_are_the_frames_they_name",),
    ),
    M(
        "bench/__init__.py",
        'cost(timed, "plain", "lobe")',
        'cost(timed, "lobe", "plain")',
        "bench report: the glitter's cost the wrong way round",
        ("test_bench_variants.py::test_bench_writes_its_report_and_prints_every_feature_cost",),
    ),
    M(
        "cli/cmd_bench.py",
        "    if out is not None:\n",
        "    if out is None:\n",
        "bench -o: the report file never written",
        ("test_bench_variants.py::test_bench_writes_its_report_and_prints_every_feature_cost",),
    ),
    M(
        "shading/glint.py",
        "- 2 * b * d[..., 0] * d[..., 1]",
        "+ 2 * b * d[..., 0] * d[..., 1]",
        "facet lobe: the slope Gaussian's cross term's sign (sun and rings twins)",
        ("test_modern_twins.py::test_sun_lobe_twin", "test_circumsolar.py"),
    ),
    # -- speed2: same-bits shortcuts in the lattice and the below-horizon band --------------
    M(
        "waves/synth.py",
        "np.add(total, share, out=total, where=g.inside[a, b])",
        "np.add(total, share, out=total)",
        "speed2: lattice cells add subsamples outside the annulus",
        ("test_waves_synth_lattice.py",),
    ),
    M(
        "polar/below.py",
        "        flat_out[band_texels, c] = w1_ * sky_c + w_ * band",
        "        flat_out[band_texels, c] = w_ * sky_c + w1_ * band",
        "speed2: below band's cached blend weights swapped",
        ("test_below_identity.py", "test_below.py"),
    ),
    M(
        "polar/below.py",
        "        top *= fr1_\n        bottom *= fr_\n",
        "        top *= fr_\n        bottom *= fr1_\n",
        "speed3: below band's row weights swapped",
        ("test_below_identity.py",),
    ),
    M(
        "sky/atmosphere_map.py",
        "            t *= r0\n            v *= r1\n",
        "            t *= r1\n            v *= r0\n",
        "speed3: sky-view lookup's row weights swapped",
        ("test_atmosphere_lookup_identity.py",),
    ),
    M(
        "shading/foam.py",
        "        np.subtract(1.0, part, out=part)\n        acc *= part\n",
        "        acc *= part\n",
        "speed3: the fading's union multiplies w instead of 1 - w",
        ("test_foam_union_blocks.py",),
    ),
    M(
        "shading/foam.py",
        "            np.subtract(planes[m, i : i + n], eps[m], out=zb)",
        "            np.subtract(planes[m, i : i + n], eps[0], out=zb)",
        "speed3: the blocked coverage's every channel at channel 0's threshold",
        ("test_foam_union_blocks.py",),
    ),
    M(
        "waves/synth.py",
        "            fs = factors[:, 3 + i]",
        "            fs = factors[:, 2 + i]",
        "speed3: psi's swell reads the wind sea's F from the factor rows",
        ("test_waves_synth_lattice.py",),
    ),
    M(
        "waves/synth.py",
        "            table[:, i] = column",
        "            table[:, i] = column[::-1]",
        "speed3: psi's factor rows out of |k| order",
        ("test_waves_synth_lattice.py",),
    ),
    M(
        "waves/spectrum.py",
        "            if self.gamma != 1.0:",
        "            if self.gamma > 5.0:",
        "speed3: a fetch-limited sea's peak enhancement left out",
        ("test_spectrum_shortcuts.py",),
    ),
    M(
        "waves/swell.py",
        "            live = np.flatnonzero(fade)",
        "            live = np.flatnonzero(fade > 1e-300)",
        "speed3: a swell's tail cut before its roll-off underflows",
        ("test_spectrum_shortcuts.py",),
    ),
    M(
        "sky/atmosphere_map.py",
        "        row *= scale\n",
        "",
        "speed3: the map's computed texels filled without the units' scale",
        ("test_atmosphere_lookup_identity.py",),
    ),
    M(
        "polar/below.py",
        "        flat_out[band_texels, c] = w1_ * sky_c + w_ * band",
        "        flat_out[band_texels, 2 - c] = w1_ * sky_c + w_ * band",
        "speed3: below band's channels written in reverse",
        ("test_below_identity.py",),
    ),
    M(
        "sky/atmosphere.py",
        "        key = (self.r_obs, self.p, self.sizes)",
        "        key = (self.sizes,)",
        "speed3: the sky-view points kept per table size alone, whatever the observer's height",
        ("test_eye_sky_blend.py",),
    ),
    M(
        "sky/atmosphere.py",
        "    top *= wr1\n    bottom *= wr\n",
        "    top *= wr\n    bottom *= wr1\n",
        "speed3: the atmosphere tables' bilinear row weights swapped",
        ("test_atmosphere.py", "test_eye_sky_blend.py"),
    ),
    M(
        "sky/atmosphere_map.py",
        "    key = (id(coords), float(light_az_deg), nc)",
        "    key = (id(coords), nc)",
        "speed3: the lookup's kept weights ignore the light's azimuth",
        ("test_atmosphere_lookup_identity.py",),
    ),
    M(
        "shading/foam.py",
        "        for c in (-1.453152027, 1.421413741, -0.284496736, 0.254829592):",
        "        for c in (-1.453152027, 1.421413741, 0.254829592, -0.284496736):",
        "speed3: the blocked coverage's erfc polynomial out of order",
        ("test_foam_union_blocks.py",),
    ),
    M(
        "shading/foam.py",
        "            np.negative(xb, out=xb)\n            np.exp(xb, out=xb)\n",
        "            np.exp(xb, out=xb)\n",
        "speed3: the blocked coverage's exp(-x x) loses its sign",
        ("test_foam_union_blocks.py",),
    ),
    M(
        "waves/synth.py",
        "        w = sea.omega(k)  # once for F and both spreading laws (each would compute it)\n",
        "        w = sea.omega(k) * (1 + 2**-40)  # once for F and both spreading laws\n",
        "speed2: lattice table's shared omega(k) off in its last bits",
        ("test_waves_synth_lattice.py",),
    ),
    M(
        "waves/spectrum.py",
        "if w is None or not np.all(k0 >= 1e-300) else w / k",
        "if w is None or not np.all(k0 >= 1e-300) else w / (k * 1.000001)",
        "speed2: Elfouhaily's phase speed from the caller's omega off by 1e-6",
        ("test_waves_synth_lattice.py", "test_spectrum_shared_omega.py"),
    ),
    M(
        "waves/spectrum.py",
        (
            "        w = self.omega(k)  # once for the spreading and F"
            " (the same bits as each computing it)\n"
        ),
        "        w = self.omega(k) * (1 + 2**-40)  # once for the spreading and F\n",
        "speed2: band_slope_split's shared omega off in its last bits",
        ("test_spectrum_shared_omega.py",),
    ),
    M(
        "waves/lgamma.py",
        "        nd += ab[:, None]\n",
        "        nd += ab[::-1, None]\n",
        "speed2: lgamma's joint Horner adds the denominator's coefficient to the numerator",
        ("test_waves_lgamma.py",),
    ),
]


def _run_tests(tests: list[str], timeout: float) -> tuple[bool, str]:
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *tests]
    try:
        # no bytecode: a .pyc keyed on a one-second mtime and the size could outlive a mutant
        env = {**os.environ, "PYTHONDONTWRITEBYTECODE": "1"}
        proc = subprocess.run(
            cmd, cwd=ROOT, capture_output=True, text=True, timeout=timeout, env=env
        )
    except subprocess.TimeoutExpired:
        return False, "timeout"  # a hang is a failure the tests noticed
    tail = (proc.stdout.strip().splitlines() or [""])[-1]
    return proc.returncode == 0, tail


def _dirty() -> bool:
    out = subprocess.run(
        ["git", "status", "--porcelain", "--", "src"], cwd=ROOT, capture_output=True, text=True
    )
    return out.returncode == 0 and bool(out.stdout.strip())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--full", action="store_true", help="run the whole suite for each mutant")
    ap.add_argument("-k", default="", help="only mutants whose description contains this")
    ap.add_argument("--timeout", type=float, default=300.0, help="seconds per mutant")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument(
        "--allow-dirty", action="store_true", help="run even with uncommitted changes under src/"
    )
    ns = ap.parse_args(argv)
    chosen = [m for m in MUTANTS if ns.k.lower() in m.description.lower()]
    if ns.list:
        for m in chosen:
            print(f"{m.file:24} {m.description}")
        return 0
    if _dirty() and not ns.allow_dirty:
        print(
            "mutate: src/ has uncommitted changes; commit them or pass --allow-dirty",
            file=sys.stderr,
        )
        return 2
    for m in chosen:  # check every snippet before touching anything
        n = (SRC / m.file).read_text().count(m.original)
        if n != 1:
            print(
                f"mutate: {m.file}: the snippet of {m.description!r} occurs {n} times",
                file=sys.stderr,
            )
            return 2
    tests_of = {m: ["tests"] if ns.full else [f"tests/{t}" for t in m.tests] for m in chosen}
    baseline = sorted({t for ts in tests_of.values() for t in ts})
    ok, tail = _run_tests(baseline, ns.timeout * 2)
    if not ok:
        print(f"mutate: the tests fail without any mutant ({tail})", file=sys.stderr)
        return 2
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(130))
    caught, survivors = 0, []
    for i, m in enumerate(chosen, 1):
        path = SRC / m.file
        original = path.read_text()
        start = time.monotonic()
        try:
            path.write_text(original.replace(m.original, m.mutated))
            passed, tail = _run_tests(tests_of[m], ns.timeout)
        finally:
            path.write_text(original)
        verdict = "SURVIVED" if passed else "caught"
        caught += not passed
        if passed:
            survivors.append(m)
        print(
            f"[{i:2}/{len(chosen)}] {verdict:8} {m.description}  ({m.file}, "
            f"{time.monotonic() - start:.0f} s: {tail})",
            flush=True,
        )
    print(f"score: {caught}/{len(chosen)} caught")
    for m in survivors:
        print(f"  survivor: {m.description} ({m.file})")
    return 0 if not survivors else 1


if __name__ == "__main__":
    sys.exit(main())
