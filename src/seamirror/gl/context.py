"""One headless OpenGL context through EGL (Mesa llvmpipe without a GPU, a vendor driver with one).

Mesa may list its software device after hardware ones, and device 0 can fail to initialise:
we try the EGL device indices in turn (``GLCONTEXT_DEVICE_INDEX`` pins one) and remember which
one rendered.
"""

from __future__ import annotations

import os

import moderngl

from ..errors import SeamirrorError

_CONTEXT: moderngl.Context | None = None
_DEVICE_INDEX: int | None = None
MAX_DEVICES = 8  # EGL devices tried before giving up


def _create(index: int | None) -> moderngl.Context:
    kwargs = {} if index is None else {"device_index": index}
    ctx = moderngl.create_standalone_context(backend="egl", require=330, **kwargs)
    ctx.finish()  # a device that fails to initialise usually fails here
    return ctx


def get_context() -> moderngl.Context:
    """The process-wide context, created on first use."""
    global _CONTEXT, _DEVICE_INDEX
    if _CONTEXT is not None:
        return _CONTEXT
    pinned = os.environ.get("GLCONTEXT_DEVICE_INDEX")
    candidates = [int(pinned)] if pinned not in (None, "") else [None, *range(1, MAX_DEVICES)]
    errors = []
    for index in candidates:
        try:
            _CONTEXT, _DEVICE_INDEX = _create(index), (index or 0)
            return _CONTEXT
        except Exception as exc:  # noqa: BLE001 - every failure is reported together below
            errors.append(f"device {index or 0}: {exc}")
    raise SeamirrorError("no EGL device gave an OpenGL 3.3 context (" + "; ".join(errors) + ")")


def release_framebuffer(fbo: moderngl.Framebuffer) -> None:
    """Release ``fbo`` after binding the default one: moderngl re-binds the framebuffer that was
    current when it creates the next one, and a released name there is GL_INVALID_OPERATION."""
    fbo.ctx.detect_framebuffer(0).use()
    fbo.release()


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
