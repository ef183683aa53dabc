"""Monaghan's artificial viscosity with the time-dependent coefficient of Morris & Monaghan
(1997, J. Comput. Phys. 136, 41-50, section 3): each particle carries its own alpha, evolved by

d alpha_i / dt = -(alpha_i - alpha_min) / tau_i + S_i,   tau_i = h_i / (C c_i),
S_i = max(-div v_i, 0) (alpha_max - alpha_i),

so alpha rises towards alpha_max where the flow is compressed (a shock) and decays to alpha_min
over a few smoothing lengths' sound-crossing times elsewhere. div v_i = -sum_j V_j v_ij . grad_i W_ij
(V_j = m_j / rho_j) comes from a neighbour pass before the force pass; the rate is a particle term,
so any integrator advances alpha like the other evolved fields. The pair force is that of
``monaghan_artificial`` with alpha_ij = (alpha_i + alpha_j) / 2 and beta_ij = beta_ratio alpha_ij
(Morris & Monaghan: beta = 2 alpha), including the viscous heating with an energy equation.
Defaults: alpha_min = 0.1, alpha_max = 1, C = 0.2; particles start at alpha_min. Wall particles
keep alpha_min.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit
from pydantic import Field, model_validator

from sphfw.sdk import (
    FLUID,
    FieldSpec,
    Parameters,
    SceneContext,
    Term,
    ViscosityPlugin,
    dot,
)

from .monaghan_artificial import viscous_pressure


@njit(inline="always")
def velocity_divergence(i, j, r, w, xij, vij, gradw, rho, m, params):  # type: ignore[no-untyped-def]
    return -m[j] / rho[j] * dot(vij, gradw)


@njit(inline="always")
def alpha_rate(i, av_alpha, av_divergence, c, h, kind, params):  # type: ignore[no-untyped-def]
    if kind[i] != FLUID:
        return (0.0,)
    source = max(-av_divergence[i], 0.0) * (params.alpha_max - av_alpha[i])
    return (-(av_alpha[i] - params.alpha_min) * params.decay * c[i] / h[i] + source,)


@njit(inline="always")
def _pair_pressure(r, xij, vij, rho, c, h, i, j, av_alpha, beta_ratio):  # type: ignore[no-untyped-def]
    alpha = 0.5 * (av_alpha[i] + av_alpha[j])
    return viscous_pressure(r, xij, vij, rho, c, h, i, j, alpha, beta_ratio * alpha)


@njit(inline="always")
def acceleration(i, j, r, w, xij, vij, gradw, rho, c, h, m, av_alpha, params):  # type: ignore[no-untyped-def]
    return -m[j] * _pair_pressure(r, xij, vij, rho, c, h, i, j, av_alpha, params.beta_ratio), 0.0, 0.0


@njit(inline="always")
def heating(i, j, r, w, xij, vij, gradw, rho, c, h, m, kind, av_alpha, params):  # type: ignore[no-untyped-def]
    if kind[i] != FLUID:
        return 0.0
    return 0.5 * m[j] * _pair_pressure(r, xij, vij, rho, c, h, i, j, av_alpha, params.beta_ratio) * dot(vij, gradw)


class MorrisMonaghanSwitchParameters(Parameters):
    alpha_min: float = Field(0.1, ge=0.0, le=5.0, json_schema_extra={"unit": "1"}, description="alpha far from shocks")
    alpha_max: float = Field(1.0, gt=0.0, le=5.0, json_schema_extra={"unit": "1"},
                             description="alpha the source drives towards in compression")
    decay: float = Field(0.2, gt=0.0, le=1.0, json_schema_extra={"unit": "1"},
                         description="C in the decay time tau = h / (C c)")
    beta_ratio: float = Field(2.0, ge=0.0, le=10.0, json_schema_extra={"unit": "1"}, description="beta_ij / alpha_ij")

    @model_validator(mode="after")
    def _ordered(self) -> MorrisMonaghanSwitchParameters:
        if self.alpha_min > self.alpha_max:
            raise ValueError(f"alpha_min ({self.alpha_min}) must not exceed alpha_max ({self.alpha_max})")
        return self


class MorrisMonaghanSwitchRuntime(NamedTuple):
    alpha_min: float
    alpha_max: float
    decay: float
    beta_ratio: float


class MorrisMonaghanSwitch(ViscosityPlugin):
    __doc__ = __doc__
    Parameters = MorrisMonaghanSwitchParameters

    def terms(self) -> list[Term]:
        av = ("rho", "c", "h", "m")
        return [
            Term(stage="sum", func=velocity_divergence, reads=("rho", "m"), target="av_divergence"),
            Term(stage="particle", func=alpha_rate, reads=("av_alpha", "av_divergence", "c", "h", "kind"),
                 writes=("av_alpha_rate",), rate_of="av_alpha"),
            Term(stage="force", func=acceleration, reads=(*av, "av_alpha"), target="dv", directions=("gradw",)),
            Term(stage="force", func=heating, reads=(*av, "kind", "av_alpha"), target="de", requires=("e",)),
        ]

    def auxiliary_fields(self) -> list[FieldSpec]:
        return [
            FieldSpec("av_alpha", (), "the particle's artificial-viscosity coefficient alpha (evolved)"),
            FieldSpec("av_alpha_rate", (), "d alpha / dt"),
            FieldSpec("av_divergence", (), "div v = -sum_j V_j v_ij . grad_i W_ij"),
        ]

    def runtime_parameters(self, ctx: SceneContext) -> MorrisMonaghanSwitchRuntime:
        p = self.params
        return MorrisMonaghanSwitchRuntime(p.alpha_min, p.alpha_max, p.decay, p.beta_ratio)  # type: ignore[attr-defined]

    def start(self, fields: dict[str, np.ndarray], ctx: SceneContext) -> None:
        fields["av_alpha"][:] = self.params.alpha_min  # type: ignore[attr-defined]
