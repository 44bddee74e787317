"""From a scene to pixels: builds the environment map and the sea once, then renders frames.

A ``Session`` keeps its GL objects between frames (animation, benchmarks, the viewer): moving the
eye or advancing time never rebuilds the environment map.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from .camera import view_projection
from .constants import OPTICS
from .envmap.classic import to_classic_rgba
from .envmap.mapping import direction, texel_directions, texel_solid_angle
from .envmap.polarmap import PolarEnvMap, load_polar_map
from .scene import Camera, Scene, Sea
from .sea.frame import mean_square_slope, sea_frame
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


def water_colour(env_rgba: np.ndarray, albedo, k: float) -> tuple[float, float, float]:
    """W = albedo x the cosine-weighted mean display colour of the sky above the horizon: light
    scattered up from deep water, as bright as the sky that lights it (display space, like the
    rest of the classic pipeline)."""
    n = env_rgba.shape[0]
    d = texel_directions(n, k)
    w = texel_solid_angle(n, k) * np.clip(d[..., 2], 0.0, None)
    mean = (env_rgba[..., :3] / 255.0 * w[..., None]).sum(axis=(0, 1)) / w.sum()
    return tuple(float(c) for c in np.clip(np.asarray(albedo) * mean, 0.0, 1.0))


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


def unresolved_mss(waves: WaveModel | None) -> float:
    """Mean square slope the environment lookup never sees: the classic passes follow the mesh
    normal, so the bump tile's slopes and the residual's widen the sun's reflection instead."""
    if waves is None:
        return 0.0
    return waves.mss_residual + mean_square_slope(waves.bump_tile(0.0))


def sea_mss(sea: Sea) -> float:
    """:func:`unresolved_mss` of a scene's sea."""
    return unresolved_mss(build_waves(Scene(sea=sea)))


class Session:
    """Renders frames of one scene; change ``camera`` or the time freely between frames."""

    def __init__(self, scene: Scene, ctx=None):
        from .gl.classic import ClassicRenderer
        from .gl.context import get_context

        self.scene = scene.validate()
        self.ctx = ctx or get_context()
        self.env = build_environment(scene)
        self.waves = build_waves(scene)
        self.env_rgba = to_classic_rgba(self.env, unresolved_mss(self.waves), scene.sky.exposure)
        cam = scene.camera
        self.water = water_colour(self.env_rgba, scene.sea.water_albedo, self.env.k)
        radius = math.radians(OPTICS.sun_diameter_deg) / 2
        self.sun_disc = None if scene.sky.env_path or self.env.sun_direction is None else (
            self.env.sun_direction, radius)
        self.renderer = ClassicRenderer(self.ctx, cam.width, cam.height, self.env_rgba,
                                        k=self.env.k, samples=scene.render.samples)

    @property
    def camera(self) -> Camera:
        return self.scene.camera

    def move_camera(self, **changes) -> None:
        """Change eye, look_at or fov (the image size is fixed for a session)."""
        cam = dataclasses.replace(self.scene.camera, **changes)
        if (cam.width, cam.height) != (self.camera.width, self.camera.height):
            raise ValueError("a session's image size is fixed; start a new session")
        cam.validate()
        self.scene = dataclasses.replace(self.scene, camera=cam)

    def frame(self, t: float | None = None, *, last_pass: int | None = None,
              debug_view: str | None = None, sky: bool = True) -> np.ndarray:
        """(H, W, 4) uint8 framebuffer at time t (default: the scene's time)."""
        settings = self.scene.render
        t = settings.time if t is None else t
        sea = sea_frame(self.camera, settings.grid, self.waves, t)
        view = debug_view if debug_view is not None else settings.debug_view
        return self.renderer.draw(sea, view_projection(self.camera), self.camera.eye,
                                  merged=settings.merged, water=self.water,
                                  sun_disc=self.sun_disc,
                                  last_pass=last_pass, sky=sky,
                                  debug_view=view)

    def close(self) -> None:
        self.renderer.release()

    def __enter__(self) -> Session:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def render(scene: Scene | None = None) -> np.ndarray:
    """Render one still: an (H, W, 3) uint8 array (sRGB-looking display values, row 0 on top)."""
    with Session(scene if scene is not None else Scene()) as session:
        return np.ascontiguousarray(session.frame()[..., :3])
