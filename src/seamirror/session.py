"""From a scene to pixels: a ``Session`` builds the scene's inputs once (``inputs``), then
renders frames with one pipeline.

A ``Session`` keeps its GL objects between frames (animation, benchmarks, the viewer): moving the
eye or advancing time never rebuilds the environment map.
"""

from __future__ import annotations

import copy
import dataclasses
import os
import sys
import threading
from typing import TYPE_CHECKING

import moderngl
import numpy as np

from .errors import SeamirrorError
from .fieldcheck import check_time
from .gl import context as gl_context
from .gl.context import get_context
from .gl.limits import check_frame_fits
from .inputs import (
    PreparedPipeline,
    build_inputs,
    pipeline_key,
    pipeline_settings,
    prepare_pipeline,
)
from .pipelines import registry
from .pipelines.base import Pipeline
from .polar.envmap import PolarEnvMap
from .query import SurfaceQuery
from .ride import lift_message, place
from .scene import Camera, Scene
from .waves.model import WaveModel

if TYPE_CHECKING:
    import moderngl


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
        self._closed = True  # until the pipeline exists: close() has nothing to release
        if not isinstance(scene, Scene):
            raise SeamirrorError(f"a Session needs a seamirror.Scene, not {scene!r}")
        self._scene = registry.validate(copy.deepcopy(scene))
        self.ctx = ctx or get_context()
        render = self._scene.render
        check_frame_fits(
            self.ctx,
            self._scene.camera.width,
            self._scene.camera.height,
            render.pipeline,
            render.samples,
        )  # before the maps are built
        # a GL context is current in one thread: the session draws in the thread that made it
        self._thread = threading.get_ident()
        self._pid = os.getpid()
        self.inputs = build_inputs(self._scene)
        self.pipeline: Pipeline = self._new_pipeline(self._scene.render.pipeline)
        self._queries: dict = {}  # surface queries, per wave model and surface kind
        self._said_lift = False  # the clearance rule's one line is said once a session
        self._closed = False
        self._drawn: tuple[Camera, float] | None = None  # the last frame's camera and time

    def _usable(self) -> None:
        """Refuse, with the reason, a call the session cannot serve."""
        if self._closed:
            raise SeamirrorError("this Session is closed; make a new one")
        if os.getpid() != self._pid:
            raise SeamirrorError(
                f"this Session was made in process {self._pid}, before a fork; "
                "a forked child cannot draw with its parent's OpenGL context "
                "(start workers with multiprocessing's 'spawn' method)"
            )
        if threading.get_ident() != self._thread:
            raise SeamirrorError(
                "this Session was made in another thread; its OpenGL context "
                "is current there only: make a Session in each thread that "
                "renders"
            )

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
        self._usable()
        if name == self.pipeline.name:
            return
        new = self._new_pipeline(name)
        self.pipeline.release()
        self.pipeline = new
        self._scene.render.pipeline = name  # the inputs' scene is this object: they agree
        self._drawn = None

    def move_camera(self, **changes) -> None:
        """Change eye, look_at or fov (the image size is fixed for a session)."""
        self._usable()
        cam = _replaced(self._scene.camera, changes, "camera")
        if (cam.width, cam.height) != (self._scene.camera.width, self._scene.camera.height):
            raise SeamirrorError("a session's image size is fixed; start a new session")
        cam.validate()
        self._scene.camera = cam

    def set_time(self, t: float) -> None:
        """The default time of :meth:`frame`, seconds of wave animation."""
        self._usable()
        self._scene.render.time = check_time(t)

    def set_render(self, **changes) -> None:
        """Change render settings (debug_view, time, merged, grid, samples, spp, sparkles,
        pipeline)."""
        self._usable()
        settings = _replaced(self._scene.render, changes, "render")
        settings.validate()
        registry.check_render(settings)
        old = self._scene.render
        old_settings = pipeline_settings(self._scene)
        self._scene.render = settings
        if settings.pipeline != old.pipeline:
            self._scene.render.pipeline = old.pipeline
            self.set_pipeline(settings.pipeline)
        elif pipeline_settings(self._scene) != old_settings:  # e.g. samples: new framebuffers
            self._rebuild_pipeline(settings.pipeline)

    def set_scene(self, scene: Scene, prepared: PreparedPipeline | None = None) -> None:
        """Render ``scene`` (copied, validated, same image size) from now on, rebuilding only
        what its changes reach: a new sun, sky or sea rebuilds the inputs (the cached builders
        reuse the part that did not change) and the pipeline; new render settings rebuild the
        pipeline; camera and time are free. ``prepared`` (from :func:`prepare_pipeline` on any
        thread) supplies the slow part."""
        self._usable()
        if not isinstance(scene, Scene):
            raise SeamirrorError(f"set_scene needs a seamirror.Scene, not {scene!r}")
        new = registry.validate(copy.deepcopy(scene))
        old = self._scene
        if (new.camera.width, new.camera.height) != (old.camera.width, old.camera.height):
            raise SeamirrorError("a session's image size is fixed; start a new session")
        same_inputs = (new.sun, new.sky, new.sea) == (old.sun, old.sky, old.sea)
        if not (same_inputs and pipeline_settings(new) == pipeline_settings(old)):
            if prepared is None or prepared.key != pipeline_key(new):
                prepared = prepare_pipeline(new, self.inputs if same_inputs else None)
            pipeline = self._new_pipeline(new.render.pipeline, prepared, new.render.samples)
            _adopt(pipeline, self.pipeline)
            self.pipeline.release()
            self.pipeline, self.inputs = pipeline, prepared.inputs
            self._drawn = None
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

    def _new_pipeline(
        self, name: str, prepared: PreparedPipeline | None = None, samples: int | None = None
    ) -> Pipeline:
        """Pipeline ``name`` for the session's inputs (``prepared``: with its CPU part done); a
        size the GL cannot hold is one line (checked first, and a driver's refusal of a
        framebuffer still becomes one)."""

        cam = self._scene.camera
        samples = self._scene.render.samples if samples is None else samples
        check_frame_fits(self.ctx, cam.width, cam.height, name, samples)
        try:
            if prepared is None:
                return registry.get(name)(self.ctx, self.inputs)
            return registry.get(name)(self.ctx, prepared.inputs, prepared=prepared.prepared)
        except moderngl.Error as exc:
            reason = (str(exc).strip().splitlines() or ["GL error"])[0]
            if "framebuffer" in reason or "out of memory" in reason.lower():
                raise SeamirrorError(
                    f"the GL driver cannot make the {name} pipeline's "
                    f"{cam.width}x{cam.height} buffers ({reason}); use a "
                    "smaller --size"
                ) from None
            raise

    def _rebuild_pipeline(self, name: str) -> None:
        new = self._new_pipeline(name)
        _adopt(new, self.pipeline)
        self.pipeline.release()
        self.pipeline = new
        self._drawn = None

    def _view(self, t: float | None, debug_view: str | None) -> tuple[float, str | None]:
        self._usable()
        settings = self._scene.render
        t = settings.time if t is None else check_time(t)
        view = debug_view if debug_view is not None else settings.debug_view
        if view is not None and view not in self.pipeline.debug_views:
            views = self.pipeline.debug_views
            have = f"'s debug views are {', '.join(views)}" if views else " has no debug views"
            raise SeamirrorError(f"the {self.pipeline.name} pipeline{have}, not {view!r}")
        return t, view

    def frame(
        self, t: float | None = None, *, debug_view: str | None = None, **options
    ) -> np.ndarray:
        """(H, W, 4) uint8 display pixels at time t (default: the scene's time).

        ``options`` go to the pipeline (classic: ``last_pass``, ``sky``, ``merged``)."""
        t, view = self._view(t, debug_view)
        cam = self.frame_camera(t)
        self._drawn = (copy.deepcopy(cam), t)
        return self.pipeline.draw(cam, t, view, **options)

    def frame_to_framebuffer(
        self, t: float | None = None, *, debug_view: str | None = None
    ) -> moderngl.Framebuffer:
        """:meth:`frame` without reading the pixels back, for pipelines that declare ``blits``:
        the framebuffer that holds the image (the viewer blits it to its window)."""
        t, view = self._view(t, debug_view)
        cam = self.frame_camera(t)
        self._drawn = (copy.deepcopy(cam), t)
        return self.pipeline.draw_to_framebuffer(cam, t, view)

    def frame_linear(self, t: float | None = None, *, debug_view: str | None = None) -> np.ndarray:
        """(H, W, 3) float32 linear radiance before exposure and tone mapping (HDR pipelines)."""
        t, view = self._view(t, debug_view)
        cam = self.frame_camera(t)
        self._drawn = (copy.deepcopy(cam), t)
        return self.pipeline.draw_linear(cam, t, view)

    def surface_at(self, x, y, t: float | None = None, surface: str | None = None):
        """Where the sea's surface is above points (x, y) (arrays) at time t (default: the
        scene's): a ``query.SurfaceState``. ``surface``: "mesh" (what the modern pipeline's
        mesh draws), "reference" (every mode, choppy; what the reference traces) or "geometry"
        (the choppy cascades the CPU-mesh pipelines draw); by default the one this session's
        pipeline draws."""
        t = self._scene.render.time if t is None else check_time(t)
        return self._surface_query(surface).at(x, y, t)

    def _surface_query(self, surface: str | None = None):

        kind = surface or self.pipeline.surface  # declared by the pipeline
        key = (id(self.inputs.waves), kind)
        cached = self._queries.get(key)
        if cached is None:
            self._queries = {k: v for k, v in self._queries.items() if k[0] == key[0]}
            cached = SurfaceQuery(self.inputs.waves, kind)  # type: ignore[arg-type]
            self._queries[key] = cached
        return cached

    def frame_camera(self, t: float | None = None) -> Camera:
        """The camera a frame at time t is drawn from: the scene's, riding its buoy if
        ``[camera] ride = "buoy"``, and kept ``clearance_m`` above the surface under the eye
        (said once on stderr the first time the waves make it move the eye)."""

        t = self._scene.render.time if t is None else check_time(t)
        cam = self._scene.camera
        waves = self.inputs.waves
        if cam.ride == "fixed" and (waves is None or getattr(waves, "flat", False)):
            return cam  # a calm mirror: no wave to keep clear of
        placed = place(cam, self._surface_query(), t)
        if placed.lifted_m > 0.0 and not self._said_lift:
            self._said_lift = True
            print(lift_message(cam, placed, t), file=sys.stderr)
        return placed.camera

    def sea_distance(self, t: float | None = None) -> np.ndarray:
        """(H, W) float32 metres from the eye to the sea along each pixel's centre ray at time
        t, from the pipeline's own distance buffer (0 where the pixel is sky): the exact
        sea/sky mask is ``sea_distance() > 0``. Reuses the last frame when it was drawn for the
        same camera and time, else draws one."""
        get = getattr(self.pipeline, "sea_distance", None)
        if get is None:
            raise SeamirrorError(
                f"the {self.pipeline.name} pipeline keeps no distance buffer (the modern one does)"
            )
        t, _ = self._view(t, None)
        cam = self.frame_camera(t)
        if self._drawn != (cam, t):
            self.frame(t, debug_view="fresnel")
        return get(cam)

    def close(self) -> None:
        """Release the session's GL objects; closing again does nothing."""
        if self._closed:
            return
        self._closed = True
        if os.getpid() != self._pid:
            return  # a forked child: the GL objects are the parent's (touching them hangs)

        self.pipeline.release()
        gl_context.return_freed_memory()  # looked up at call time (tests replace it)

    def __enter__(self) -> Session:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _adopt(new: Pipeline, old: Pipeline) -> None:
    """Let ``new`` take over GL objects of ``old`` that it can use (its compiled programs),
    where the pipeline knows how (``adopt``); ``old`` is released next."""
    adopt = getattr(new, "adopt", None)
    if adopt is not None:
        adopt(old)


def _replaced(part, changes: dict, name: str):
    """``dataclasses.replace`` with an unknown field a one-line error, not a TypeError."""
    names = {f.name for f in dataclasses.fields(part)}
    unknown = sorted(set(changes) - names)
    if unknown:
        raise SeamirrorError(
            f"{name} has no field {unknown[0]!r} (fields: {', '.join(sorted(names))})"
        )
    return dataclasses.replace(part, **changes)


def render(scene: Scene | None = None) -> np.ndarray:
    """Render one still: an (H, W, 3) uint8 array (sRGB-looking display values, row 0 on top)."""
    with Session(scene if scene is not None else Scene()) as session:  # copies and validates
        return np.ascontiguousarray(session.frame()[..., :3])
