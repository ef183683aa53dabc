"""Normalised summation density (review eq 15; Chen, Beraun & Carney 1999, Int. J. Numer. Meth.
Eng. 46, 231-252, the CSPM density):

rho_i = sum_j m_j W_ij / sum_j (m_j / rho_j) W_ij,

evaluated in two neighbour passes: rho*_i = sum_j m_j W_ij (eq 14), then the Shepard sum
S_i = sum_j (m_j / rho*_j) W_ij, and rho_i = rho*_i / S_i (the Shepard filter applied to rho*).
Where rho* is uniform over the stencil, S_i = 1 and rho = rho*. Near a free surface S_i < 1 and
the truncated kernel sum is partly repaired: only partly, because rho*_j falls towards the surface
too (top particle row of the hydrostatic tank at dx = 0.05 m: 758 kg/m^3 with eq 14, 825 with
eq 15, for 1000).

The neighbour volumes m_j / rho*_j come from this evaluation's positions, so the density is a
function of the positions, as for eq 14. Taking rho_j from the previous step instead (a lagged
Shepard filter) would make every uniform density a fixed point: a uniform compression would
change neither sum's ratio and raise no pressure. Mass is exact (m is fixed).
"""
from __future__ import annotations

from numba import njit

from sphfw.sdk import DensityPlugin, FieldSpec, Term

from .summation import density


@njit(inline="always")
def shepard_volume(i, j, r, w, xij, vij, gradw, rho, m, params):  # type: ignore[no-untyped-def]
    return m[j] / rho[j] * w


@njit(inline="always")
def normalise(i, rho, shepard_sum, params):  # type: ignore[no-untyped-def]
    # S = 0 where the sums skipped the particle (walls that act through wall terms only)
    return (rho[i] / shepard_sum[i] if shepard_sum[i] > 0.0 else rho[i],)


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
