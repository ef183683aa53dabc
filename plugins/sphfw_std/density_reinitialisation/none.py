"""No re-initialisation: the continuity density evolves by its rate alone."""
from __future__ import annotations

from sphfw.sdk import DensityReinitialisationPlugin


class NoReinitialisation(DensityReinitialisationPlugin):
    __doc__ = __doc__
