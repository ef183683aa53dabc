"""Tait equation of state for weakly compressible water (Monaghan 1994; Batchelor 1967).

p = B ((rho / rho0)^gamma - 1) + p_b, B = c0^2 rho0 / gamma, sound speed
c = c0 (rho / rho0)^((gamma - 1) / 2). By default c0 = 10 sqrt(2 g H), which keeps the Mach
number near 0.1 and density variations near 1 % for a fluid of height H (Monaghan 1994).
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit
from pydantic import Field

from sphfw.sdk import SceneContext, Term

from ._weakly_compressible import WeaklyCompressibleEOS, WeaklyCompressibleParameters


@njit(inline="always")
def pressure_and_sound_speed(i, rho, params):  # type: ignore[no-untyped-def]
    rho0, c0, gamma = params.rho0, params.c0, params.gamma
    ratio = rho[i] / rho0
    b = c0 * c0 * rho0 / gamma
    return max(b * (ratio**gamma - 1.0) + params.background, params.floor), c0 * ratio ** (0.5 * (gamma - 1.0))


@njit(inline="always")
def wall_state(i, p, rho, params):  # type: ignore[no-untyped-def]
    """The Tait law inverted at a given pressure, floored: rho = rho0 ((p - p_b) / B + 1)^(1/gamma)
    (a pressure below -B + p_b, where the density would vanish, gives rho = 0)."""
    rho0, c0, gamma = params.rho0, params.c0, params.gamma
    pressure = max(p[i], params.floor)
    b = c0 * c0 * rho0 / gamma
    ratio = max((pressure - params.background) / b + 1.0, 0.0) ** (1.0 / gamma)
    return pressure, rho0 * ratio, c0 * ratio ** (0.5 * (gamma - 1.0))


class TaitParameters(WeaklyCompressibleParameters):
    gamma: float = Field(7.0, ge=1.0, le=10.0, json_schema_extra={"unit": "1"}, description="polytropic exponent")


class TaitRuntime(NamedTuple):
    rho0: float
    c0: float
    gamma: float
    background: float
    floor: float


class Tait(WeaklyCompressibleEOS):
    __doc__ = __doc__
    Parameters = TaitParameters

    def density_for_pressure(self, p: np.ndarray, ctx: SceneContext) -> np.ndarray:
        gamma = self.params.gamma  # type: ignore[attr-defined]
        b = ctx.sound_speed**2 * ctx.rho0 / gamma
        return ctx.rho0 * (1.0 + p / b) ** (1.0 / gamma)

    def terms(self) -> list[Term]:
        return [Term(stage="particle", func=pressure_and_sound_speed, reads=("rho",), writes=("p", "c")),
                self.wall_state_term()]

    wall_state = staticmethod(wall_state)

    def runtime_parameters(self, ctx: SceneContext) -> TaitRuntime:
        return TaitRuntime(ctx.rho0, ctx.sound_speed, self.params.gamma, *self.shared_parameters())  # type: ignore[attr-defined]
