"""No heat conduction: internal energy changes by pressure work and viscous heating only."""
from __future__ import annotations

from sphfw.sdk import HeatConductionPlugin


class NoConduction(HeatConductionPlugin):
    __doc__ = __doc__
