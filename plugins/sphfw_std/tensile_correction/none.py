"""No tensile correction: particles in tension (p < 0) feel only the pressure gradient and may pair up."""
from __future__ import annotations

from sphfw.sdk import TensileCorrectionPlugin


class NoCorrection(TensileCorrectionPlugin):
    __doc__ = __doc__
