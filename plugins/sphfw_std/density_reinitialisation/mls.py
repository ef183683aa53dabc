"""First-order moving-least-squares re-initialisation of the density, every N steps (Colagrossi &
Landrini 2003, J. Comput. Phys. 191, 448-475, eq 20-22; Dilts 1999):

rho_i <- sum_j m_j W^MLS_ij,  W^MLS_ij = (beta_0 + beta_i . x_ij) W_ij,
(beta_0, beta_i) = A_i^-1 (1, 0, ..., 0),  A_i = sum_j W_ij V_j a_ij ⊗ a_ij,  a_ij = (1, x_ij),

over fluid neighbours, for fluid particles, with V_j = m_j / rho_j from the current evolved
density. The corrected kernel reproduces constant and linear fields exactly, also at a free
surface or a wall where the stencil is truncated, so a hydrostatic density profile survives the
filter while the noise is removed (the Shepard filter, zeroth order, bends the gradient there).
Where A_i is nearly singular (|det| below 1e-3 of the product of its row norms: neighbours on
one line) the particle falls back to the Shepard filter. The code uses a_ij = (1, x_ij / h_i), the same
kernel in better-scaled unknowns (beta_i h_i), so that A_i's entries are of order one. Wall particles keep their density. Needs
``density: continuity``; ``every`` is the number of steps between two re-initialisations.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from sphfw.sdk import (
    FLUID,
    DensityReinitialisationPlugin,
    FieldSpec,
    Requirement,
    Term,
    outer,
    scaled,
    solve_small,
)

from .._density_rate import evolved_density
from .shepard import ReinitialisationParameters

SINGULAR = 1e-3
"""|det| / (product of the row norms) below which the moment matrix counts as singular."""
FIRST_UNIT = np.array([1.0, 0.0, 0.0, 0.0])
"""(1, 0, ..., 0); numba freezes a global array into the compiled code, so slicing it allocates nothing."""


@njit(inline="always")
def moments(i, j, r, w, xij, vij, gradw, rho, m, h, kind, params):  # type: ignore[no-untyped-def]
    a = (1.0,) + scaled(xij, 1.0 / h[i])
    return scaled(outer(a, a), w * m[j] / rho[j] if kind[i] == FLUID and kind[j] == FLUID else 0.0)


@njit
def coefficients(i, mls_moments, params):  # type: ignore[no-untyped-def]
    ok, beta = solve_small(mls_moments[i], FIRST_UNIT[: mls_moments.shape[1]], SINGULAR)
    if not ok:  # Shepard: W / sum_j V_j W_ij, the (0, 0) moment
        volume = mls_moments[i, 0, 0]
        beta = (1.0 / volume if volume > 0.0 else 1.0, 0.0, 0.0, 0.0)
    return (beta,)


@njit(inline="always")
def corrected_density(i, j, r, w, xij, vij, gradw, m, h, kind, mls_coefficients, params):  # type: ignore[no-untyped-def]
    if kind[i] != FLUID or kind[j] != FLUID:
        return 0.0
    linear = mls_coefficients[i, 0]
    for k in range(len(xij)):
        linear += mls_coefficients[i, 1 + k] * xij[k] / h[i]
    return m[j] * w * linear


@njit(inline="always")
def reinitialised_density(i, rho, kind, mls_density, params):  # type: ignore[no-untyped-def]
    return (mls_density[i] if kind[i] == FLUID and mls_density[i] > 0.0 else rho[i],)


class MovingLeastSquares(DensityReinitialisationPlugin):
    __doc__ = __doc__
    Parameters = ReinitialisationParameters

    def terms(self) -> list[Term]:
        return [
            Term(stage="sum", func=moments, reads=("rho", "m", "h", "kind"), target="mls_moments", schedule="periodic"),
            Term(stage="particle", func=coefficients, reads=("mls_moments",), writes=("mls_coefficients",),
                 schedule="periodic"),
            Term(stage="sum", func=corrected_density, reads=("m", "h", "kind", "mls_coefficients"), target="mls_density",
                 schedule="periodic"),
            Term(stage="particle", func=reinitialised_density, reads=("rho", "kind", "mls_density"), writes=("rho",),
                 schedule="periodic"),
        ]

    def auxiliary_fields(self) -> list[FieldSpec]:
        return [
            FieldSpec("mls_moments", ("dim+1", "dim+1"), "A_i = sum_j W_ij V_j a_ij ⊗ a_ij, a_ij = (1, x_ij / h_i)"),
            FieldSpec("mls_coefficients", ("dim+1",), "(beta_0, beta_i) of the corrected kernel"),
            FieldSpec("mls_density", description="sum_j m_j W^MLS_ij"),
        ]

    def requirements(self) -> list[Requirement]:
        return [evolved_density("re-initialises an evolved density")]
