"""Linear (artificial compressibility) equation of state (Morris, Fox & Zhu 1997, eq 10).

p = c0^2 (rho - rho0) + p_b, constant sound speed c = c0. Default c0 = 10 sqrt(2 g H).
"""
from __future__ import annotations

from typing import Optional

import numpy as np
from numba import njit
from pydantic import Field

from sphfw.plugin import EOSPlugin, Parameters, SceneContext, Term

from .tait import pressure_floor, reference_sound_speed


@njit(inline="always")
def pressure_and_sound_speed(i, rho, params):  # type: ignore[no-untyped-def]
    rho0, c0, background, floor = params
    return max(c0 * c0 * (rho[i] - rho0) + background, floor), c0


class LinearParameters(Parameters):
    c0: Optional[float] = Field(None, gt=0, description="sound speed (m/s); default 10 sqrt(2 g H)")
    background_pressure: float = Field(0.0, description="pressure added everywhere (Pa)")
    pressure_floor: Optional[float] = Field(
        None, description="lowest pressure (Pa), e.g. 0 to remove tension at a free surface; default none"
    )


class Linear(EOSPlugin):
    __doc__ = __doc__
    Parameters = LinearParameters

    def sound_speed(self, ctx: SceneContext) -> float:
        return reference_sound_speed(self.params.c0, 10.0, ctx, "c0")  # type: ignore[attr-defined]

    def density_for_pressure(self, p: np.ndarray, ctx: SceneContext) -> np.ndarray:
        return ctx.rho0 + (p - self.params.background_pressure) / ctx.sound_speed**2  # type: ignore[attr-defined]

    def terms(self) -> list[Term]:
        return [Term(stage="particle", func=pressure_and_sound_speed, reads=("rho",), writes=("p", "c"))]

    def runtime_parameters(self, ctx: SceneContext) -> tuple[float, ...]:
        p = self.params
        return (ctx.rho0, ctx.sound_speed, p.background_pressure, pressure_floor(p.pressure_floor))  # type: ignore[attr-defined]
