"""Smoothing length evolved with the flow (Benz 1990; Monaghan 1992 section 8):
dh_i/dt = (h_i / D) div v_i, with the SPH divergence
div v_i = -(1 / rho_i) sum_j m_j v_ij . grad_i W_ij (Monaghan 1992, eq 2.15),
integrated by the integrator with the other evolved fields, and bounded by h_max
(``VariableSmoothingParameters``): each evaluation sets h = min(h, h_max) after the density, so
a step starts from a bounded h and overshoots it by at most one step's growth in between. The
rate involves only the particle's own h and the flow, never the scene's rho0 or h0: h starts at
each block's h_factor dx. Wall particles keep their h.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from sphfw.sdk import FLUID, FieldSpec, SceneContext, SmoothingLengthPlugin, Term, dot

from ._pair_average import (
    H_MAX_FIELD,
    VariableSmoothingParameters,
    bounded_h,
    h_max_field,
    set_h_max,
)


@njit(inline="always")
def smoothing_length_rate(i, j, r, w, xij, vij, gradw, rho, m, h, kind, params):  # type: ignore[no-untyped-def]
    if kind[i] != FLUID:
        return 0.0
    return -h[i] * params.inverse_dimension / rho[i] * m[j] * dot(vij, gradw)


class ContinuityRuntime(NamedTuple):
    inverse_dimension: float


class Continuity(SmoothingLengthPlugin):
    __doc__ = __doc__
    Parameters = VariableSmoothingParameters

    def terms(self) -> list[Term]:
        return [Term(stage="particle", func=bounded_h, reads=("h", H_MAX_FIELD, "kind"), writes=("h",)),
                Term(stage="force", func=smoothing_length_rate, reads=("rho", "m", "h", "kind"), target="dh",
                     rate_of="h")]

    def auxiliary_fields(self) -> list[FieldSpec]:
        return [h_max_field()]

    def runtime_parameters(self, ctx: SceneContext) -> ContinuityRuntime:
        return ContinuityRuntime(1.0 / ctx.dimension)

    def start(self, fields: dict[str, np.ndarray], ctx: SceneContext) -> None:
        set_h_max(self.params, fields, ctx)  # type: ignore[arg-type]
