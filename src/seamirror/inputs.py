"""The scene's view-independent inputs, built once and shared by every pipeline of a session:
the polar map (the user's file or the built-in sky, cached per sun and sky), the wave model
(cached per sea), the exposure, and what a pipeline prepares off the GL thread.
"""

from __future__ import annotations

import dataclasses
import functools

from .exposure import meter, multiplier
from .fieldcheck import check_exposure
from .pipelines import registry
from .pipelines.base import SceneInputs
from .polar.envmap import PolarEnvMap
from .scene import Scene, Sea
from .sea.frame import unresolved_mss
from .sky.environment import eye_sky, scene_environment
from .waves.model import WaveModel
from .waves.ocean import OceanWaves


def build_environment(scene: Scene) -> PolarEnvMap:
    """The scene's polar map: the user's file, or the built-in physical sky."""
    return scene_environment(scene.sun, scene.sky)


def build_waves(scene: Scene) -> WaveModel | None:
    """The wind sea of the scene (None for a calm, flat mirror)."""
    if scene.sea.calm:
        return None
    sea = scene.sea
    return _ocean(
        sea.wind_speed,
        sea.wind_direction_deg,
        sea.seed,
        sea.period_s,
        sea.depth_m,
        sea.fetch_km,
        tuple(sea.swell),
    )


@functools.lru_cache(maxsize=4)
def _ocean(
    wind_speed: float,
    wind_direction_deg: float,
    seed: int,
    period_s: float | None = None,
    depth_m: float | None = None,
    fetch_km: float | None = None,
    swell: tuple = (),
) -> WaveModel:
    # building the spectrum's lattice takes ~0.3 s; a model is immutable apart from its
    # per-time caches, so sessions of the same sea share one
    return OceanWaves.from_sea(
        Sea(
            wind_speed=wind_speed,
            wind_direction_deg=wind_direction_deg,
            seed=seed,
            depth_m=depth_m,
            fetch_km=fetch_km,
            swell=swell,
        ),
        period=period_s,
    )


def scene_exposure(scene: Scene, env: PolarEnvMap) -> float:
    """The scene's EV100: its fixed value, or metered from its camera's view of ``env``."""
    value = check_exposure(scene.sky.exposure)
    if value == "auto":
        # (the meter models the water as water_albedo x the sky, also for case-1 water: the
        # same exposure as before for every pipeline); the sky seen directly from the eye's
        # height, as the pipelines draw it (None at 10 m or lower: the map's)
        sky = eye_sky(scene.sun, scene.sky, scene.camera.eye[2])
        return meter(env, scene.camera, scene.sea.water_albedo, sky=sky)
    return float(value)


def build_inputs(scene: Scene) -> SceneInputs:
    """The view-independent inputs every pipeline of ``scene`` shares (auto exposure is
    metered once, from the scene's camera)."""
    env = build_environment(scene)
    ev = scene_exposure(scene, env)
    return SceneInputs(
        scene=scene,
        env=env,
        waves=build_waves(scene),
        sun_direction=env.sun_direction,
        # the built-in sky, and an HDR map whose sun was taken out of its texels
        sun_disc=env.sun_radiance is not None and env.sun_direction is not None,
        sun_radiance=env.sun_radiance,
        exposure=multiplier(ev),
        ev100=ev,
        disc_radius=env.disc_radius,
        disc_lit_from=env.disc_lit_from,
    )


@dataclasses.dataclass(frozen=True)
class PreparedPipeline:
    """Everything but the GL objects of a pipeline for a scene (see :func:`prepare_pipeline`)."""

    key: tuple  # pipeline_key of the scene it was made for
    inputs: SceneInputs
    prepared: object  # what the pipeline's prepare returned (None: nothing to prepare)


def pipeline_settings(scene: Scene) -> tuple:
    """What a pipeline object is built from, apart from the inputs: its name, the grid, the
    image size and the render settings it declares as its own options. The time, the debug
    view and the camera (other than its size) change per frame and rebuild nothing."""
    r = scene.render
    own = tuple(getattr(r, o.field) for o in registry.get(r.pipeline).options)
    return (r.pipeline, tuple(r.grid), scene.camera.width, scene.camera.height, own)


def pipeline_key(scene: Scene) -> tuple:
    """What a prepared pipeline depends on: the sun, sky, sea and pipeline settings."""
    return (scene.sun, scene.sky, scene.sea, pipeline_settings(scene))


def prepare_pipeline(scene: Scene, inputs: SceneInputs | None = None) -> PreparedPipeline:
    """The CPU work of (re)building ``scene``'s pipeline, without GL: safe on a worker thread.
    ``inputs`` reuses inputs already built for the same sun, sky and sea."""
    scene = registry.validate(scene)
    base = inputs if inputs is not None else build_inputs(scene)
    base = dataclasses.replace(base, scene=scene)  # the pipeline reads its settings from here
    prepared = registry.get(scene.render.pipeline).prepare(base)
    return PreparedPipeline(pipeline_key(scene), base, prepared)


def sea_mss(sea: Sea) -> float:
    """:func:`unresolved_mss` of a scene's sea."""
    return unresolved_mss(build_waves(Scene(sea=sea)))
