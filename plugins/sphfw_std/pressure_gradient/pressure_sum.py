"""Pressure-sum gradient (Colagrossi & Landrini 2003, J. Comput. Phys. 191, 448-475):

dv_i/dt += -sum_j m_j (p_i + p_j) / (rho_i rho_j) grad_i W_ij,

i.e. -(1/rho_i) sum_j (p_i + p_j) grad_i W_ij V_j with V_j = m_j / rho_j. It is the sigma = 1
member of the family -sum_j m_j (p_i / (rho_i^sigma rho_j^(2-sigma)) + p_j / (rho_i^(2-sigma)
rho_j^sigma)) grad_i W_ij that Monaghan (2005, Rep. Prog. Phys. 68, 1703-1759) discusses, sigma = 2
being the symmetric form of eq 17 (``pressure_gradient: symmetric``). Colagrossi & Landrini use
it for interfaces with large density ratios, where it does not weight a light neighbour's
pressure by 1/rho_j^2; DualSPHysics uses it for single-phase flow too.

Antisymmetric in i and j, so total momentum is conserved to round-off. Its conjugate energy
equation is ``energy: {name: thermal, form: pressure_sum}``.
"""
from __future__ import annotations

from numba import njit

from sphfw.sdk import PressureGradientPlugin, Term

from .._pressure_work import conjugate_work


@njit(inline="always")
def acceleration(i, j, r, w, xij, vij, gradw, rho, p, m, params):  # type: ignore[no-untyped-def]
    return -m[j] * (p[i] + p[j]) / (rho[i] * rho[j]), 0.0, 0.0


class PressureSum(PressureGradientPlugin):
    __doc__ = __doc__

    def capabilities(self) -> tuple[str, ...]:
        return (conjugate_work("pressure_sum"),)

    def terms(self) -> list[Term]:
        return [Term(stage="force", func=acceleration, reads=("rho", "p", "m"), target="dv", directions=("gradw",))]
