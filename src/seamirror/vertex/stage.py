"""Moved: the NumPy per-vertex stage is reference code, ``seamirror.testing.vertex_stage``;
production's emboss parameters are ``seamirror.vertex.emboss``. This alias keeps older imports
working."""

from ..testing.vertex_stage import *  # noqa: F403
from ..testing.vertex_stage import __all__  # noqa: F401
