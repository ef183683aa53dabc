"""Multiphase pressure gradient of Hu & Adams (2006, J. Comput. Phys. 213, 844-861, eq 8) with
the density-weighted inter-particle pressure of Adami, Hu & Adams (2013, J. Comput. Phys. 241,
292-307, eqs 5-6):

dv_i/dt += -(1 / m_i) sum_j (V_i^2 + V_j^2) p~_ij grad_i W_ij,
p~_ij = (rho_j p_i + rho_i p_j) / (rho_i + rho_j),  V = m / rho.

Each particle's volume, not its mass, weighs a neighbour, and p~_ij leans to the denser side's
pressure, so the force across an interface between fluids of different density does not
depend on which side is which: Hu & Adams built it for density ratios up to 1000 (their Rayleigh-
Taylor and bubble tests). For one fluid at uniform density it is the symmetric form's
-m (p_i + p_j) / rho^2. Antisymmetric in i and j (m_i times the pair force is), so total momentum
is conserved to round-off.
"""
from __future__ import annotations

from numba import njit

from sphfw.sdk import PressureGradientPlugin, Term


@njit(inline="always")
def acceleration(i, j, r, w, xij, vij, gradw, rho, p, m, params):  # type: ignore[no-untyped-def]
    volume_i, volume_j = m[i] / rho[i], m[j] / rho[j]
    pressure = (rho[j] * p[i] + rho[i] * p[j]) / (rho[i] + rho[j])
    return -(volume_i * volume_i + volume_j * volume_j) * pressure / m[i], 0.0, 0.0


class HuAdams(PressureGradientPlugin):
    __doc__ = __doc__

    def terms(self) -> list[Term]:
        return [Term(stage="force", func=acceleration, reads=("rho", "p", "m"), target="dv", directions=("gradw",))]
