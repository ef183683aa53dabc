"""Artificial pressure against the tensile instability (Monaghan 2000, J. Comput. Phys. 159,
290-311, eq 2.14-2.16; Gray, Monaghan & Swift 2001, Comput. Methods Appl. Mech. Eng. 190,
6641-6662, for positive pressures):

dv_i/dt += -sum_j m_j (R_i + R_j) f_ij^n grad_i W_ij,  f_ij = W_ij / W(dx, h),
R_i = eps_neg |p_i| / rho_i^2 for p_i < 0,  R_i = eps_pos p_i / rho_i^2 for p_i >= 0.

A short-range repulsion: f_ij^n is about 1 at the initial spacing and falls off fast beyond it,
so a pair that starts to clump under tension is pushed apart before the tensile instability
grows, while the force on a lattice at the spacing dx barely changes. W(dx, h) is the chosen
kernel at the initial particle spacing of the scene. Defaults: n = 4, eps_neg = 0.2 (Monaghan
2000), eps_pos = 0.01 (Gray et al. 2001). The pair force is antisymmetric: momentum is kept.
"""
from __future__ import annotations

from typing import NamedTuple

from numba import njit
from pydantic import Field

from sphfw.sdk import Parameters, SceneContext, TensileCorrectionPlugin, Term


class ArtificialPressureParameters(Parameters):
    exponent: float = Field(4.0, gt=0.0, json_schema_extra={"unit": "1"}, description="n of f_ij^n")
    epsilon_negative: float = Field(0.2, ge=0.0, json_schema_extra={"unit": "1"},
                                    description="eps for particles in tension (p < 0)")
    epsilon_positive: float = Field(0.01, ge=0.0, json_schema_extra={"unit": "1"},
                                    description="eps for particles in compression (p >= 0)")


@njit(inline="always")
def _coefficient(p, rho, eps_neg, eps_pos):  # type: ignore[no-untyped-def]
    if p < 0.0:
        return -eps_neg * p / (rho * rho)
    return eps_pos * p / (rho * rho)


@njit(inline="always")
def acceleration(i, j, r, w, xij, vij, gradw, rho, p, m, params):  # type: ignore[no-untyped-def]
    eps_neg, eps_pos = params.epsilon_negative, params.epsilon_positive
    r_ij = _coefficient(p[i], rho[i], eps_neg, eps_pos) + _coefficient(p[j], rho[j], eps_neg, eps_pos)
    return (-m[j] * r_ij * (w / params.w_dx) ** params.exponent, 0.0, 0.0)


class MonaghanArtificialPressureRuntime(NamedTuple):
    exponent: float
    epsilon_negative: float
    epsilon_positive: float
    w_dx: float
    """W(dx, h), the kernel at the initial spacing"""


class MonaghanArtificialPressure(TensileCorrectionPlugin):
    __doc__ = __doc__
    Parameters = ArtificialPressureParameters

    def terms(self) -> list[Term]:
        return [Term(stage="force", func=acceleration, reads=("rho", "p", "m"), target="dv", directions=("gradw",))]

    def runtime_parameters(self, ctx: SceneContext) -> MonaghanArtificialPressureRuntime:
        q = self.params
        return MonaghanArtificialPressureRuntime(q.exponent, q.epsilon_negative, q.epsilon_positive, ctx.kernel_at_dx)  # type: ignore[attr-defined]
