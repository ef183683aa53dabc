"""Smoothing length from each particle's own mass and density (Benz 1990; in this form e.g.
Price 2012, J. Comput. Phys. 231, h = h_fact (m / rho)^(1/D); review section 2.3):
h_i = min(h_factor (m_i / rho_i)^(1/D), h_max).

(m_i / rho_i)^(1/D) is the particle's spacing, so h keeps the number of neighbours within the
support constant as the fluid expands or is compressed. At the start m_i = rho_block dx_block^D
(simulation's ``_set_block_states``), so h_i = h_factor dx_block for every block, whatever the
scene's rho0: the form depends on nothing but the particle (h0 (rho0 / rho)^(1/D) with the
scene's h0 and rho0 gave a 1D gas block at rho = 0.5 in a scene left at rho0 = 1000 h = 2000 dx,
issue 35). h_max bounds it (``VariableSmoothingParameters``). Evaluated after the density and
before the equation of state each evaluation; wall particles keep their h.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from sphfw.sdk import FLUID, FieldSpec, SceneContext, SmoothingLengthPlugin, Term

from ._pair_average import (
    H_MAX_FIELD,
    VariableSmoothingParameters,
    h_max_field,
    set_h_max,
)


@njit(inline="always")
def smoothing_length(i, rho, m, h, h_max, kind, params):  # type: ignore[no-untyped-def]
    if kind[i] != FLUID:
        return (h[i],)
    return (min(params.h_factor * (m[i] / rho[i]) ** params.inverse_dimension, h_max[i]),)


class BenzDensityRuntime(NamedTuple):
    h_factor: float
    """The kernel's h_factor (ctx.h = h_factor scene.dx)"""
    inverse_dimension: float


class BenzDensity(SmoothingLengthPlugin):
    __doc__ = __doc__
    Parameters = VariableSmoothingParameters

    def terms(self) -> list[Term]:
        return [Term(stage="particle", func=smoothing_length, reads=("rho", "m", "h", H_MAX_FIELD, "kind"),
                     writes=("h",))]

    def auxiliary_fields(self) -> list[FieldSpec]:
        return [h_max_field()]

    def runtime_parameters(self, ctx: SceneContext) -> BenzDensityRuntime:
        return BenzDensityRuntime(ctx.h / ctx.dx, 1.0 / ctx.dimension)

    def start(self, fields: dict[str, np.ndarray], ctx: SceneContext) -> None:
        set_h_max(self.params, fields, ctx)  # type: ignore[arg-type]
