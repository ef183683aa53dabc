"""Continuity density (review eq 16): D rho_i / Dt = rho_i sum_j (m_j / rho_j) v_ij . grad_i W_ij.

Density is integrated in time with the other evolved fields; free surfaces need no correction.
"""
from __future__ import annotations

from numba import njit

from sphfw.sdk import DensityPlugin, Term, dot


@njit(inline="always")
def density_rate(i, j, r, w, xij, vij, gradw, rho, m, params):  # type: ignore[no-untyped-def]
    return rho[i] * m[j] / rho[j] * dot(vij, gradw)


class Continuity(DensityPlugin):
    __doc__ = __doc__

    def terms(self) -> list[Term]:
        return [Term(stage="force", func=density_rate, reads=("rho", "m"), target="drho", rate_of="rho")]
