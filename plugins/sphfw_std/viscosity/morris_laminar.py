"""Laminar viscosity of Morris, Fox & Zhu (1997, J. Comput. Phys. 136, eq 8):

dv_i/dt += sum_j m_j (mu_i + mu_j) / (rho_i rho_j) * x_ij . grad_i W_ij / (r_ij^2 + eta^2) * v_ij,

mu = rho nu, eta^2 = 0.01 h_ij^2: the SPH Laplacian of the velocity, exact in the continuum for
an incompressible Newtonian fluid, with an antisymmetric pair force (momentum conserved). With an
energy equation the heating de_i/dt = -1/2 sum_j C_ij |v_ij|^2, C_ij the factor of v_ij above,
returns the kinetic energy it removes. nu enters the diffusive time-step condition.
"""
from __future__ import annotations

from typing import NamedTuple

from numba import njit
from pydantic import Field

from sphfw.sdk import FLUID, Parameters, SceneContext, Term, ViscosityPlugin, dot


@njit(inline="always")
def velocity_factor(r, xij, gradw, rho, h, m, i, j, nu):  # type: ignore[no-untyped-def]
    """C_ij in dv_i/dt += C_ij v_ij."""
    hij = 0.5 * (h[i] + h[j])
    return m[j] * nu * (rho[i] + rho[j]) / (rho[i] * rho[j]) * dot(xij, gradw) / (r * r + 0.01 * hij * hij)


@njit(inline="always")
def acceleration(i, j, r, w, xij, vij, gradw, rho, h, m, params):  # type: ignore[no-untyped-def]
    return 0.0, 0.0, velocity_factor(r, xij, gradw, rho, h, m, i, j, params.nu)


@njit(inline="always")
def heating(i, j, r, w, xij, vij, gradw, rho, h, m, kind, params):  # type: ignore[no-untyped-def]
    if kind[i] != FLUID:
        return 0.0
    return -0.5 * velocity_factor(r, xij, gradw, rho, h, m, i, j, params.nu) * dot(vij, vij)


class MorrisLaminarParameters(Parameters):
    nu: float = Field(1.0e-6, gt=0.0, json_schema_extra={"unit": "m^2/s"},
                      description="kinematic viscosity (m^2/s); default water at 20 C")


class MorrisLaminarRuntime(NamedTuple):
    nu: float


class MorrisLaminar(ViscosityPlugin):
    __doc__ = __doc__
    Parameters = MorrisLaminarParameters

    def terms(self) -> list[Term]:
        return [
            Term(stage="force", func=acceleration, reads=("rho", "h", "m"), target="dv", directions=("vij",)),
            Term(stage="force", func=heating, reads=("rho", "h", "m", "kind"), target="de", requires=("e",)),
        ]

    def runtime_parameters(self, ctx: SceneContext) -> MorrisLaminarRuntime:
        return MorrisLaminarRuntime(self.params.nu)  # type: ignore[attr-defined]

    def kinematic_viscosity(self, ctx: SceneContext) -> float:
        return float(self.params.nu)  # type: ignore[attr-defined]
