"""No energy equation: an isothermal (barotropic) fluid; no internal-energy field is allocated."""
from __future__ import annotations

from sphfw.sdk import EnergyPlugin


class NoEnergy(EnergyPlugin):
    __doc__ = __doc__
