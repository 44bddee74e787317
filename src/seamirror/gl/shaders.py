"""Shader sources are files in ``shaders/``; ``#include "name.glsl"`` and ``${NAME}`` defines
compose them. An unknown include or define fails loudly instead of compiling something else."""

from __future__ import annotations

import re
from functools import cache
from importlib import resources

_INCLUDE = re.compile(r'^\s*#include\s+"([\w.]+)"\s*$', re.MULTILINE)
_DEFINE = re.compile(r"\$\{(\w+)\}")


@cache
def _read(name: str) -> str:
    path = resources.files(__package__).joinpath("shaders", name)
    if not path.is_file():
        raise FileNotFoundError(f"no shader file {name!r} in seamirror/gl/shaders")
    return path.read_text()


def _expand(name: str, seen: tuple[str, ...]) -> str:
    if name in seen:
        raise ValueError(f"shader include cycle: {' -> '.join((*seen, name))}")
    return _INCLUDE.sub(lambda m: _expand(m.group(1), (*seen, name)), _read(name))


def source(name: str, defines: dict[str, object] | None = None) -> str:
    """The full text of shader ``name`` with includes expanded and ``${NAME}`` substituted."""
    return compose(_expand(name, ()), defines, name)


def compose(text: str, defines: dict[str, object] | None = None, name: str = "<text>") -> str:
    """Expand includes and defines in shader ``text`` (a harness of tests, or a file's text)."""
    defines = defines or {}
    text = _INCLUDE.sub(lambda m: _expand(m.group(1), (name,)), text)

    def sub(m: re.Match) -> str:
        if m.group(1) not in defines:
            raise KeyError(f"shader {name!r} needs define {m.group(1)!r}")
        return str(defines[m.group(1)])

    return "#version 330 core\n" + _DEFINE.sub(sub, text)
