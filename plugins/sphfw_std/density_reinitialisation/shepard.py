"""Shepard filter of the density, every N steps (zeroth-order re-initialisation, as in SPHysics;
Colagrossi & Landrini 2003, J. Comput. Phys. 191, 448-475, sec. 2.4, discuss it beside MLS):

rho_i <- sum_j m_j W_ij / sum_j (m_j / rho_j) W_ij,

over fluid neighbours, for fluid particles, with the evolved rho_j of the current step. It
smooths the density noise continuity density accumulates and reproduces a uniform density
exactly, also where the stencil is truncated; a density gradient it reproduces only in the
interior (at a truncated stencil it pulls rho towards the interior values). Wall particles keep
their density (with dynamic boundary particles it is a pressure device, not fluid density).
Needs ``density: continuity``. ``every`` is the number of steps between two filters.
"""
from __future__ import annotations

from numba import njit
from pydantic import Field

from sphfw.sdk import (
    FLUID,
    DensityReinitialisationPlugin,
    FieldSpec,
    Parameters,
    Requirement,
    Term,
)

from .._density_rate import evolved_density


class ReinitialisationParameters(Parameters):
    every: int = Field(30, ge=1, json_schema_extra={"unit": "1"},
                       description="steps between two re-initialisations of the density")


@njit(inline="always")
def fluid_mass_sum(i, j, r, w, xij, vij, gradw, m, kind, params):  # type: ignore[no-untyped-def]
    return m[j] * w if kind[i] == FLUID and kind[j] == FLUID else 0.0


@njit(inline="always")
def fluid_volume_sum(i, j, r, w, xij, vij, gradw, rho, m, kind, params):  # type: ignore[no-untyped-def]
    return m[j] / rho[j] * w if kind[i] == FLUID and kind[j] == FLUID else 0.0


@njit(inline="always")
def filtered_density(i, rho, kind, shepard_mass, shepard_sum, params):  # type: ignore[no-untyped-def]
    if kind[i] != FLUID or not shepard_sum[i] > 0.0:
        return (rho[i],)
    return (shepard_mass[i] / shepard_sum[i],)


class Shepard(DensityReinitialisationPlugin):
    __doc__ = __doc__
    Parameters = ReinitialisationParameters

    def terms(self) -> list[Term]:
        return [
            Term(stage="sum", func=fluid_mass_sum, reads=("m", "kind"), target="shepard_mass", schedule="periodic"),
            Term(stage="sum", func=fluid_volume_sum, reads=("rho", "m", "kind"), target="shepard_sum", schedule="periodic"),
            Term(stage="particle", func=filtered_density, reads=("rho", "kind", "shepard_mass", "shepard_sum"),
                 writes=("rho",), schedule="periodic"),
        ]

    def auxiliary_fields(self) -> list[FieldSpec]:
        return [
            FieldSpec("shepard_mass", description="sum_j m_j W_ij over fluid neighbours"),
            FieldSpec("shepard_sum", description="sum_j (m_j / rho_j) W_ij over fluid neighbours"),
        ]

    def requirements(self) -> list[Requirement]:
        return [evolved_density("re-initialises an evolved density")]
