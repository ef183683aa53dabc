"""Monaghan artificial viscosity (Monaghan 1992, eq 4.1; Monaghan & Gingold 1983).

dv_i/dt += -sum_j m_j Pi_ij grad_i W_ij with, for approaching pairs (v_ij . x_ij < 0),
Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij, mu_ij = h_ij v_ij . x_ij / (r_ij^2 + eta^2),
eta^2 = 0.01 h_ij^2, c_ij, rho_ij and h_ij the pair means; Pi_ij = 0 for receding pairs.
"""
from __future__ import annotations

from numba import njit
from pydantic import Field

from sphfw.plugin import Parameters, SceneContext, Term, ViscosityPlugin

from .._monaghan import mu


@njit(inline="always")
def acceleration(i, j, r, w, xij, vij, gradw, rho, c, h, m, params):  # type: ignore[no-untyped-def]
    alpha, beta = params
    mu_ij = mu(r, xij, vij, 0.5 * (h[i] + h[j]))
    if mu_ij >= 0.0:  # receding pair
        return 0.0, 0.0, 0.0
    pi = (-alpha * 0.5 * (c[i] + c[j]) * mu_ij + beta * mu_ij * mu_ij) / (0.5 * (rho[i] + rho[j]))
    return -m[j] * pi, 0.0, 0.0


class MonaghanArtificialParameters(Parameters):
    alpha: float = Field(0.1, ge=0.0, le=5.0, description="linear (bulk) coefficient")
    beta: float = Field(0.0, ge=0.0, le=10.0, description="quadratic (von Neumann-Richtmyer) coefficient")


class MonaghanArtificial(ViscosityPlugin):
    __doc__ = __doc__
    Parameters = MonaghanArtificialParameters

    def terms(self) -> list[Term]:
        return [Term(stage="force", func=acceleration, reads=("rho", "c", "h", "m"), target="dv")]

    def runtime_parameters(self, ctx: SceneContext) -> tuple[float, ...]:
        return (self.params.alpha, self.params.beta)  # type: ignore[attr-defined]
