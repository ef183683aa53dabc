"""Ideal gas (review section 3, eq 11 closure for compressible flow; Monaghan 1992 section 6):

p = (gamma - 1) rho e, c = sqrt(gamma p / rho), with e the specific internal energy evolved by
the energy equation (``physics.energy: thermal``). Each fluid block's initial ``density`` and
``pressure`` set e = p / ((gamma - 1) rho).
"""
from __future__ import annotations

from pydantic import Field

from sphfw.sdk import Parameters

from ._gas import GasEOS


class IdealGasParameters(Parameters):
    gamma: float = Field(1.4, gt=1.0, le=5.0, json_schema_extra={"unit": "1"}, description="ratio of specific heats")


class IdealGas(GasEOS):
    __doc__ = __doc__
    Parameters = IdealGasParameters
