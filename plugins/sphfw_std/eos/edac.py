"""Entropically damped artificial compressibility, EDAC (Ramachandran & Puri 2019, Computers &
Fluids 179, eqs 8 and 19): the pressure is evolved by its own equation instead of following
the density,

dp_i/dt = rho_i c0^2 sum_j (m_j / rho_j) v_ij . grad_i W_ij
          + sum_j (m_j / rho_j) 2 nu_e (p_i - p_j) x_ij . grad_i W_ij / (r_ij^2 + eta^2),

i.e. dp/dt = -rho c0^2 div v + nu_e lap p, with the damping viscosity nu_e = alpha_e h c0 / 8
(alpha_e = 0.5 as in the paper), eta^2 = 0.01 h_ij^2 and the Laplacian of Morris, Fox & Zhu
(1997). The sound speed stays c0. A barotropic start (hydrostatic or from a block's pressure)
sets the initial p through the linear law p = c0^2 (rho - rho0) inverted. Wall particles evolve
their pressure like fluid particles (dynamic walls).
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit
from pydantic import Field

from sphfw.sdk import Parameters, SceneContext, Term, dot

from ._weakly_compressible import WeaklyCompressibleEOS


@njit(inline="always")
def constant_sound_speed(i, params):  # type: ignore[no-untyped-def]
    return (params.c0,)


@njit(inline="always")
def pressure_rate(i, j, r, w, xij, vij, gradw, rho, p, m, h, params):  # type: ignore[no-untyped-def]
    c0, damping = params.c0, params.damping
    hij = 0.5 * (h[i] + h[j])
    volume = m[j] / rho[j]
    compression = rho[i] * c0 * c0 * volume * dot(vij, gradw)
    diffusion = volume * 2.0 * damping * (p[i] - p[j]) * dot(xij, gradw) / (r * r + 0.01 * hij * hij)
    return compression + diffusion


@njit(inline="always")
def wall_state(i, p, rho, params):  # type: ignore[no-untyped-def]
    """EDAC's density does not follow its pressure: a wall keeps its density and c0."""
    return p[i], rho[i], params.c0


class EDACParameters(Parameters):
    c0: float | None = Field(None, gt=0, json_schema_extra={"unit": "m/s"},
                                description="artificial sound speed (m/s); default 10 sqrt(2 g H)")
    alpha: float = Field(0.5, gt=0.0, le=5.0, json_schema_extra={"unit": "1"},
                         description="alpha_e of the damping viscosity nu_e = alpha_e h c0 / 8")


class EDACRuntime(NamedTuple):
    c0: float
    damping: float
    """nu_e = alpha_e h c0 / 8"""


class EDAC(WeaklyCompressibleEOS):
    __doc__ = __doc__
    Parameters = EDACParameters

    def shared_parameters(self) -> tuple[float, float]:
        return (0.0, -np.inf)

    def terms(self) -> list[Term]:
        return [
            Term(stage="particle", func=constant_sound_speed, writes=("c",)),
            Term(stage="force", func=pressure_rate, reads=("rho", "p", "m", "h"), target="dp", rate_of="p"),
            self.wall_state_term(),
        ]

    wall_state = staticmethod(wall_state)

    def runtime_parameters(self, ctx: SceneContext) -> EDACRuntime:
        c0 = ctx.sound_speed
        return EDACRuntime(c0, self.params.alpha * ctx.h * c0 / 8.0)  # type: ignore[attr-defined]

    def density_for_pressure(self, p: np.ndarray, ctx: SceneContext) -> np.ndarray:
        return ctx.rho0 + p / ctx.sound_speed**2

    def start(self, fields: dict[str, np.ndarray], ctx: SceneContext) -> None:
        """p is evolved, not computed from rho: start it from the initial density."""
        fields["p"][:] = ctx.sound_speed**2 * (fields["rho"] - ctx.rho0)
