"""From a scene to pixels: builds the environment map and the sea once, then renders frames.

A ``Session`` keeps its GL objects between frames (animation, benchmarks, the viewer): moving the
eye or advancing time never rebuilds the environment map.
"""

from __future__ import annotations

import copy
import dataclasses
import functools

import numpy as np

from .envmap.mapping import direction
from .envmap.polarmap import PolarEnvMap, load_polar_map
from .errors import SeamirrorError
from .pipelines import pipeline_class
from .pipelines.base import Pipeline, SceneInputs
from .pipelines.classic import unresolved_mss, water_colour  # noqa: F401 - public helpers
from .scene import Camera, Scene, Sea, check_time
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
    if sky.model == "preetham":
        return _sky(scene.sun.azimuth_deg, scene.sun.elevation_deg, sky.turbidity,
                    sky.map_size, below)
    place = None
    if sky.time_utc is not None:
        from .scene import parse_utc

        place = (parse_utc(sky.time_utc), sky.latitude_deg, sky.longitude_deg, sky.moon,
                 sky.stars)
    return _atmosphere(scene.sun.azimuth_deg, scene.sun.elevation_deg, sky.turbidity,
                       sky.map_size, below, place)


@functools.lru_cache(maxsize=4)
def _atmosphere(azimuth: float, elevation: float, turbidity: float, size: int, below: tuple,
                place: tuple | None) -> PolarEnvMap:
    # the physically based sky, without the sun's disc in its texels (drawn analytically);
    # ``place``: (UTC datetime, lat, lon, moon?, stars?) or None (no moon, no stars)
    from .envmap.below import BelowParams
    from .envmap.moon import moon_position
    from .envmap.sky_atmosphere import atmosphere_map

    moon = stars = None
    when, lat, lon = None, 0.0, 0.0
    if place is not None:
        when, lat, lon, want_moon, stars = place
        moon = moon_position(when, lat, lon) if want_moon else None
    env = atmosphere_map(azimuth, elevation, turbidity, size=size, below=BelowParams(*below),
                         moon=moon, when=when, stars=bool(stars), lat_deg=lat, lon_deg=lon)
    env.radiance.flags.writeable = False
    return env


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
    return _ocean(sea.wind_speed, sea.wind_direction_deg, sea.seed, sea.period_s)


@functools.lru_cache(maxsize=4)
def _ocean(wind_speed: float, wind_direction_deg: float, seed: int,
           period_s: float | None = None) -> WaveModel:
    # building the spectrum's lattice takes ~0.3 s; a model is immutable apart from its
    # per-time caches, so sessions of the same sea share one
    from .scene import Sea
    from .waves.ocean import OceanWaves

    return OceanWaves.from_sea(Sea(wind_speed=wind_speed, wind_direction_deg=wind_direction_deg,
                                   seed=seed), period=period_s)


def scene_exposure(scene: Scene, env: PolarEnvMap) -> float:
    """The scene's EV100: its fixed value, or metered from its camera's view of ``env``."""
    from .exposure import check_exposure, meter

    value = check_exposure(scene.sky.exposure)
    if value == "auto":
        return meter(env, scene.camera, scene.sea.water_albedo)
    return float(value)


def build_inputs(scene: Scene) -> SceneInputs:
    """The view-independent inputs every pipeline of ``scene`` shares (auto exposure is
    metered once, from the scene's camera)."""
    from .exposure import multiplier

    env = build_environment(scene)
    ev = scene_exposure(scene, env)
    return SceneInputs(scene=scene, env=env, waves=build_waves(scene),
                       sun_direction=env.sun_direction,
                       # the built-in sky, and an HDR map whose sun was taken out of its texels
                       sun_disc=env.sun_radiance is not None and env.sun_direction is not None,
                       sun_radiance=env.sun_radiance,
                       exposure=multiplier(ev), ev100=ev,
                       disc_radius=env.disc_radius, disc_lit_from=env.disc_lit_from)


