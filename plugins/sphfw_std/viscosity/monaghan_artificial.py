"""Monaghan artificial viscosity (Monaghan 1992, eq 4.1; Monaghan & Gingold 1983).

dv_i/dt += -sum_j m_j Pi_ij grad_i W_ij with, for approaching pairs (v_ij . x_ij < 0),
Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij, mu_ij = h_ij v_ij . x_ij / (r_ij^2 + eta^2),
eta^2 = 0.01 h_ij^2, c_ij, rho_ij and h_ij the pair means; Pi_ij = 0 for receding pairs.
With an energy equation (a scheme with e), the viscous heating
de_i/dt += 1/2 sum_j m_j Pi_ij v_ij . grad_i W_ij (Monaghan 1992, eq 4.1 with 2.23) returns
the kinetic energy the viscosity removes, so total energy is conserved.
"""
from __future__ import annotations

from typing import NamedTuple

from numba import njit
from pydantic import Field

from sphfw.sdk import FLUID, Parameters, SceneContext, Term, ViscosityPlugin, dot

from .._monaghan import inverse_mean_density, mu


@njit(inline="always")
def viscous_pressure(r, xij, vij, rho, c, h, i, j, alpha, beta):  # type: ignore[no-untyped-def]
    """Pi_ij, zero for receding pairs. Without a branch: mu_ij is clamped at zero, which gives
    Pi_ij = 0 for receding pairs exactly (neighbours approach or recede in no predictable
    order, and a mispredicted branch per pair cost a third of the dam break's force pass)."""
    approach = min(mu(r, xij, vij, 0.5 * (h[i] + h[j])), 0.0)
    return (-alpha * 0.5 * (c[i] + c[j]) * approach + beta * approach * approach) * inverse_mean_density(i, j, rho)


@njit(inline="always")
def acceleration(i, j, r, w, xij, vij, gradw, rho, c, h, m, params):  # type: ignore[no-untyped-def]
    return -m[j] * viscous_pressure(r, xij, vij, rho, c, h, i, j, params.alpha, params.beta), 0.0, 0.0


@njit(inline="always")
def linear_viscous_pressure(r, xij, vij, rho, c, h, i, j, alpha):  # type: ignore[no-untyped-def]
    """Pi_ij with beta = 0, the same numbers as ``viscous_pressure`` without its beta mu_ij^2
    (which the compiler cannot drop at run time: 0 * x need not be 0): 3-5 % of the dam break's
    force pass (``docs/performance.md``)."""
    approach = min(mu(r, xij, vij, 0.5 * (h[i] + h[j])), 0.0)
    return -alpha * 0.5 * (c[i] + c[j]) * approach * inverse_mean_density(i, j, rho)


@njit(inline="always")
def linear_acceleration(i, j, r, w, xij, vij, gradw, rho, c, h, m, params):  # type: ignore[no-untyped-def]
    return -m[j] * linear_viscous_pressure(r, xij, vij, rho, c, h, i, j, params.alpha), 0.0, 0.0


@njit(inline="always")
def heating(i, j, r, w, xij, vij, gradw, rho, c, h, m, kind, params):  # type: ignore[no-untyped-def]
    if kind[i] != FLUID:
        return 0.0
    return 0.5 * m[j] * viscous_pressure(r, xij, vij, rho, c, h, i, j, params.alpha, params.beta) * dot(vij, gradw)


class MonaghanArtificialParameters(Parameters):
    alpha: float = Field(0.1, ge=0.0, le=5.0, json_schema_extra={"unit": "1"}, description="linear (bulk) coefficient")
    beta: float = Field(0.0, ge=0.0, le=10.0, json_schema_extra={"unit": "1"},
                        description="quadratic (von Neumann-Richtmyer) coefficient")


class MonaghanArtificialRuntime(NamedTuple):
    alpha: float
    beta: float


class MonaghanArtificial(ViscosityPlugin):
    __doc__ = __doc__
    Parameters = MonaghanArtificialParameters

    def terms(self) -> list[Term]:
        force = acceleration if self.params.beta > 0.0 else linear_acceleration  # type: ignore[attr-defined]
        return [
            Term(stage="force", func=force, reads=("rho", "c", "h", "m"), target="dv", directions=("gradw",)),
            Term(stage="force", func=heating, reads=("rho", "c", "h", "m", "kind"), target="de", requires=("e",)),
        ]

    def runtime_parameters(self, ctx: SceneContext) -> MonaghanArtificialRuntime:
        return MonaghanArtificialRuntime(self.params.alpha, self.params.beta)  # type: ignore[attr-defined]
