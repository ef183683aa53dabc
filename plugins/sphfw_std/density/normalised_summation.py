"""Normalised summation density (review eq 15; Chen, Beraun & Carney 1999, Int. J. Numer. Meth.
Eng. 46, 231-252, the CSPM density):

rho_i = sum_j m_j W_ij / sum_j (m_j / rho_j) W_ij,

evaluated in two neighbour passes: rho*_i = sum_j m_j W_ij (eq 14), then the Shepard sum
S_i = sum_j (m_j / rho*_j) W_ij, and rho_i = rho*_i / S_i. Dividing by S_i removes the error
common to both sums, so a density field that is constant over the stencil is reproduced exactly,
whatever the particle disorder; near a free surface it only partly repairs the truncated kernel
(S_i < 1 but rho*_j also falls towards the surface).

The neighbour volumes m_j / rho*_j come from this evaluation's positions, so the density is a
function of the positions, as for eq 14. Taking rho_j from the previous step instead (a lagged
Shepard filter) would make every uniform density a fixed point: a uniform compression would
change neither sum's ratio and raise no pressure. Mass is exact (m is fixed).
"""
from __future__ import annotations

from numba import njit

from sphfw.plugin import DensityPlugin, FieldSpec, Term

from .summation import density


@njit(inline="always")
def shepard_volume(i, j, r, w, xij, vij, gradw, rho, m, params):  # type: ignore[no-untyped-def]
    return m[j] / rho[j] * w


@njit(inline="always")
def normalise(i, rho, shepard_sum, params):  # type: ignore[no-untyped-def]
    return (rho[i] / shepard_sum[i],)


class NormalisedSummation(DensityPlugin):
    __doc__ = __doc__

    def terms(self) -> list[Term]:
        return [
            Term(stage="sum", func=density, reads=("m",), target="rho"),
            Term(stage="sum", func=shepard_volume, reads=("rho", "m"), target="shepard_sum"),
            Term(stage="particle", func=normalise, reads=("rho", "shepard_sum"), writes=("rho",)),
        ]

    def auxiliary_fields(self) -> list[FieldSpec]:
        return [FieldSpec("shepard_sum", description="sum_j (m_j / rho*_j) W_ij")]
