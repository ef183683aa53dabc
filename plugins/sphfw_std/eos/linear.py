"""Linear (artificial compressibility) equation of state (Morris, Fox & Zhu 1997, eq 10).

p = c0^2 (rho - rho0) + p_b, constant sound speed c = c0. Default c0 = 10 sqrt(2 g H).
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from sphfw.sdk import SceneContext, Term

from ._weakly_compressible import WeaklyCompressibleEOS, WeaklyCompressibleParameters


@njit(inline="always")
def pressure_and_sound_speed(i, rho, params):  # type: ignore[no-untyped-def]
    c0 = params.c0
    return max(c0 * c0 * (rho[i] - params.rho0) + params.background, params.floor), c0


@njit(inline="always")
def wall_state(i, p, rho, params):  # type: ignore[no-untyped-def]
    """The linear law inverted at a given pressure, floored: rho = rho0 + (p - p_b) / c0^2."""
    c0 = params.c0
    pressure = max(p[i], params.floor)
    return pressure, params.rho0 + (pressure - params.background) / (c0 * c0), c0


class LinearParameters(WeaklyCompressibleParameters):
    """c0 here is the constant sound speed (m/s)."""


class LinearRuntime(NamedTuple):
    rho0: float
    c0: float
    background: float
    floor: float


class Linear(WeaklyCompressibleEOS):
    __doc__ = __doc__
    Parameters = LinearParameters

    def density_for_pressure(self, p: np.ndarray, ctx: SceneContext) -> np.ndarray:
        return ctx.rho0 + p / ctx.sound_speed**2

    def terms(self) -> list[Term]:
        return [Term(stage="particle", func=pressure_and_sound_speed, reads=("rho",), writes=("p", "c")),
                self.wall_state_term()]

    wall_state = staticmethod(wall_state)

    def runtime_parameters(self, ctx: SceneContext) -> LinearRuntime:
        return LinearRuntime(ctx.rho0, ctx.sound_speed, *self.shared_parameters())