@dataclasses.dataclass(frozen=True)
class PreparedPipeline:
    """Everything but the GL objects of a pipeline for a scene (see :func:`prepare_pipeline`)."""

    key: tuple  # pipeline_key of the scene it was made for
    inputs: SceneInputs
    kwargs: dict  # extra constructor arguments ({"prepared": ...} where the pipeline has one)


def _pipeline_settings(scene: Scene) -> tuple:
    # what a pipeline object is built from, apart from the inputs: the time, the debug view
    # and the camera (other than its size) change per frame and rebuild nothing
    r = scene.render
    return (r.pipeline, r.merged, tuple(r.grid), r.samples, scene.camera.width,
            scene.camera.height)


def pipeline_key(scene: Scene) -> tuple:
    """What a prepared pipeline depends on: the sun, sky, sea and pipeline settings."""
    return (scene.sun, scene.sky, scene.sea, _pipeline_settings(scene))


def prepare_pipeline(scene: Scene, inputs: SceneInputs | None = None) -> PreparedPipeline:
    """The CPU work of (re)building ``scene``'s pipeline, without GL: safe on a worker thread.
    ``inputs`` reuses inputs already built for the same sun, sky and sea."""
    scene = scene.validate()
    base = inputs if inputs is not None else build_inputs(scene)
    base = dataclasses.replace(base, scene=scene)  # the pipeline reads its settings from here
    cls = pipeline_class(scene.render.pipeline)
    prepare = getattr(cls, "prepare", None)
    kwargs = {"prepared": prepare(base)} if prepare is not None else {}
    return PreparedPipeline(pipeline_key(scene), base, kwargs)


def sea_mss(sea: Sea) -> float:
    """:func:`unresolved_mss` of a scene's sea."""
    return unresolved_mss(build_waves(Scene(sea=sea)))


