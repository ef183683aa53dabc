"""Heat conduction of Cleary & Monaghan (1999, J. Comput. Phys. 148, eq 7):

de_i/dt += sum_j 4 m_j / (rho_i rho_j) * k_i k_j / (k_i + k_j) * (T_i - T_j) x_ij . grad_i W_ij / (r_ij^2 + eta^2),

with T = e / c_v, eta^2 = 0.01 h_ij^2, and the harmonic mean of the conductivities, which keeps the
heat flux continuous across a jump in k (one uniform k here, so the factor is 2 k). Energy
exchanged by a pair is equal and opposite: the total internal energy is conserved. Needs the
energy equation (``physics.energy: thermal``). The thermal diffusivity k / (rho0 c_v) enters the
diffusive time-step condition. Wall particles keep their energy.
"""
from __future__ import annotations

from typing import NamedTuple

from numba import njit
from pydantic import Field

from sphfw.sdk import (
    FLUID,
    HeatConductionPlugin,
    Parameters,
    Requirement,
    SceneContext,
    Term,
    dot,
)


@njit(inline="always")
def conduction(i, j, r, w, xij, vij, gradw, rho, m, h, e, kind, params):  # type: ignore[no-untyped-def]
    if kind[i] != FLUID or kind[j] != FLUID:
        return 0.0
    hij = 0.5 * (h[i] + h[j])
    temperature_difference = (e[i] - e[j]) / params.specific_heat
    return (2.0 * params.conductivity * m[j] / (rho[i] * rho[j]) * temperature_difference
            * dot(xij, gradw) / (r * r + 0.01 * hij * hij))


class ClearyMonaghanParameters(Parameters):
    conductivity: float = Field(gt=0.0, json_schema_extra={"unit": "W/(m K)"},
                                description="thermal conductivity k (W/(m K))")
    specific_heat: float = Field(gt=0.0, json_schema_extra={"unit": "J/(kg K)"},
                                 description="specific heat c_v (J/(kg K)), T = e / c_v")


class ClearyMonaghanRuntime(NamedTuple):
    conductivity: float
    specific_heat: float


class ClearyMonaghan(HeatConductionPlugin):
    __doc__ = __doc__
    Parameters = ClearyMonaghanParameters

    def terms(self) -> list[Term]:
        return [Term(stage="force", func=conduction, reads=("rho", "m", "h", "e", "kind"), target="de",
                     requires=("e",))]

    def runtime_parameters(self, ctx: SceneContext) -> ClearyMonaghanRuntime:
        return ClearyMonaghanRuntime(self.params.conductivity, self.params.specific_heat)  # type: ignore[attr-defined]

    def diffusivity(self, ctx: SceneContext) -> float:
        return float(self.params.conductivity / (ctx.rho0 * self.params.specific_heat))  # type: ignore[attr-defined]

    def requirements(self) -> list[Requirement]:
        return [Requirement("evolved", "e", family="energy", why="conducts heat through the internal energy",
                            suggestion="thermal")]
