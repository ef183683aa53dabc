"""No position correction: particles move with their velocity, dx/dt = v."""
from __future__ import annotations

from sphfw.sdk import PositionCorrectionPlugin


class NoPositionCorrection(PositionCorrectionPlugin):
    __doc__ = __doc__
