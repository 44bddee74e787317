"""The reference pipeline: the slow ground truth every other pipeline is measured against.

Linear HDR radiance from ``spp`` stratified, jittered rays a pixel (box filter), traced against
every mode of the sea at the frame's time (``reference.surface``, ``reference.tracer``): exact
Fresnel at the hit normal, the sky by direction from the linear polar map, the built-in sky's
sun as its true 0.533-degree disc, the unresolved residual slopes as a Cox-Munk facet lobe and
as sampled facets weighted by what the eye sees of them (``[sea] facet_fresnel``), and (1 - F) W
from the water body (``seamirror.water``). ``draw`` tone-maps with the one tone map (``tonemap``);
``draw_linear`` gives the radiance; the ``sun`` debug view is the sun's reflection alone.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING, Any

import numpy as np

from ..camera import pixel_rays
from ..constants import OPTICS
from ..errors import SeamirrorError
from ..progress import Progress
from ..reference.surface import ocean_surface
from ..scene import Camera
from ..shading import foam_detail
from ..shading.disc import DISC, sky_display, visible_solid_angle
from ..shading.foam import FoamField, foam_light, foam_lights, whitecapping
from ..shading.glint import disc_solid_angle
from ..shading.sparkle import sparkle_uniforms
from ..shading.water import sky_cosine_mean
from ..sky.environment import eye_sky, eye_sky_applies, eye_sky_bracket
from ..tonemap import to_uint8, tone_map
from ..water.crest import crest_uniforms
from ..water.model import water_light
from ..waves.ocean import OceanWaves
from .air import AirModel, air_uniforms
from .base import GroundTruth, Option, SceneInputs

if TYPE_CHECKING:  # declaring a pipeline (and listing it for --help) loads no GL
    import moderngl

SEED = 0  # the sample pattern: fixed, so the same scene gives the same bytes


class ReferencePipeline(GroundTruth, name="reference"):
    """The slow ground truth: rays traced against every wave, HDR (not real-time).

    Linear HDR radiance from ``spp`` stratified, jittered rays a pixel (box filter), traced
    against every mode of the sea at the frame's time: exact Fresnel at the hit normal, the sky
    by direction from the linear polar map, the built-in sky's sun as its true 0.533-degree
    disc, the unresolved residual slopes as a Cox-Munk facet lobe, and (1 - F) W from the water
    body. Minutes a frame at full size: ``bench`` and the viewer leave it out, ``compare``
    measures every other pipeline against it. The ``sun`` debug view is the sun's reflection
    alone.
    """

    debug_views = ("sun",)
    options = (
        Option("spp", "--spp", "rays a pixel, stratified, jittered", {"type": int, "metavar": "N"}),
    )

    def __init__(self, ctx: moderngl.Context, inputs: SceneInputs, prepared: None = None) -> None:
        # GL loads with the first pipeline built, not when its class is declared and listed
        from ..reference.tracer import Tracer

        self.inputs = inputs
        scene, env = inputs.scene, inputs.env
        waves = inputs.waves
        if waves is not None and not isinstance(waves, OceanWaves):
            raise SeamirrorError(
                "the reference pipeline traces the spectral sea "
                f"(OceanWaves), not a {type(waves).__name__}"
            )
        sun_radiance = inputs.sun_radiance if inputs.sun_disc else None
        self.water = water_light(
            scene.sea,
            env.radiance,
            env.k,
            inputs.sun_direction if sun_radiance is not None else None,
            sun_radiance,
            disc_solid_angle(inputs.disc_radius or OPTICS.sun_radius_rad),
        )
        cam = scene.camera
        self.air = AirModel(scene)  # the same round Earth and air as the modern pipeline's
        self.tracer = Tracer(
            ctx,
            cam.width,
            cam.height,
            env,
            inputs.sun_direction,
            sun_radiance,
            self.water,
            curv=self.air.curv,
            aerial=self.air.aerial,
            facets=scene.sea.facet_fresnel,
        )
        self._air_height: float | None = None
        self._sky_bracket: tuple[int, float] | None = None  # the eye's sky (environment)
        # the sun through backlit crests, as modern's (case-1 water, a wind sea, the disc)
        spectrum = getattr(waves, "spectrum", None)
        self.tracer.set_crest(
            crest_uniforms(
                scene.sea,
                None if waves is None or waves.flat or spectrum is None else spectrum.k_p,
                sun_radiance,
                visible_solid_angle(inputs.sun_direction, math.radians(OPTICS.sun_diameter_deg) / 2)
                if sun_radiance is not None
                else 0.0,
            )
        )
        # the modern pipeline's foam field (same sea, same calibration), traced at each hit
        self.foam = (
            FoamField(waves)
            if scene.sea.foam
            and waves is not None
            and not waves.flat
            and waves.choppiness != 0.0
            and whitecapping(waves)
            else None
        )
        self._foam_uniforms: dict = {}
        if self.foam is not None:
            on = (
                inputs.sun_disc
                and inputs.sun_direction is not None
                and inputs.sun_radiance is not None
            )
            radius = inputs.disc_radius or OPTICS.sun_radius_rad
            lit = (
                self.foam.params.albedo,
                inputs.sun_radiance if on else None,
                (
                    visible_solid_angle(inputs.sun_direction, radius)
                    if on
                    else disc_solid_angle(radius)
                ),
                inputs.sun_direction if on else None,
                sky_cosine_mean(env.radiance[..., :3], env.k),
            )
            # (each hit's foam through its normal, as the modern sea's pixels)
            self._foam_uniforms = {**self.foam.uniforms(foam_light(*lit)), **foam_lights(*lit)}
        self.spp = scene.render.spp
        self.quiet = False  # True: no progress bar even on a terminal
        self.seed = SEED
        self._surface_t: float | None = None
        # (key, radiance, sun, mean hit distance, sky part): draw and draw_linear share it
        self._last: tuple | None = None

    def _streaks(self, t: float) -> dict:
        """foam_detail.glsl's uniforms at time t: world coordinates (the hits' rest points)."""
        assert self.foam is not None and isinstance(self.inputs.waves, OceanWaves)
        waves = self.inputs.waves
        shift = foam_detail.drift_offset(self.foam.drift, t, waves.period)
        assert waves.spectrum is not None
        streaks = foam_detail.uniforms((0.0, 0.0), waves.spectrum.downwind, shift)
        return {**streaks, "u_foam_first": self.foam.first}  # (the fields skip these cascades)

    def trace(
        self, camera: Camera, t: float, progress: Any = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """(radiance, sun radiance), (H, W, 3) float32 linear, rows from the top.
        ``progress`` (anything with ``advance()``) replaces the pipeline's own bar."""
        key = (dataclasses.astuple(camera), float(t), self.spp, self.seed)
        if self._last is not None and self._last[0] == key:
            return self._last[1], self._last[2]
        if self._surface_t != t:
            self.tracer.set_surface(ocean_surface(self.inputs.waves, t))
            self.tracer.set_foam(
                None if self.foam is None else self.foam.fields(t),
                {**self._foam_uniforms, **self._streaks(t)} if self.foam is not None else None,
            )
            self._surface_t = t
        waves = self.inputs.waves
        if isinstance(waves, OceanWaves) and not waves.flat and waves.spectrum is not None:
            # the residual's facets, the same lattice as modern's (shading.sparkle)
            facets = sparkle_uniforms(waves, camera.eye, t, waves.seed)
            facets["u_res"] = tuple(float(v) for v in waves.residual_split)
            facets["u_wind"] = tuple(float(v) for v in waves.spectrum.downwind)
            self.tracer.set_facets(facets)
        table = self.air.table(camera.eye[2])
        if table is not None and self._air_height != camera.eye[2]:
            self.tracer.set_air(table.transmittance, table.inscatter, air_uniforms(table))
            self._air_height = camera.eye[2]
        # rays that miss the sea: the sky from the eye's height (None: the sea-level map)
        scene = self.inputs.scene
        bracket = eye_sky_bracket(camera.eye[2]) if eye_sky_applies(scene.sky) else None
        if bracket != self._sky_bracket:
            self.tracer.set_sky(eye_sky(scene.sun, scene.sky, camera.eye[2]))
            self._sky_bracket = bracket
        if progress is not None:
            rad, sun, dist = self.tracer.render(camera, self.spp, self.seed, progress=progress)
        else:
            with Progress(self.spp, "samples", "reference", quiet=self.quiet) as bar:
                rad, sun, dist = self.tracer.render(camera, self.spp, self.seed, progress=bar)
        self.tracer.stars_into(camera, rad, dist)  # the sky's stars: points, one pixel each
        self._last = (key, rad, sun, dist, self.tracer.sky_part)
        return rad, sun

    def draw_linear(self, camera: Camera, t: float, debug_view: str | None = None) -> np.ndarray:
        rad, sun = self.trace(camera, t)
        return sun if debug_view == "sun" else rad

    def draw(
        self, camera: Camera, t: float, debug_view: str | None = None, **options: Any
    ) -> np.ndarray:
        self.refuse_options(options)
        lin = self.draw_linear(camera, t, debug_view)
        # a debug view is linear (value x 255, no tone map); the image goes through the tone map
        if debug_view:
            rgb = to_uint8(lin)
        else:
            rgb = to_uint8(tone_map(self._display(lin, camera), self.inputs.exposure))
        alpha = np.full(rgb.shape[:2] + (1,), 255, np.uint8)
        return np.concatenate([rgb, alpha], axis=2)

    def _display(self, lin: np.ndarray, camera: Camera) -> np.ndarray:
        """The linear frame as the display draws it, as modern's does: the sky seen directly
        (the pixels wholly sky) held with its hue (``shading.disc.sky_display``), the pixels
        whose centre lies on the analytic disc held at the shoulder (``held``)."""
        assert self._last is not None  # draw_linear traced this frame
        e = self.inputs.exposure
        sky = self._last[3] == 0.0
        out = np.array(lin, np.float64)
        out[sky] = sky_display(out[sky], e)
        # a pixel part sea, part sky (the horizon's): its sky part held as the sky is, as
        # modern's horizon rows mix the held sky with the sea (modern_sea.frag)
        part = self._last[4]
        share = part[..., 3] if part is not None else np.zeros(sky.shape)
        mixed = ~sky & (share > 0.0)
        if mixed.any():
            s_part = np.asarray(part[mixed][:, :3], np.float64)
            f = share[mixed][:, None]
            out[mixed] += f * sky_display(s_part / f, e) - s_part
        sun = self.inputs.sun_direction
        if self.inputs.sun_disc and sun is not None and e > 0.0:
            radius = self.inputs.disc_radius or OPTICS.sun_radius_rad
            on = sky & (pixel_rays(camera) @ np.asarray(sun, np.float64) > np.cos(radius))
            x = np.asarray(lin, np.float64)[on] * e
            peak = np.maximum(x.max(axis=-1, keepdims=True), 1e-30)
            out[on] = np.where(peak > DISC.shoulder, x * (DISC.shoulder / peak), x) / e
        return out

    def release(self) -> None:
        self.tracer.release()
