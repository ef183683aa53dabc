"""Symmetric pressure gradient (review eq 17, pressure part; Monaghan 1992):

dv_i/dt += -sum_j m_j (p_i / rho_i^2 + p_j / rho_j^2) grad_i W_ij.

Antisymmetric in i and j, so total momentum is conserved to round-off.
"""
from __future__ import annotations

from numba import njit

from sphfw.plugin import PressureGradientPlugin, Term


@njit(inline="always")
def acceleration(i, j, r, w, xij, vij, gradw, rho, p, m, params):  # type: ignore[no-untyped-def]
    return -m[j] * (p[i] / (rho[i] * rho[i]) + p[j] / (rho[j] * rho[j])), 0.0, 0.0


class Symmetric(PressureGradientPlugin):
    __doc__ = __doc__

    def terms(self) -> list[Term]:
        return [Term(stage="force", func=acceleration, reads=("rho", "p", "m"), target="dv")]
