"""Pipelines: each turns the session's shared inputs into pixels, behind one small interface.

A pipeline is a module of this package named after it (``classic.py`` ...) that defines
``Pipeline``, a class following :class:`.base.Pipeline`. ``scene.PIPELINES`` lists the names.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, cast

from ..errors import SeamirrorError
from ..scene import PIPELINES

if TYPE_CHECKING:  # base imports moderngl; this package stays cheap to import
    from .base import Pipeline


def pipeline_class(name: str) -> type[Pipeline]:
    """The ``Pipeline`` class of pipeline ``name`` (imported on first use: GL lives there);
    each module's class follows the protocol structurally, which an import cannot show mypy."""
    if name not in PIPELINES:
        raise SeamirrorError(f"pipeline must be one of {', '.join(PIPELINES)}, not {name!r}")
    return cast("type[Pipeline]", importlib.import_module(f"{__name__}.{name}").Pipeline)
