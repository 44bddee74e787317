"""Moved: the closed-form sine waves are reference code, ``seamirror.testing.sines``. This alias
keeps older imports working."""

from ..testing.sines import *  # noqa: F403