class Session:
    """Renders frames of one scene; change the camera or the time freely between frames.

    The session owns the scene's shared inputs (polar map, waves, sun) and one pipeline object
    that draws them (``scene.render.pipeline``); :meth:`set_pipeline` swaps the pipeline and
    keeps the inputs. The scene given is copied and validated: later changes to the caller's
    object do nothing, and :attr:`scene` is a copy too. Changes go through the setters, which
    validate them: :meth:`move_camera`, :meth:`set_time`, :meth:`set_render`, and
    :meth:`set_scene` (or ``set_sun``/``set_sky``/``set_sea``), which rebuild what they change.
    """

    def __init__(self, scene: Scene, ctx=None):
        from .gl.context import get_context

        if not isinstance(scene, Scene):
            raise SeamirrorError(f"a Session needs a seamirror.Scene, not {scene!r}")
        self._scene = copy.deepcopy(scene).validate()
        self.ctx = ctx or get_context()
        self.inputs = build_inputs(self._scene)
        self.pipeline: Pipeline = pipeline_class(self._scene.render.pipeline)(self.ctx,
                                                                                self.inputs)

    @property
    def scene(self) -> Scene:
        """A copy of the session's scene: change it with the setters, not by assignment."""
        return copy.deepcopy(self._scene)

    @property
    def env(self) -> PolarEnvMap:
        return self.inputs.env

    @property
    def waves(self) -> WaveModel | None:
        return self.inputs.waves

    @property
    def camera(self) -> Camera:
        return copy.deepcopy(self._scene.camera)

    def set_pipeline(self, name: str) -> None:
        """Draw with pipeline ``name`` from now on (the shared inputs are kept)."""
        if name == self.pipeline.name:
            return
        new = pipeline_class(name)(self.ctx, self.inputs)
        self.pipeline.release()
        self.pipeline = new
        self._scene.render.pipeline = name  # the inputs' scene is this object: they agree

    def move_camera(self, **changes) -> None:
        """Change eye, look_at or fov (the image size is fixed for a session)."""
        cam = _replaced(self._scene.camera, changes, "camera")
        if (cam.width, cam.height) != (self._scene.camera.width, self._scene.camera.height):
            raise SeamirrorError("a session's image size is fixed; start a new session")
        cam.validate()
        self._scene.camera = cam

    def set_time(self, t: float) -> None:
        """The default time of :meth:`frame`, seconds of wave animation."""
        self._scene.render.time = check_time(t)

    def set_render(self, **changes) -> None:
        """Change render settings (debug_view, time, merged, grid, samples, pipeline)."""
        settings = _replaced(self._scene.render, changes, "render")
        settings.validate()
        old = self._scene.render
        self._scene.render = settings
        if settings.samples != old.samples:  # the framebuffers depend on it
            self._rebuild_pipeline(self._scene.render.pipeline)
        elif settings.pipeline != old.pipeline:
            self._scene.render.pipeline = old.pipeline
            self.set_pipeline(settings.pipeline)

    def set_scene(self, scene: Scene, prepared: PreparedPipeline | None = None) -> None:
        """Render ``scene`` (copied, validated, same image size) from now on, rebuilding only
        what its changes reach: a new sun, sky or sea rebuilds the inputs (the cached builders
        reuse the part that did not change) and the pipeline; new render settings rebuild the
        pipeline; camera and time are free. ``prepared`` (from :func:`prepare_pipeline` on any
        thread) supplies the slow part."""
        if not isinstance(scene, Scene):
            raise SeamirrorError(f"set_scene needs a seamirror.Scene, not {scene!r}")
        new = copy.deepcopy(scene).validate()
        old = self._scene
        if (new.camera.width, new.camera.height) != (old.camera.width, old.camera.height):
            raise SeamirrorError("a session's image size is fixed; start a new session")
        same_inputs = (new.sun, new.sky, new.sea) == (old.sun, old.sky, old.sea)
        if not (same_inputs and _pipeline_settings(new) == _pipeline_settings(old)):
            if prepared is None or prepared.key != pipeline_key(new):
                prepared = prepare_pipeline(new, self.inputs if same_inputs else None)
            pipeline = pipeline_class(new.render.pipeline)(self.ctx, prepared.inputs,
                                                           **prepared.kwargs)
            self.pipeline.release()
            self.pipeline, self.inputs = pipeline, prepared.inputs
        self._scene = new

    def set_sun(self, **changes) -> None:
        self._set_part("sun", changes)

    def set_sky(self, **changes) -> None:
        self._set_part("sky", changes)

    def set_sea(self, **changes) -> None:
        self._set_part("sea", changes)

    def _set_part(self, name: str, changes: dict) -> None:
        scene = copy.deepcopy(self._scene)
        setattr(scene, name, _replaced(getattr(scene, name), changes, name))
        self.set_scene(scene)

    def _rebuild_pipeline(self, name: str) -> None:
        new = pipeline_class(name)(self.ctx, self.inputs)
        self.pipeline.release()
        self.pipeline = new

    def _view(self, t: float | None, debug_view: str | None) -> tuple[float, str | None]:
        settings = self._scene.render
        t = settings.time if t is None else check_time(t)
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
        return self.pipeline.draw(self._scene.camera, t, view, **options)

    def frame_linear(self, t: float | None = None, *,
                     debug_view: str | None = None) -> np.ndarray:
        """(H, W, 3) float32 linear radiance before exposure and tone mapping (HDR pipelines)."""
        t, view = self._view(t, debug_view)
        return self.pipeline.draw_linear(self._scene.camera, t, view)

    def close(self) -> None:
        self.pipeline.release()

    def __enter__(self) -> Session:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _replaced(part, changes: dict, name: str):
    """``dataclasses.replace`` with an unknown field a one-line error, not a TypeError."""
    names = {f.name for f in dataclasses.fields(part)}
    unknown = sorted(set(changes) - names)
    if unknown:
        raise SeamirrorError(f"{name} has no field {unknown[0]!r} (fields: "
                             f"{', '.join(sorted(names))})")
    return dataclasses.replace(part, **changes)


def render(scene: Scene | None = None) -> np.ndarray:
    """Render one still: an (H, W, 3) uint8 array (sRGB-looking display values, row 0 on top)."""
    with Session(scene if scene is not None else Scene()) as session:  # copies and validates
        return np.ascontiguousarray(session.frame()[..., :3])
