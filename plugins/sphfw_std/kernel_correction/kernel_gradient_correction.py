"""Kernel gradient correction of Bonet & Lok (1999, Comput. Methods Appl. Mech. Engrg. 180,
97-115, eq 44-45; the renormalisation of Randles & Libersky 1996):

grad~_i W_ij = L_i grad_i W_ij,   L_i = [sum_j V_j grad_i W_ij ⊗ (x_j - x_i)]^-1,   V_j = m_j / rho_j,

which makes every SPH gradient of the difference form, sum_j V_j (f_j - f_i) grad~_i W_ij, exact
for a linear field f on any particle distribution, at a free surface or a wall included (the
plain gradient is exact only on a full, symmetric stencil). The corrected gradient replaces
grad_i W_ij in every force term (pressure gradient, viscosity, density rate, ...), so the
correction composes with any scheme.

``form`` chooses how the pair uses the two particles' matrices:

* ``"particle"`` (Bonet & Lok's, default): L_i grad_i W_ij, first-order consistent at i. The pair
  terms are no longer antisymmetric: linear momentum is kept only as far as L_i = L_j.
* ``"symmetric"``: (L_i + L_j) / 2 grad_i W_ij, antisymmetric in i and j like grad_i W_ij, so
  every conservative pair term stays conservative (momentum to round-off); consistency is then
  only approximate where L varies between neighbours.

The matrix is a sum over every neighbour that takes part in the sums (walls too, for walls in
the sums), built in a neighbour pass from the plain kernel gradient and inverted in a particle
pass. Where it is nearly singular (|det| below 1e-3 of the product of its row norms: a particle
with neighbours on one line only, or none) the gradient is left uncorrected.

Walls that act through forces only (``walls_in_sums = False``: ``monaghan_repulsive``,
``monaghan_kajtar``) are refused: the fluid next to them has a truncated stencil under the full
hydrostatic pressure, and the correction scales up the zeroth-order residue of the symmetric
pressure gradient there, which points into the wall (measured: with ``cspm`` a particle got 1.1 dx
into a Monaghan-Kajtar wall within 150 steps of the resting tank).
"""
from __future__ import annotations

from typing import Literal, NamedTuple

import numpy as np
from numba import njit
from pydantic import Field

from sphfw.sdk import (
    WALLS_IN_SUMS,
    FieldSpec,
    KernelCorrectionPlugin,
    Parameters,
    Requirement,
    SceneContext,
    Term,
    outer,
    pair_matrix_product,
    scaled,
    solve_small,
)

SINGULAR = 1e-3
"""|det| / (product of the row norms) below which the moment matrix counts as singular."""
UNIT_VECTORS = np.eye(4)


@njit(inline="always")
def moment_matrix(i, j, r, w, xij, vij, gradw, rho, m, params):  # type: ignore[no-untyped-def]
    # V_j grad_i W_ij ⊗ (x_j - x_i), with x_j - x_i = -xij
    return scaled(outer(gradw, xij), -m[j] / rho[j])


@njit(inline="always")
def _entry(columns, k, d):  # type: ignore[no-untyped-def]
    """Entry k (row-major over d x d) of the matrix with the given columns; 0 beyond d x d."""
    if k >= d * d:
        return 0.0
    return columns[k % d][k // d]


@njit
def inverse(i, kernel_moments, params):  # type: ignore[no-untyped-def]
    """L_i = A_i^-1 column by column (the identity where A_i is singular)."""
    a = kernel_moments[i]
    d = a.shape[0]
    ok0, c0 = solve_small(a, UNIT_VECTORS[0, :d], SINGULAR)
    ok1, c1 = solve_small(a, UNIT_VECTORS[1, :d], SINGULAR)
    ok2, c2 = solve_small(a, UNIT_VECTORS[2, :d], SINGULAR)
    if not (ok0 and ok1 and ok2):  # solve_small returned the unit vectors themselves
        c0, c1, c2 = (1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 1.0, 0.0)
    columns = (c0, c1, c2)
    return ((_entry(columns, 0, d), _entry(columns, 1, d), _entry(columns, 2, d), _entry(columns, 3, d),
             _entry(columns, 4, d), _entry(columns, 5, d), _entry(columns, 6, d), _entry(columns, 7, d),
             _entry(columns, 8, d)),)  # 9 entries: enough for 3D, read up to d x d


@njit(inline="always")
def corrected_gradient(i, j, r, w, xij, vij, gradw, kernel_correction, params):  # type: ignore[no-untyped-def]
    """(w_i L_i + w_j L_j) grad_i W_ij with w_j = 0 (particle form) or 1/2 (symmetric form)."""
    return pair_matrix_product(kernel_correction, i, j, 1.0 - params.weight_j, params.weight_j, gradw)


class KernelGradientCorrectionRuntime(NamedTuple):
    weight_j: float
    """The weight of L_j in the pair's matrix: 0 (particle form) or 1/2 (symmetric form)"""


class KernelGradientCorrectionParameters(Parameters):
    form: Literal["particle", "symmetric"] = Field(
        "particle", json_schema_extra={"unit": "-"},
        description="L_i grad W (first-order consistent) or (L_i + L_j)/2 grad W (conservative)")


class KernelGradientCorrection(KernelCorrectionPlugin):
    __doc__ = __doc__
    Parameters = KernelGradientCorrectionParameters
    inverse = staticmethod(inverse)

    def terms(self) -> list[Term]:
        return [
            Term(stage="sum", func=moment_matrix, reads=("rho", "m"), target="kernel_moments"),
            Term(stage="particle", func=type(self).inverse, reads=("kernel_moments",), writes=("kernel_correction",)),
            Term(stage="gradient", func=corrected_gradient, reads=("kernel_correction",)),
        ]

    def auxiliary_fields(self) -> list[FieldSpec]:
        return [
            FieldSpec("kernel_moments", ("dim", "dim"), "A_i = sum_j V_j grad_i W_ij ⊗ (x_j - x_i)"),
            FieldSpec("kernel_correction", ("dim", "dim"), "the correction matrix applied to grad_i W_ij"),
        ]

    def requirements(self) -> list[Requirement]:
        return [Requirement("capability", WALLS_IN_SUMS, family="boundary",
                            why="corrects the kernel gradient from kernel sums, which next to walls acting through "
                                "forces only push fluid into them")]

    def runtime_parameters(self, ctx: SceneContext) -> KernelGradientCorrectionRuntime:
        return KernelGradientCorrectionRuntime(0.5 if self.params.form == "symmetric" else 0.0)  # type: ignore[attr-defined]
