"""Density diffusion of Molteni & Colagrossi (2009, Comput. Phys. Commun. 180, 861-872):

D rho_i / Dt += delta h_ij c0 sum_j psi_ij . grad_i W_ij V_j,
psi_ij = 2 (rho_j - rho_i) x_ji / |x_ji|^2, V_j = m_j / rho_j, x_ji = x_j - x_i,

added to the continuity density rate (eq 16). Since grad_i W_ij = (dW/dr / r) x_ij points from i
to j for a decreasing kernel, x_ji . grad_i W_ij = -r dW/dr > 0: rho_i grows towards a denser
neighbour, and the sum is a discrete Laplacian of rho times delta h c0 (a diffusion). delta is
dimensionless (0.1 is the usual value); c0 is the EOS reference sound speed of the scene, h_ij the
pair mean. The sum over pairs of V_i D_i vanishes (the pair summand is antisymmetric in i and j),
so the term redistributes density without changing the volume integral of rho.

Only fluid-fluid pairs diffuse, and in a scene of several materials only pairs of one material
(across an interface the density jumps by physics): a wall particle neither gives nor receives a
diffusive flux. With
dynamic boundary particles the walls' density is a pressure device, not fluid density, and
diffusing it into the fluid would leak the wall's artificial compression; TrixiParticles.jl and
DualSPHysics' "Fourtakas (full)" option also keep wall pairs out (DualSPHysics' Molteni option
instead switches the whole term off for a fluid particle that has a wall neighbour). The price:
near a wall and at a free surface the fluid-only stencil is truncated, and this term then does
not vanish for a hydrostatic density profile, so it slowly diffuses the hydrostatic gradient
(see ``fourtakas``, which fixes that).

Needs a density rate to add to: ``density: continuity`` (summation density is rejected).
"""
from __future__ import annotations

from typing import ClassVar, NamedTuple

from numba import njit
from pydantic import Field

from sphfw.sdk import (
    FLUID,
    DensityDiffusionPlugin,
    Parameters,
    Requirement,
    SceneContext,
    Term,
    dot,
)

from .._density_rate import evolved_density


@njit(inline="always")
def density_diffusion(i, j, r, w, xij, vij, gradw, rho, m, h, kind, params):  # type: ignore[no-untyped-def]
    delta, c0 = params.delta, params.c0
    if kind[i] != FLUID or kind[j] != FLUID or r <= 0.0:  # coincident particles: gradw = 0
        return 0.0
    # psi_ij . grad_i W_ij with x_ji = -x_ij: 2 (rho_j - rho_i) x_ji . gradw / r^2
    psi_dot_gradw = 2.0 * (rho[i] - rho[j]) * dot(xij, gradw) / (r * r)
    return delta * 0.5 * (h[i] + h[j]) * c0 * psi_dot_gradw * m[j] / rho[j]


class DensityDiffusionParameters(Parameters):
    delta: float = Field(0.1, ge=0.0, le=1.0, json_schema_extra={"unit": "1"},
                         description="dimensionless diffusion coefficient (0.1 usual)")


class DensityDiffusionRuntime(NamedTuple):
    delta: float
    c0: float


class MolteniColagrossi(DensityDiffusionPlugin):
    __doc__ = __doc__
    Parameters = DensityDiffusionParameters
    name: ClassVar[str] = "molteni_colagrossi"

    def terms(self) -> list[Term]:
        return [Term(stage="force", func=density_diffusion, reads=("rho", "m", "h", "kind"), target="drho", within_material=True)]

    def runtime_parameters(self, ctx: SceneContext) -> tuple[float, ...]:
        return DensityDiffusionRuntime(self.params.delta, ctx.sound_speed)  # type: ignore[attr-defined]

    def requirements(self) -> list[Requirement]:
        return [evolved_density("adds to the density rate")]
