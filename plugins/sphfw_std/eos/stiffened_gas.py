"""Stiffened gas (Harlow & Amsden 1971; Menikoff & Plohr 1989, eq 2.9):

p = (gamma - 1) rho e - gamma p_inf, c = sqrt(gamma (p + p_inf) / rho). With gamma = 4.4 and
p_inf = 6e8 Pa it models water under strong compression (Saurel & Abgrall 1999); p_inf = 0 is
the ideal gas. Needs the energy equation; initial e = (p + gamma p_inf) / ((gamma - 1) rho).
"""
from __future__ import annotations

from pydantic import Field

from sphfw.sdk import Parameters

from ._gas import GasEOS


class StiffenedGasParameters(Parameters):
    gamma: float = Field(4.4, gt=1.0, le=10.0, json_schema_extra={"unit": "1"}, description="ratio of specific heats")
    p_inf: float = Field(6.0e8, ge=0.0, json_schema_extra={"unit": "Pa"}, description="stiffening pressure (Pa)")


class StiffenedGas(GasEOS):
    __doc__ = __doc__
    Parameters = StiffenedGasParameters

    def stiffening(self) -> float:
        return float(self.params.p_inf)  # type: ignore[attr-defined]
