"""delta-SPH density diffusion of Antuono, Colagrossi, Marrone & Molteni (2010, Comput. Phys.
Commun. 181, 532-549, eq 5-6), with the renormalised density gradient:

D rho_i / Dt += delta h_ij c0 sum_j psi_ij . grad_i W_ij V_j,
psi_ij = 2 (rho_j - rho_i) x_ji / |x_ji|^2 - (<grad rho>^L_i + <grad rho>^L_j),
<grad rho>^L_i = L_i sum_j (rho_j - rho_i) grad_i W_ij V_j,
L_i = [sum_j grad_i W_ij ⊗ x_ji V_j]^-1, V_j = m_j / rho_j, x_ji = x_j - x_i.

The renormalisation matrix L_i (Randles & Libersky 1996) makes the gradient exact for a linear
density field even where the stencil is truncated (free surface, walls). For a linear field,
2 (rho_j - rho_i) x_ji / |x_ji|^2 - 2 grad rho is perpendicular to x_ji and so to grad_i W_ij:
psi_ij . grad_i W_ij = 0 pair by pair, and the term leaves a hydrostatic density profile alone,
where Molteni & Colagrossi's diffuses it at truncated stencils. The pair summand times V_i is
antisymmetric in i and j, so sum_i V_i D_i = 0: the volume integral of rho is kept.

Two passes come before the force pass: a neighbour pass summing the matrix and the raw gradient,
and a particle pass solving for <grad rho>^L. Where the matrix is nearly singular (a particle
whose fluid neighbours lie on one line: |det| below 1e-3 of the product of its row norms) the
raw gradient is used. As for ``molteni_colagrossi``, only fluid-fluid pairs of one material count, in the gradient and
in the diffusion. delta is dimensionless (0.1 usual), c0 the EOS reference sound speed, h_ij the pair
mean. Needs ``density: continuity``.
"""
from __future__ import annotations

from typing import ClassVar

from numba import njit

from sphfw.sdk import (
    FLUID,
    FieldSpec,
    Term,
    dot,
    outer,
    scaled,
    solve_small,
)

from .molteni_colagrossi import MolteniColagrossi

SINGULAR = 1e-3
"""|det| / (product of the row norms) below which the renormalisation matrix counts as singular."""


@njit(inline="always")
def moment_matrix(i, j, r, w, xij, vij, gradw, rho, m, kind, params):  # type: ignore[no-untyped-def]
    fluid_pair = kind[i] == FLUID and kind[j] == FLUID
    # grad_i W_ij ⊗ x_ji V_j with x_ji = -x_ij
    return scaled(outer(gradw, xij), -m[j] / rho[j] if fluid_pair else 0.0)


@njit(inline="always")
def raw_gradient(i, j, r, w, xij, vij, gradw, rho, m, kind, params):  # type: ignore[no-untyped-def]
    fluid_pair = kind[i] == FLUID and kind[j] == FLUID
    return scaled(gradw, (rho[j] - rho[i]) * m[j] / rho[j] if fluid_pair else 0.0)


@njit
def renormalised_gradient(i, density_moments, density_raw_gradient, params):  # type: ignore[no-untyped-def]
    ok, gradient = solve_small(density_moments[i], density_raw_gradient[i], SINGULAR)
    return (gradient,)  # a 4-tuple, zero beyond the dimension


@njit(inline="always")
def density_diffusion(i, j, r, w, xij, vij, gradw, rho, m, h, kind, density_gradient, params):  # type: ignore[no-untyped-def]
    delta, c0 = params.delta, params.c0
    if kind[i] != FLUID or kind[j] != FLUID or r <= 0.0:  # coincident particles: gradw = 0
        return 0.0
    # 2 (rho_j - rho_i) x_ji . gradw / r^2 with x_ji = -x_ij
    psi_dot_gradw = 2.0 * (rho[i] - rho[j]) * dot(xij, gradw) / (r * r)
    for k in range(len(gradw)):
        psi_dot_gradw -= (density_gradient[i, k] + density_gradient[j, k]) * gradw[k]
    return delta * 0.5 * (h[i] + h[j]) * c0 * psi_dot_gradw * m[j] / rho[j]


class Antuono(MolteniColagrossi):
    __doc__ = __doc__
    name: ClassVar[str] = "antuono"

    def terms(self) -> list[Term]:
        fluid_sums = ("rho", "m", "kind")
        return [
            Term(stage="sum", func=moment_matrix, reads=fluid_sums, target="density_moments", within_material=True),
            Term(stage="sum", func=raw_gradient, reads=fluid_sums, target="density_raw_gradient", within_material=True),
            Term(stage="particle", func=renormalised_gradient, reads=("density_moments", "density_raw_gradient"),
                 writes=("density_gradient",)),
            Term(stage="force", func=density_diffusion, reads=("rho", "m", "h", "kind", "density_gradient"),
                 target="drho", within_material=True),
        ]

    def auxiliary_fields(self) -> list[FieldSpec]:
        return [
            FieldSpec("density_moments", ("dim", "dim"), "sum_j grad_i W_ij ⊗ x_ji V_j over fluid neighbours"),
            FieldSpec("density_raw_gradient", ("dim",), "sum_j (rho_j - rho_i) grad_i W_ij V_j"),
            FieldSpec("density_gradient", ("dim",), "renormalised density gradient <grad rho>^L"),
        ]
