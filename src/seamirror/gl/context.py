"""One headless OpenGL context through EGL (Mesa llvmpipe without a GPU, a vendor driver with one).

Mesa may list its software device after hardware ones, and device 0 can fail to initialise:
we try the EGL device indices in turn (``GLCONTEXT_DEVICE_INDEX`` pins one) and remember which
one rendered.
"""

from __future__ import annotations

import os
import re
from typing import Any

import moderngl

from ..errors import SeamirrorError

_CONTEXT: moderngl.Context | None = None
_DEVICE_INDEX: int | None = None
MAX_DEVICES = 8  # EGL devices tried before giving up
INSTALL_HINT = "apt-get install libegl1 libgl1-mesa-dri"


def _create(index: int | None) -> moderngl.Context:
    kwargs = {} if index is None else {"device_index": index}
    create: Any = moderngl.create_standalone_context  # its stub types backend as a dict
    ctx = create(backend="egl", require=330, **kwargs)
    ctx.finish()  # a device that fails to initialise usually fails here
    return ctx


def get_context() -> moderngl.Context:
    """The process-wide context, created on first use."""
    global _CONTEXT, _DEVICE_INDEX
    if _CONTEXT is not None:
        return _CONTEXT
    pinned = os.environ.get("GLCONTEXT_DEVICE_INDEX", "").strip()
    if pinned and not (pinned.isdigit() and int(pinned) < 1024):
        raise SeamirrorError(f"GLCONTEXT_DEVICE_INDEX must be an EGL device number like 0, "
                             f"not {pinned!r}")
    errors: list[str] = []
    # the pinned device, or the default one and then the others EGL says exist
    candidates: list[int | None] = [int(pinned)] if pinned else [None]
    i = 0
    while i < len(candidates):
        index = candidates[i]
        i += 1
        try:
            _CONTEXT, _DEVICE_INDEX = _create(index), (index or 0)
            return _CONTEXT
        except Exception as exc:  # noqa: BLE001 - every failure is reported together below
            reason = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
            if reason not in errors:
                errors.append(reason)
            if index is None and not pinned:
                found = re.search(r"found (\d+) devices?", reason)
                count = int(found.group(1)) if found else MAX_DEVICES
                candidates += list(range(1, min(count, MAX_DEVICES)))
    raise SeamirrorError(
        f"no OpenGL 3.3 context through EGL ({'; '.join(errors)}): seamirror needs an EGL "
        f"driver, Mesa's software one where there is no GPU (Debian/Ubuntu: {INSTALL_HINT})")


def release_framebuffer(fbo: moderngl.Framebuffer) -> None:
    """Release ``fbo`` and its attachments (renderbuffers or textures made for it: releasing
    only the framebuffer leaks their memory) after binding the default framebuffer: moderngl
    re-binds the framebuffer that was current when it creates the next one, and a released name
    there is GL_INVALID_OPERATION."""
    attachments = [*fbo.color_attachments, fbo.depth_attachment]
    fbo.ctx.detect_framebuffer(0).use()
    fbo.release()
    for obj in attachments:
        if obj is not None:
            obj.release()


def describe() -> dict:
    """Renderer facts for benchmarks and bug reports."""
    ctx = get_context()
    info = ctx.info
    return {
        "vendor": info.get("GL_VENDOR"),
        "renderer": info.get("GL_RENDERER"),
        "version": info.get("GL_VERSION"),
        "egl_device_index": _DEVICE_INDEX,
    }
