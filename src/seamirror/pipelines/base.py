"""What every pipeline receives, and the base class that declares what it offers.

The session builds the scene's shared inputs once (the linear polar map, the wave model, the
sun) and hands them to a pipeline; the pipeline builds its own GL objects from them, draws
frames for any camera and time, and releases what it made. Moving the eye never rebuilds the
inputs: a pipeline that needs an eye-dependent texture (the sphere map) rebuilds it itself.
"""

from __future__ import annotations

import dataclasses
import inspect
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from ..constants import OPTICS
from ..errors import SeamirrorError
from ..polar.envmap import PolarEnvMap
from ..query import SURFACES
from ..scene import Camera, RenderSettings, Scene
from ..shading.disc import disc_colour, sky_behind
from ..waves.model import WaveModel
from .registry import register

if TYPE_CHECKING:  # only the signatures name GL types: declaring a pipeline needs no GL
    import moderngl


@dataclass(frozen=True)
class SceneInputs:
    """The scene's view-independent inputs, shared read-only by every pipeline of a session."""

    scene: Scene  # the validated scene the inputs were built from
    env: PolarEnvMap  # linear HDR polar map (radiance read-only), map 1.0 = 20 kcd/m^2
    waves: WaveModel | None  # None: a calm, flat mirror
    sun_direction: np.ndarray | None  # unit vector to the sun, or None (no sun in the map)
    sun_disc: bool  # True: the sun is not in the map's texels; a pipeline draws it analytically
    # (3,) linear mean radiance of that analytic disc, map units (before any dimming by the
    # part below the horizon); None when unknown or when the disc is in the texels
    sun_radiance: np.ndarray | None
    exposure: float  # linear multiplier applied before the tone curve (exposure.multiplier)
    ev100: float | None = None  # the EV100 that multiplier stands for (fixed or metered)
    # angular radius (radians) of the analytic disc: None = the sun's; at night the
    # atmosphere sky's disc is the moon's
    disc_radius: float | None = None
    # the moon's phase: unit direction toward the sun that lights the disc (None: fully lit)
    disc_lit_from: np.ndarray | None = None


@dataclass(frozen=True)
class Option:
    """A render setting a pipeline reads as its own (a field of ``scene.RenderSettings``),
    offered by the command line as ``flag``; ``argparse`` holds the rest of its
    ``add_argument`` keywords (``type``, ``choices``, ``metavar``, or ``action``/``const``)."""

    field: str  # the RenderSettings field; the CLI leaves it alone unless the flag is given
    flag: str  # e.g. "--spp"
    help: str
    argparse: Mapping[str, Any] = dataclasses.field(default_factory=dict)


