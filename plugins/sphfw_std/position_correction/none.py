"""No position correction: particles move with their velocity, dx/dt = v."""
from __future__ import annotations

from sphfw.plugin import PositionCorrectionPlugin


class NoPositionCorrection(PositionCorrectionPlugin):
    __doc__ = __doc__
