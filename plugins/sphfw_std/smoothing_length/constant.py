"""Constant smoothing length: h = h_factor dx for every particle for the whole run."""
from __future__ import annotations

from sphfw.sdk import SmoothingLengthPlugin


class Constant(SmoothingLengthPlugin):
    __doc__ = __doc__
