"""One headless EGL context for the whole run; GL errors are checked around every GL test and
state is reset between tests (moderngl's own fixture does the same)."""

from __future__ import annotations

import signal

import moderngl
import pytest

from globjects import GL_FACTORIES
from seamirror.gl.context import get_context

# a suite started in the background without job control (`cmd &` in a script, nohup) inherits
# SIGINT ignored, and every command a test starts inherits it too, so the Ctrl-C tests would
# see their signal ignored: give the run the default disposition a terminal's command has
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


@pytest.fixture(scope="session")
def _gl_context() -> moderngl.Context:
    return get_context()


@pytest.fixture
def ctx(_gl_context: moderngl.Context):
    c = _gl_context
    assert c.error == "GL_NO_ERROR", "a GL error was pending before the test"
    yield c
    err = c.error
    c.disable(moderngl.BLEND | moderngl.DEPTH_TEST | moderngl.CULL_FACE)
    c.blend_equation = moderngl.FUNC_ADD
    c.blend_func = moderngl.DEFAULT_BLENDING
    c.depth_mask = True
    c.gc()
    assert err == "GL_NO_ERROR", f"the test left a GL error: {err}"


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """The ``gl`` marker on every test that takes the EGL context (``-m "not gl"`` runs the
    tests that need no GL at all), ``viewer`` on every test that takes an Xvfb display."""
    for item in items:
        fixtures = set(getattr(item, "fixturenames", ()))
        if {"ctx", "_gl_context"} & fixtures:
            item.add_marker(pytest.mark.gl)
        if "display" in fixtures:  # test_view.py's private Xvfb server
            item.add_marker(pytest.mark.viewer)


@pytest.fixture
def created(monkeypatch):
    """Every moderngl object made through the context meanwhile."""
    made: list = []
    for name in GL_FACTORIES:
        real = getattr(moderngl.Context, name, None)
        if real is None:
            continue

        def wrapper(self, *args, _real=real, **kwargs):
            obj = _real(self, *args, **kwargs)
            made.append(obj)
            return obj

        monkeypatch.setattr(moderngl.Context, name, wrapper)
    return made