class Pipeline:
    """One way of rendering the sea: subclass it with a name to add a pipeline.

    ``class Toy(Pipeline, name="toy")`` registers the class (``registry``); its docstring is
    its documentation, the first line the summary ``--help`` shows. What a pipeline can do is
    declared in the class attributes below, never probed: the command line, ``bench``,
    ``compare`` and the viewer read them. ``__init__`` builds the GL objects from the session's
    shared inputs; ``draw`` gives display pixels, ``draw_linear`` (``hdr`` pipelines) the linear
    image before exposure and tone mapping; ``release`` frees what ``__init__`` made.
    """

    name: ClassVar[str]  # set from the class keyword: the --pipeline and scene-file name
    summary: ClassVar[str]  # the docstring's first line
    realtime: ClassVar[bool] = True  # frames live: bench times it, the viewer's P cycles to it
    hdr: ClassVar[bool] = False  # True: draw_linear gives linear radiance (EXR output)
    ground_truth: ClassVar[bool] = False  # True: compare measures every other pipeline by it
    debug_views: ClassVar[tuple[str, ...]] = ()  # the --debug-view names this pipeline draws
    options: ClassVar[tuple[Option, ...]] = ()  # the render settings it reads as its own
    # True: ``draw_to_framebuffer`` draws without reading the pixels back and returns the
    # single-sample RGBA8 framebuffer holding the display image (``framebuffer``); the viewer
    # then blits it to its window (no readback, no upload)
    blits: ClassVar[bool] = False
    # the sea surface it draws (one of query.SURFACES): what a riding camera keeps the eye
    # above and what Session.surface_at answers by default; "reference": every wave
    surface: ClassVar[str] = "reference"

    def __init_subclass__(cls, name: str | None = None, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if name is None:  # an intermediate base: not a pipeline of its own
            return
        _check_declaration(cls, name)
        cls.name = name
        cls.summary = inspect.cleandoc(cls.__doc__ or "").split("\n", 1)[0]
        register(cls)

    @staticmethod
    def prepare(inputs: SceneInputs) -> Any:
        """The CPU half of construction: no GL, thread-safe (the viewer runs it on a worker
        thread while the window keeps drawing); ``__init__(ctx, inputs, prepared=that)``
        then skips it. None: nothing to prepare."""
        return None

    def __init__(self, ctx: moderngl.Context, inputs: SceneInputs, prepared: Any = None) -> None:
        raise NotImplementedError

    def draw(
        self, camera: Camera, t: float, debug_view: str | None = None, **options: Any
    ) -> np.ndarray:
        """(H, W, 4) uint8, row 0 at the top; ``options`` are the pipeline's own drawing
        options (classic: ``last_pass``, ``sky``, ``merged``); refuse the others with
        :meth:`refuse_options`."""
        raise NotImplementedError

    def refuse_options(self, options: Mapping[str, Any]) -> None:
        """One line naming drawing options this pipeline does not take (none: nothing)."""
        if options:
            raise SeamirrorError(
                f"the {self.name} pipeline takes no drawing option {', '.join(sorted(options))}"
            )

    def draw_linear(self, camera: Camera, t: float, debug_view: str | None = None) -> np.ndarray:
        """(H, W, 3) float32 linear radiance (map units), row 0 at the top (``hdr`` only)."""
        raise SeamirrorError(
            f"the {self.name} pipeline is 8-bit and has no linear image; "
            "use a PNG output, or an HDR pipeline for EXR"
        )

    @property
    def framebuffer(self) -> moderngl.Framebuffer:
        """The framebuffer holding the last ``draw`` (``blits`` pipelines only)."""
        raise SeamirrorError(f"the {self.name} pipeline exposes no framebuffer")

    def draw_to_framebuffer(
        self, camera: Camera, t: float, debug_view: str | None = None
    ) -> moderngl.Framebuffer:
        """``draw`` without the readback: the image stays in :attr:`framebuffer`, returned
        (``blits`` pipelines only)."""
        raise SeamirrorError(f"the {self.name} pipeline exposes no framebuffer")

    def release(self) -> None:
        raise NotImplementedError


class GroundTruth(Pipeline):
    """What ``compare`` needs of the pipeline it measures the others by (``ground_truth``):
    its radiance and the sun's reflection alone, traced with a progress bar of its own."""

    ground_truth = True
    realtime = False
    hdr = True
    quiet: bool  # True: no progress bar of its own even on a terminal
    seed: int  # the sample pattern: a new seed gives independent samples

    def trace(
        self, camera: Camera, t: float, progress: Any = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """(radiance, sun's reflection alone), (H, W, 3) float32 linear, rows from the top;
        ``progress`` (anything with ``advance()``) replaces the pipeline's own bar."""
        raise NotImplementedError


NAME = re.compile(r"[a-z][a-z0-9_-]*\Z")


def _check_declaration(cls: type[Pipeline], name: str) -> None:
    """A pipeline's declaration is checked when its class is defined: a mistake there is the
    author's, found at once, not a user's at render time."""
    where = f"{cls.__module__}.{cls.__qualname__}"
    if not isinstance(name, str) or not NAME.match(name):
        raise TypeError(
            f"{where}: a pipeline name is lower case letters, digits, - and _, not {name!r}"
        )
    if not inspect.cleandoc(cls.__doc__ or ""):
        raise TypeError(f"{where}: a pipeline needs a docstring (its documentation)")
    for flag in ("realtime", "hdr", "ground_truth", "blits"):
        if not isinstance(getattr(cls, flag), bool):
            raise TypeError(f"{where}.{flag} must be True or False")
    if cls.surface not in SURFACES:
        raise TypeError(
            f"{where}.surface must be one of {', '.join(SURFACES)}, not {cls.surface!r}"
        )
    views = cls.debug_views
    if not (isinstance(views, tuple) and all(isinstance(v, str) and v for v in views)):
        raise TypeError(f"{where}.debug_views must be a tuple of names, not {views!r}")
    fields = {f.name for f in dataclasses.fields(RenderSettings)}
    for opt in cls.options:
        if not isinstance(opt, Option) or opt.field not in fields:
            raise TypeError(
                f"{where}.options: each is an Option of a RenderSettings field "
                f"({', '.join(sorted(fields))}), not {opt!r}"
            )
    if not isinstance(cls.__dict__.get("prepare", staticmethod(Pipeline.prepare)), staticmethod):
        raise TypeError(f"{where}.prepare must be a staticmethod (it runs without the object)")
    for method in ("__init__", "draw", "release"):
        if getattr(cls, method) is getattr(Pipeline, method):
            raise TypeError(f"{where} must define {method}")
    if cls.hdr and cls.draw_linear is Pipeline.draw_linear:
        raise TypeError(f"{where} declares hdr = True and must define draw_linear")
    if cls.blits and (
        cls.framebuffer is Pipeline.framebuffer
        or cls.draw_to_framebuffer is Pipeline.draw_to_framebuffer
    ):
        raise TypeError(
            f"{where} declares blits = True and must define framebuffer and draw_to_framebuffer"
        )


def sky_disc(inputs: SceneInputs) -> tuple | None:
    """The analytic disc the 8-bit pipelines draw in their sky pass, or None: (direction, angular
    radius, display colour, direction to the sun lighting a moon's phase or None, how much of
    the sky behind it shows: ``shading.disc.sky_behind``)."""
    if not inputs.sun_disc or inputs.sun_direction is None:
        return None
    radius = inputs.disc_radius or OPTICS.sun_radius_rad
    colour = disc_colour(inputs.sun_radiance, inputs.exposure)  # its hue kept
    env = inputs.env
    behind = sky_behind(inputs.sun_radiance, env.radiance, inputs.sun_direction, env.k)
    return (inputs.sun_direction, radius, colour, inputs.disc_lit_from, behind)
