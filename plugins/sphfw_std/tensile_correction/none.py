"""No tensile correction."""
from __future__ import annotations

from sphfw.plugin import TensileCorrectionPlugin


class NoCorrection(TensileCorrectionPlugin):
    __doc__ = __doc__
