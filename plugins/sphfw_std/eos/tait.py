"""Tait equation of state for weakly compressible water (Monaghan 1994; Batchelor 1967).

p = B ((rho / rho0)^gamma - 1) + p_b, B = c0^2 rho0 / gamma, sound speed
c = c0 (rho / rho0)^((gamma - 1) / 2). By default c0 = 10 sqrt(2 g H), which keeps the Mach
number near 0.1 and density variations near 1 % for a fluid of height H (Monaghan 1994).
"""
from __future__ import annotations

import math
from typing import Optional

import numpy as np
from numba import njit
from pydantic import Field

from sphfw.errors import ConfigError
from sphfw.plugin import EOSPlugin, Parameters, SceneContext, Term


@njit(inline="always")
def pressure_and_sound_speed(i, rho, params):  # type: ignore[no-untyped-def]
    rho0, c0, gamma, background, floor = params
    ratio = rho[i] / rho0
    b = c0 * c0 * rho0 / gamma
    return max(b * (ratio**gamma - 1.0) + background, floor), c0 * ratio ** (0.5 * (gamma - 1.0))


def reference_sound_speed(c0: Optional[float], factor: float, ctx: SceneContext, key: str) -> float:
    """c0 as given, or ``factor`` times the free-fall speed sqrt(2 g H) of the scene."""
    if c0 is not None:
        return c0
    g = math.sqrt(sum(x * x for x in ctx.gravity))
    if g == 0.0:
        raise ConfigError(f"physics.eos.{key}: c0 must be given for a scene without gravity")
    return factor * math.sqrt(2.0 * g * ctx.fluid_height)


def pressure_floor(value: Optional[float]) -> float:
    """The floor as a run-time number: none is minus infinity, so a change never recompiles."""
    return -math.inf if value is None else value


class TaitParameters(Parameters):
    c0: Optional[float] = Field(None, gt=0, description="reference sound speed (m/s); default 10 sqrt(2 g H)")
    gamma: float = Field(7.0, ge=1.0, le=10.0, description="polytropic exponent")
    background_pressure: float = Field(0.0, description="pressure added everywhere (Pa)")
    pressure_floor: Optional[float] = Field(
        None, description="lowest pressure (Pa), e.g. 0 to remove tension at a free surface; default none"
    )


class Tait(EOSPlugin):
    __doc__ = __doc__
    Parameters = TaitParameters

    def sound_speed(self, ctx: SceneContext) -> float:
        return reference_sound_speed(self.params.c0, 10.0, ctx, "c0")  # type: ignore[attr-defined]

    def density_for_pressure(self, p: np.ndarray, ctx: SceneContext) -> np.ndarray:
        gamma = self.params.gamma  # type: ignore[attr-defined]
        b = ctx.sound_speed**2 * ctx.rho0 / gamma
        return ctx.rho0 * (1.0 + (p - self.params.background_pressure) / b) ** (1.0 / gamma)  # type: ignore[attr-defined]

    def terms(self) -> list[Term]:
        return [Term(stage="particle", func=pressure_and_sound_speed, reads=("rho",), writes=("p", "c"))]

    def runtime_parameters(self, ctx: SceneContext) -> tuple[float, ...]:
        p = self.params
        return (ctx.rho0, ctx.sound_speed, p.gamma, p.background_pressure, pressure_floor(p.pressure_floor))  # type: ignore[attr-defined]
