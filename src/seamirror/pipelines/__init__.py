"""Pipelines: each turns the session's shared inputs into pixels, behind one small interface.

A pipeline is a module of this package named after it (``classic.py`` ...) that defines
``Pipeline``, a class following :class:`.base.Pipeline`. ``scene.PIPELINES`` lists the names.
"""

from __future__ import annotations

import importlib

from ..errors import SeamirrorError
from ..scene import PIPELINES


def pipeline_class(name: str) -> type:
    """The ``Pipeline`` class of pipeline ``name`` (imported on first use: GL lives there)."""
    if name not in PIPELINES:
        raise SeamirrorError(f"pipeline must be one of {', '.join(PIPELINES)}, not {name!r}")
    return importlib.import_module(f"{__name__}.{name}").Pipeline
