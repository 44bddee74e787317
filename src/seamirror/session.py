"""From a scene to pixels: builds the environment map and the sea once, then renders frames.

A ``Session`` keeps its GL objects between frames (animation, benchmarks, the viewer): moving the
eye or advancing time never rebuilds the environment map.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from .envmap.mapping import direction
from .envmap.polarmap import PolarEnvMap, load_polar_map
from .errors import SeamirrorError
from .pipelines import pipeline_class
from .pipelines.base import Pipeline, SceneInputs
from .pipelines.classic import unresolved_mss, water_colour  # noqa: F401 - public helpers
from .scene import Camera, Scene, Sea
from .waves.model import WaveModel


def build_environment(scene: Scene) -> PolarEnvMap:
    """The scene's polar map: the user's file, or the built-in physical sky."""
    sun = direction(scene.sun.azimuth_deg, scene.sun.elevation_deg)
    if scene.sky.env_path:
        env = load_polar_map(scene.sky.env_path)
        if env.sun_direction is None:
            env.sun_direction = sun
        return env
    sky = scene.sky
    below = (sky.below_strength, sky.below_saturation, tuple(sky.below_tint), sky.below_blend_deg)
    return _sky(scene.sun.azimuth_deg, scene.sun.elevation_deg, sky.turbidity, sky.map_size,
                below)


@functools.lru_cache(maxsize=4)
def _sky(azimuth: float, elevation: float, turbidity: float, size: int,
         below: tuple) -> PolarEnvMap:
    # a 1024^2 sky takes ~0.25 s; sessions of the same sky share one, read-only
    from .envmap.below import BelowParams
    from .envmap.build import sky_map

    # the disc is drawn analytically by the sky pass: a texel-sized blob would look square
    env = sky_map(azimuth, elevation, turbidity=turbidity, size=size,
                  below=BelowParams(*below), disc=False)
    env.radiance.flags.writeable = False
    return env


def build_waves(scene: Scene) -> WaveModel | None:
    """The wind sea of the scene (None for a calm, flat mirror)."""
    if scene.sea.calm:
        return None
    sea = scene.sea
    return _ocean(sea.wind_speed, sea.wind_direction_deg, sea.seed)


@functools.lru_cache(maxsize=4)
def _ocean(wind_speed: float, wind_direction_deg: float, seed: int) -> WaveModel:
    # building the spectrum's lattice takes ~0.3 s; a model is immutable apart from its
    # per-time caches, so sessions of the same sea share one
    from .scene import Sea
    from .waves.ocean import OceanWaves

    return OceanWaves.from_sea(Sea(wind_speed=wind_speed, wind_direction_deg=wind_direction_deg,
                                   seed=seed))


def build_inputs(scene: Scene) -> SceneInputs:
    """The view-independent inputs every pipeline of ``scene`` shares."""
    env = build_environment(scene)
    return SceneInputs(scene=scene, env=env, waves=build_waves(scene),
                       sun_direction=env.sun_direction,
                       sun_disc=not scene.sky.env_path and env.sun_direction is not None,
                       sun_radiance=env.sun_radiance,
                       exposure=scene.sky.exposure)


def sea_mss(sea: Sea) -> float:
    """:func:`unresolved_mss` of a scene's sea."""
    return unresolved_mss(build_waves(Scene(sea=sea)))


class Session:
    """Renders frames of one scene; change ``camera`` or the time freely between frames.

    The session owns the scene's shared inputs (polar map, waves, sun) and one pipeline object
    that draws them (``scene.render.pipeline``); :meth:`set_pipeline` swaps the pipeline and
    keeps the inputs.
    """

    def __init__(self, scene: Scene, ctx=None):
        from .gl.context import get_context

        self.scene = scene.validate()
        self.ctx = ctx or get_context()
        self.inputs = build_inputs(self.scene)
        self.pipeline: Pipeline = pipeline_class(self.scene.render.pipeline)(self.ctx,
                                                                               self.inputs)

    @property
    def env(self) -> PolarEnvMap:
        return self.inputs.env

    @property
    def waves(self) -> WaveModel | None:
        return self.inputs.waves

    @property
    def camera(self) -> Camera:
        return self.scene.camera

    def set_pipeline(self, name: str) -> None:
        """Draw with pipeline ``name`` from now on (the shared inputs are kept)."""
        if name == self.pipeline.name:
            return
        new = pipeline_class(name)(self.ctx, self.inputs)
        self.pipeline.release()
        self.pipeline = new
        self.scene = dataclasses.replace(
            self.scene, render=dataclasses.replace(self.scene.render, pipeline=name))

    def move_camera(self, **changes) -> None:
        """Change eye, look_at or fov (the image size is fixed for a session)."""
        cam = dataclasses.replace(self.scene.camera, **changes)
        if (cam.width, cam.height) != (self.camera.width, self.camera.height):
            raise ValueError("a session's image size is fixed; start a new session")
        cam.validate()
        self.scene = dataclasses.replace(self.scene, camera=cam)

    def _view(self, t: float | None, debug_view: str | None) -> tuple[float, str | None]:
        settings = self.scene.render
        t = settings.time if t is None else t
        view = debug_view if debug_view is not None else settings.debug_view
        if view is not None and view not in self.pipeline.debug_views:
            views = self.pipeline.debug_views
            have = f"'s debug views are {', '.join(views)}" if views else " has no debug views"
            raise SeamirrorError(f"the {self.pipeline.name} pipeline{have}, not {view!r}")
        return t, view

    def frame(self, t: float | None = None, *, debug_view: str | None = None,
              **options) -> np.ndarray:
        """(H, W, 4) uint8 display pixels at time t (default: the scene's time).

        ``options`` go to the pipeline (classic: ``last_pass``, ``sky``, ``merged``)."""
        t, view = self._view(t, debug_view)
        return self.pipeline.draw(self.camera, t, view, **options)

    def frame_linear(self, t: float | None = None, *,
                     debug_view: str | None = None) -> np.ndarray:
        """(H, W, 3) float32 linear radiance before exposure and tone mapping (HDR pipelines)."""
        t, view = self._view(t, debug_view)
        return self.pipeline.draw_linear(self.camera, t, view)

    def close(self) -> None:
        self.pipeline.release()

    def __enter__(self) -> Session:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def render(scene: Scene | None = None) -> np.ndarray:
    """Render one still: an (H, W, 3) uint8 array (sRGB-looking display values, row 0 on top)."""
    with Session(scene if scene is not None else Scene()) as session:
        return np.ascontiguousarray(session.frame()[..., :3])
