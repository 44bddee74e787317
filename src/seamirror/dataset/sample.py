"""One sample, rendered: the files of sample i (image, record, maps) as bytes, from (seed, i).

The same function runs in every engine's workers; a ``SampleRenderer`` holds one ``Session``
per image size and switches it to each sample's scene (the inputs' caches reuse what did not
change). The per-pixel maps come from the renderer's own buffers and debug views, never from
the image: the distance buffer of the sea pass (mask, distance), the linear ``sun`` view (the
sun's reflected radiance: glint), the ``normal`` view, and ``foam`` where a pipeline has one.
"""

from __future__ import annotations

import dataclasses
import io
import json
import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import SeamirrorError
from ..output import write_exr
from ..pipelines import registry
from ..scene import Scene
from ..scene_file import scene_to_dict
from ..session import Session
from .config import DatasetConfig
from .draw import draw_scene
from .labels import geometry_labels

MAPS = ("mask", "glint", "distance", "normal", "foam")
# the debug view each map needs (mask and distance read the distance buffer of the final frame)
MAP_VIEWS = {"glint": "sun", "normal": "normal", "foam": "foam"}
RECORD_VERSION = 1
# zlib level of the PNGs: 3 encodes a 640x360 sea in ~13 ms against ~30 ms at PIL's default
# 6, for files ~18 % larger (the pixels are the same: PNG is lossless)
PNG_LEVEL = 3


@dataclass(frozen=True)
class Options:
    """What every sample of a dataset carries besides its scene."""

    seed: int
    maps: tuple[str, ...] = ()
    linear: bool = False

    def to_dict(self) -> dict:
        return {"seed": self.seed, "maps": list(self.maps), "linear": self.linear}


def parse_maps(text: str | None) -> tuple[str, ...]:
    """``--maps mask,glint,...`` as a tuple in MAPS order (each at most once)."""
    if not text:
        return ()
    names = [m.strip() for m in text.split(",") if m.strip()]
    for m in names:
        if m not in MAPS:
            raise SeamirrorError(f"--maps takes {', '.join(MAPS)}, not {m!r}")
    return tuple(m for m in MAPS if m in names)


def check_maps(pipelines: list[str], maps: tuple[str, ...]) -> None:
    """Every pipeline the config can draw must make every map asked for (before rendering)."""
    for name in pipelines:
        cls = registry.get(name)
        for m in maps:
            view = MAP_VIEWS.get(m)
            if view is not None and view not in cls.debug_views:
                what = f"no {view!r} view"
                raise SeamirrorError(
                    f"--maps {m}: the {name} pipeline has {what} (its debug "
                    f"views: {', '.join(cls.debug_views) or 'none'})"
                )
            if m in ("mask", "distance") and not hasattr(cls, "sea_distance"):
                raise SeamirrorError(
                    f"--maps {m}: the {name} pipeline keeps no distance "
                    "buffer (the modern one does)"
                )


def sample_key(index: int) -> str:
    return f"{index:09d}"


def png_bytes(image: np.ndarray) -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(image)).save(buf, format="PNG", compress_level=PNG_LEVEL)
    return buf.getvalue()


def exr_bytes(image: np.ndarray, channels: tuple[str, ...], folder: Path) -> bytes:

    path = folder / "map.exr"
    write_exr(path, image, channels)
    data = path.read_bytes()
    path.unlink()
    return data


def _json_bytes(record: dict) -> bytes:
    return (
        json.dumps(record, sort_keys=True, separators=(",", ":"), allow_nan=False) + "\n"
    ).encode()


