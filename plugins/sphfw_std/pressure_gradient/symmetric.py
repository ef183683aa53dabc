"""Symmetric pressure gradient (review eq 17, pressure part; Monaghan 1992):

dv_i/dt += -sum_j m_j (p_i / rho_i^2 + p_j / rho_j^2) grad_i W_ij.

Antisymmetric in i and j, so total momentum is conserved to round-off. p / rho^2 is taken once
per particle, after the equation of state, rather than twice per pair: two divisions fewer in
every pair of the force pass.
"""
from __future__ import annotations

from numba import njit

from sphfw.sdk import FieldSpec, PressureGradientPlugin, Term

from .._pressure_work import conjugate_work

FIELD = "p_over_rho2"


@njit(inline="always")
def pressure_over_density_squared(i, p, rho, params):  # type: ignore[no-untyped-def]
    # a particle term runs at its family's place: after the EOS and the boundary's wall states
    # (which set p and rho), and no later family changes either
    return (p[i] / (rho[i] * rho[i]),)


@njit(inline="always")
def acceleration(i, j, r, w, xij, vij, gradw, p_over_rho2, m, params):  # type: ignore[no-untyped-def]
    return -m[j] * (p_over_rho2[i] + p_over_rho2[j]), 0.0, 0.0


class Symmetric(PressureGradientPlugin):
    __doc__ = __doc__

    def capabilities(self) -> tuple[str, ...]:
        return (conjugate_work("symmetric"),)

    def terms(self) -> list[Term]:
        return [
            Term(stage="particle", func=pressure_over_density_squared, reads=("p", "rho"), writes=(FIELD,)),
            Term(stage="force", func=acceleration, reads=(FIELD, "m"), target="dv", directions=("gradw",)),
        ]

    def auxiliary_fields(self) -> list[FieldSpec]:
        return [FieldSpec(FIELD, (), "p / rho^2 of each particle, for the pair loop")]
