"""What the gas laws share (a helper module, not a plugin): the stiffened-gas law
p = (gamma - 1) rho e - gamma p_inf, of which the ideal gas is p_inf = 0 (Harlow & Amsden 1971;
Menikoff & Plohr 1989, eq 2.9), with c^2 = gamma (p + p_inf) / rho.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from sphfw.sdk import SceneContext

from ._energy_eos import EnergyEOS


@njit(inline="always")
def pressure_and_sound_speed(i, rho, e, params):  # type: ignore[no-untyped-def]
    gamma, p_inf = params.gamma, params.p_inf
    p = (gamma - 1.0) * rho[i] * e[i] - gamma * p_inf
    return p, math.sqrt(max(gamma * (p + p_inf) / rho[i], 0.0))


class GasRuntime(NamedTuple):
    gamma: float
    p_inf: float


class GasEOS(EnergyEOS):
    """Base of ``ideal_gas`` and ``stiffened_gas``: parameters ``gamma`` and ``stiffening``."""

    state = staticmethod(pressure_and_sound_speed)

    def stiffening(self) -> float:
        return 0.0

    @property
    def gamma(self) -> float:
        return float(self.params.gamma)  # type: ignore[attr-defined]

    def runtime_parameters(self, ctx: SceneContext) -> GasRuntime:
        return GasRuntime(self.gamma, self.stiffening())

    def reference_parts(self, rho: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.full_like(rho, -self.gamma * self.stiffening()), (self.gamma - 1.0) * rho