class SampleRenderer:
    """Renders samples of one dataset in this process (one GL context, one session a size)."""

    def __init__(self, config: DatasetConfig, options: Options) -> None:
        self.config, self.options = config, options
        self._sessions: dict = {}
        self._tmp = tempfile.TemporaryDirectory(prefix="seamirror-dataset-")

    def _session(self, scene: Scene):

        size = (scene.camera.width, scene.camera.height)
        session = self._sessions.get(size)
        if session is None:
            session = self._sessions[size] = Session(scene)
        else:
            session.set_scene(scene)
        return session

    def render(self, index: int) -> dict[str, bytes]:
        """The files of sample ``index``: {extension: bytes}, e.g. "png", "json", "mask.png"."""
        opts = self.options
        scene = draw_scene(self.config, opts.seed, index)
        session = self._session(scene)
        views = session.pipeline.debug_views
        files: dict[str, bytes] = {}
        image = np.ascontiguousarray(session.frame()[..., :3])
        drawn = session.frame_camera()  # the eye as drawn: kept clear of the waves under it
        if drawn != scene.camera:
            scene = dataclasses.replace(scene, camera=drawn)
        files["png"] = png_bytes(image)
        folder = Path(self._tmp.name)
        distance = None
        if hasattr(session.pipeline, "sea_distance"):
            # of the frame just drawn; every map and label below reuses it (a debug view drawn
            # for the same camera and time leaves the same distances)
            distance = session.sea_distance()
        sea = None if distance is None else distance > 0.0
        if sea is not None and "mask" in opts.maps:
            files["mask.png"] = png_bytes(np.where(sea, 255, 0).astype(np.uint8))
        if distance is not None and "distance" in opts.maps:
            files["distance.exr"] = exr_bytes(distance, ("Z",), folder)
        if opts.linear:
            files["exr"] = exr_bytes(session.frame_linear(), ("R", "G", "B"), folder)
        threshold = self.config.labels["glint_threshold"]
        if "glint" in opts.maps:
            sun = session.frame_linear(debug_view="sun")  # reflected sun radiance, linear
            glint = sun.max(axis=-1) * session.inputs.exposure >= threshold
            if sea is not None:
                glint &= sea
            files["glint.png"] = png_bytes(np.where(glint, 255, 0).astype(np.uint8))
        if "normal" in opts.maps:
            encoded = session.frame_linear(debug_view="normal")  # N * 0.5 + 0.5 on the sea
            normal = encoded * 2.0 - 1.0
            assert sea is not None  # check_maps: a pipeline with a normal view keeps distances
            normal[~sea] = 0.0
            files["normal.exr"] = exr_bytes(normal, ("X", "Y", "Z"), folder)
        whitecap = None
        if "foam" in views and sea is not None:  # the mean over the view's sea pixels
            if "foam" not in opts.maps and not getattr(session.pipeline, "whitecaps", True):
                # no whitecaps drawn: the view's every sea pixel is exactly 0 (no need to
                # draw and read back a float frame to learn it)
                whitecap = 0.0
            else:
                foam = session.frame_linear(debug_view="foam")[..., 0]  # coverage in [0, 1]
                whitecap = float(foam[sea].mean()) if sea.any() else 0.0
                if "foam" in opts.maps:
                    files["foam.exr"] = exr_bytes(foam, ("Y",), folder)
        record = self.record(index, scene, session, whitecap)
        files["json"] = _json_bytes(record)
        return files

    def record(self, index: int, scene: Scene, session, whitecap: float | None) -> dict:
        waves = session.waves
        spectrum = getattr(waves, "spectrum", None)
        hs = spectrum.hs() if spectrum is not None else 0.0
        mss = float(getattr(waves, "mss_total", 0.0)) if spectrum is not None else 0.0
        ev = session.inputs.ev100
        return {
            "version": RECORD_VERSION,
            "key": sample_key(index),
            "index": index,
            "seed": self.options.seed,
            "scene": scene_to_dict(scene),
            **geometry_labels(scene),
            "ev100": None if ev is None or not math.isfinite(ev) else float(ev),
            "wind": {
                "speed_m_s": float(scene.sea.wind_speed),
                "from_deg": float(scene.sea.wind_direction_deg),
                "calm": bool(scene.sea.calm),
            },
            "hs_m": float(hs),
            "mss": mss,
            "whitecap_fraction": whitecap,
            "glint_threshold": self.config.labels["glint_threshold"],
            "maps": list(self.options.maps),
        }

    def close(self) -> None:
        for s in self._sessions.values():
            s.close()
        self._sessions.clear()
        self._tmp.cleanup()
