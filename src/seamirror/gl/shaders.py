"""Shader sources are files in ``shaders/``; ``#include "name.glsl"`` and ``#define`` lines
compose them. An unknown include or define fails loudly instead of compiling something else.

Every file is valid GLSL alone (after its includes): a value set from Python has a default in
the file, ``#ifndef NAME`` / ``#define NAME default`` / ``#endif``, as moderngl-window's loader
expects. :func:`source` writes ``#define`` lines right after ``#version``, so they win over
those defaults: first every constant of :data:`seamirror.gl.shared.SHARED` (the Python values:
one source for both languages), then the program's own variant defines (``VIEW``, ``PASS``,
...), each of which must have such a default in the shader, or it is refused as a typo.

Compile errors point at the file and line: every file's text is preceded by ``#line`` directives
whose source-string number is the file's index, and whose line number is index * LINE_STRIDE +
the line in that file (Mesa ignores the source-string number but keeps the line number, so the
file is recoverable from either). :func:`program` compiles and rewrites the driver's
``0:10012(5)`` into ``polar.glsl:12(5)``.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from functools import cache
from importlib import resources

import moderngl

from .shared import SHARED, define_lines

_INCLUDE = re.compile(r'^\s*#include\s+"([\w.]+)"\s*$', re.MULTILINE)
_GUARD = re.compile(r"^\s*#\s*ifndef\s+(\w+)\s*$", re.MULTILINE)
VERSION = "#version 330 core\n"
LINE_STRIDE = 100_000  # a file's lines are numbered index * LINE_STRIDE + line
_FILES: list[str] = ["<text>"]  # index -> name; 0 is text given to compose()


class ShaderError(RuntimeError):
    """A shader failed to compile or link; the message names files and lines."""


@cache
def _read(name: str) -> str:
    path = resources.files(__package__).joinpath("shaders", name)
    if not path.is_file():
        raise FileNotFoundError(f"no shader file {name!r} in seamirror/gl/shaders")
    return path.read_text()


def _index(name: str) -> int:
    if name not in _FILES:
        _FILES.append(name)
    return _FILES.index(name)


def _with_lines(text: str, name: str, seen: tuple[str, ...]) -> str:
    """``text`` of file ``name`` with includes expanded and ``#line`` directives around them."""
    idx = _index(name)
    out = [f"#line {idx * LINE_STRIDE + 1} {idx}"]
    for number, line in enumerate(text.split("\n"), 1):
        m = _INCLUDE.match(line)
        if m:
            out.append(_expand(m.group(1), (*seen, name)))
            out.append(f"#line {idx * LINE_STRIDE + number + 1} {idx}")
        else:
            out.append(line)
    return "\n".join(out)


def _expand(name: str, seen: tuple[str, ...]) -> str:
    if name in seen:
        raise ValueError(f"shader include cycle: {' -> '.join((*seen, name))}")
    return _with_lines(_read(name), name, seen)


def source(name: str, defines: Mapping[str, int | float | str] | None = None) -> str:
    """The full text of shader ``name``: the shared constants and ``defines`` as ``#define``
    lines, then the file with its includes expanded."""
    # composed once per variant: a pipeline built per dataset sample asks for the same dozen
    # texts each time (~3 ms each to expand); the shared values are part of the key
    return _source(name, tuple((defines or {}).items()), tuple(SHARED.items()))


@cache
def _source(name: str, defines: tuple, shared: tuple) -> str:
    return _finish(_expand(name, ()), dict(defines), name)


def standalone(name: str) -> str:
    """Shader ``name`` as the file alone gives it: includes expanded, no define injected (its
    own defaults hold). What tests compile to show each file is valid GLSL by itself."""
    return VERSION + _expand(name, ())


def compose(
    text: str, defines: dict[str, int | float | str] | None = None, name: str = "<text>"
) -> str:
    """Expand includes and defines in shader ``text`` (a harness of tests, or a file's text)."""
    return _finish(_with_lines(text, name, ()), defines, name)


def _finish(text: str, defines: Mapping[str, int | float | str] | None, name: str) -> str:
    defines = dict(defines or {})
    shared = sorted(set(defines) & set(SHARED))
    if shared:
        raise KeyError(
            f"shader {name!r}: {shared[0]!r} is a shared constant, set from Python "
            "(seamirror.gl.shared)"
        )
    unknown = sorted(set(defines) - set(_GUARD.findall(text)))
    if unknown:
        raise KeyError(
            f"shader {name!r} has no default for define {unknown[0]!r} "
            f"(#ifndef {unknown[0]} ... #endif)"
        )
    return VERSION + define_lines(SHARED) + define_lines(defines) + text


def _where(string: int, line: int) -> str:
    idx, local = (
        (line // LINE_STRIDE, line % LINE_STRIDE) if line >= LINE_STRIDE else (string, line)
    )
    name = _FILES[idx] if 0 <= idx < len(_FILES) else f"<source {idx}>"
    return f"{name}:{local}"


def locate_errors(log: str) -> str:
    """A driver's compile log with ``S:L(C)`` (Mesa) and ``S(L)`` (NVIDIA) positions replaced
    by ``file:line``."""
    log = re.sub(
        r"\b(\d+):(\d+)\((\d+)\)", lambda m: f"{_where(int(m[1]), int(m[2]))}({m[3]})", log
    )
    return re.sub(
        r"^(\d+)\((\d+)\)", lambda m: _where(int(m[1]), int(m[2])), log, flags=re.MULTILINE
    )


def program(
    ctx: moderngl.Context, vertex_shader: str, fragment_shader: str | None = None, **kwargs
) -> moderngl.Program:
    """``ctx.program`` whose compile errors name the shader file and line."""
    try:
        return ctx.program(vertex_shader=vertex_shader, fragment_shader=fragment_shader, **kwargs)
    except moderngl.Error as exc:
        raise ShaderError(locate_errors(str(exc))) from None
