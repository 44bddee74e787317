"""The seed's classic multipass pipeline behind the pipeline interface: the 8-bit map (RGB
environment, alpha sun lobe), the per-vertex sea on the CPU, and the passes of ``gl.classic``."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..camera import view_projection
from ..constants import OPTICS
from ..gl.views import CLASSIC_VIEWS
from ..polar.classic import to_classic_rgba
from ..scene import Camera
from ..sea.frame import sea_frame, unresolved_mss
from ..shading.glint import disc_solid_angle
from ..shading.water import water_colour
from ..tonemap import tone_map
from ..water.model import water_light
from .base import Option, Pipeline, SceneInputs, sky_disc

if TYPE_CHECKING:  # declaring a pipeline (and listing it for --help) loads no GL
    import moderngl


def classic_water(inputs: SceneInputs, env_rgba: np.ndarray) -> tuple[float, float, float]:
    """Pass 6's colour, a display value: with ``[sea] water = "case1"`` the water body's light
    of modern and the reference (``water.model.water_light``: the sky and the analytic disc
    through the surface, scattered up by case-1 water) through the one tone map; "albedo" the
    seed's albedo x the display sky's cosine-weighted mean. Nothing else of classic changes."""
    sea, env = inputs.scene.sea, inputs.env
    if sea.water == "albedo":
        return water_colour(env_rgba, sea.water_albedo, env.k)
    sun = inputs.sun_direction if inputs.sun_disc else None
    w = water_light(
        sea,
        env.radiance,
        env.k,
        sun,
        inputs.sun_radiance if sun is not None else None,
        disc_solid_angle(inputs.disc_radius or OPTICS.sun_radius_rad),
    )
    r, g, b = (float(c) for c in np.clip(tone_map(w, inputs.exposure), 0.0, 1.0))
    return r, g, b


class ClassicPipeline(Pipeline, name="classic"):
    """The seed's multipass form (8-bit, per vertex).

    The SGI technique of 1998: an 8-bit polar map (RGB the sky, alpha the sun's lobe widened by
    the slopes the mesh does not resolve), the sea as a projected grid displaced per vertex on
    the CPU, and the blended passes of ``gl.classic``: per-vertex Fresnel, the embossed bump,
    the environment and the sun (merged into one pass unless ``--unmerged``), the light from the
    water body, then the sky. ``seamirror passes`` writes the framebuffer after each pass.
    """

    surface = "geometry"  # the CPU mesh: choppy cascades, no bump tile
    debug_views = CLASSIC_VIEWS
    options = (
        Option(
            "merged",
            "--unmerged",
            "draw environment and sun as two passes instead of one merged",
            {"action": "store_const", "const": False},
        ),
        Option(
            "samples",
            "--samples",
            "multisample antialiasing, samples a pixel (default 1: off)",
            {"type": int, "choices": (1, 2, 4, 8)},
        ),
    )
    blits = True

    @staticmethod
    def prepare(inputs: SceneInputs) -> tuple[np.ndarray, tuple[float, float, float]]:
        """The CPU half of construction (no GL, safe on a worker thread): the 8-bit map with
        its spread sun lobe (~0.3 s at 1024^2) and the water colour."""
        env = inputs.env
        env_rgba = to_classic_rgba(env, unresolved_mss(inputs.waves), inputs.exposure)
        return env_rgba, classic_water(inputs, env_rgba)

    def __init__(
        self,
        ctx: moderngl.Context,
        inputs: SceneInputs,
        prepared: tuple[np.ndarray, tuple[float, float, float]] | None = None,
    ) -> None:
        # GL loads with the first pipeline built, not when its class is declared and listed
        from ..gl.classic import ClassicRenderer

        self.inputs = inputs
        scene = inputs.scene
        env = inputs.env
        self.env_rgba, self.water = prepared if prepared is not None else self.prepare(inputs)
        self.sun_disc = sky_disc(inputs)
        cam = scene.camera
        self.renderer = ClassicRenderer(
            ctx, cam.width, cam.height, self.env_rgba, k=env.k, samples=scene.render.samples
        )

    def sea(self, camera: Camera, t: float):
        """The frame's sea on the CPU: projected grid, per-vertex waves, bump tile."""
        return sea_frame(camera, self.inputs.scene.render.grid, self.inputs.waves, t)

    def _render(
        self,
        camera: Camera,
        t: float,
        debug_view: str | None,
        readback: bool,
        last_pass: int | None = None,
        sky: bool = True,
        merged: bool | None = None,
        **options: Any,
    ) -> np.ndarray | None:
        self.refuse_options(options)
        merged = self.inputs.scene.render.merged if merged is None else merged
        return self.renderer.draw(
            self.sea(camera, t),
            view_projection(camera),
            camera.eye,
            merged=merged,
            water=self.water,
            sun_disc=self.sun_disc,
            last_pass=last_pass,
            sky=sky,
            debug_view=debug_view,
            readback=readback,
        )

    def draw(
        self, camera: Camera, t: float, debug_view: str | None = None, **options: Any
    ) -> np.ndarray:
        """Options: ``last_pass`` (stop after that pass), ``sky`` (False: no sky pass),
        ``merged`` (None: the scene's setting)."""
        image = self._render(camera, t, debug_view, True, **options)
        assert image is not None  # read back
        return image

    def draw_to_framebuffer(
        self, camera: Camera, t: float, debug_view: str | None = None
    ) -> moderngl.Framebuffer:
        self._render(camera, t, debug_view, False)
        return self.framebuffer

    @property
    def framebuffer(self) -> moderngl.Framebuffer:
        """The single-sample framebuffer holding the image of the last draw."""
        return self.renderer.resolved or self.renderer.fbo

    def release(self) -> None:
        self.renderer.release()
