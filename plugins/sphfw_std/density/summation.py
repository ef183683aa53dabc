"""Summation density (review eq 14): rho_i = sum_j m_j W_ij, the particle itself included.

Mass is conserved exactly; near a free surface the truncated kernel under-estimates density.
"""
from __future__ import annotations

from numba import njit

from sphfw.sdk import DensityPlugin, Term


@njit(inline="always")
def density(i, j, r, w, xij, vij, gradw, m, params):  # type: ignore[no-untyped-def]
    return m[j] * w


class Summation(DensityPlugin):
    __doc__ = __doc__

    def terms(self) -> list[Term]:
        return [Term(stage="sum", func=density, reads=("m",), target="rho")]
