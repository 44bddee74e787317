"""Writing files atomically: a temporary name in the same folder, then a rename.

Nothing is ever half-written: a failure leaves the old file (or no file) in place.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from .errors import SeamirrorError


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it over ``path`` only on success."""
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise SeamirrorError(f"output folder does not exist: {str(folder)!r}")
    fd, tmp = tempfile.mkstemp(prefix=f".{target.stem}.", suffix=target.suffix, dir=folder)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        os.replace(tmp_path, target)
    finally:
        if tmp_path.exists():
            tmp_path.unlink()


def write_atomic(path: str | os.PathLike, writer: Callable[[Path], None]) -> Path:
    """Call ``writer(tmp_path)`` and move the result to ``path``."""
    with atomic_path(path) as tmp:
        writer(tmp)
    return Path(path)


def write_png(path: str | os.PathLike, image: np.ndarray) -> Path:
    """Write an (H, W, 3|4) or (H, W) uint8 array as PNG, row 0 at the top."""
    from PIL import Image

    if image.dtype != np.uint8:
        raise TypeError(f"PNG data must be uint8, not {image.dtype}")
    return write_atomic(path, lambda tmp: Image.fromarray(np.ascontiguousarray(image)).save(
        tmp, format="PNG"))


def write_exr(path: str | os.PathLike, image: np.ndarray,
              channels: tuple[str, ...] | None = None,
              attributes: dict[str, str] | None = None) -> Path:
    """Write a float array (H, W[, C]) as a linear float EXR through OpenImageIO, with optional
    string metadata ``attributes``."""
    import OpenImageIO as oiio

    data = np.ascontiguousarray(image, dtype=np.float32)
    if data.ndim == 2:
        data = data[:, :, None]
    h, w, c = data.shape
    spec = oiio.ImageSpec(w, h, c, "float")
    if channels is not None:
        spec.channelnames = tuple(channels)
    for name, value in (attributes or {}).items():
        spec.attribute(name, value)

    def writer(tmp: Path) -> None:
        out = oiio.ImageOutput.create(str(tmp))
        if out is None or not out.open(str(tmp), spec):
            raise SeamirrorError(f"cannot write EXR {str(path)!r}: {oiio.geterror()}")
        ok = out.write_image(data)
        out.close()
        if not ok:
            raise SeamirrorError(f"cannot write EXR {str(path)!r}: {out.geterror()}")

    return write_atomic(path, writer)
