"""Mie-Grueneisen equation of state referenced to the shock Hugoniot, for water under strong
shocks (Menikoff & Plohr 1989, section 2.2; the form of Arienti, Morano & Shepherd 2004,
GALCIT FM99-8, eqs 3-6, with Gamma rho = Gamma0 rho_ref constant):

p = p_ref(rho) + Gamma0 rho_ref e,

with e the specific internal energy (evolved by the energy equation) and, for compression
(mu = rho / rho_ref - 1 >= 0), the reference curve the Hugoniot of the linear shock law
U_s = C + S u_p from the state (rho_ref, p = 0, e = 0):

p_H = rho_ref C^2 mu (1 + mu) / (1 - (S - 1) mu)^2,  e_H = p_H chi / (2 rho_ref),  chi = mu / (1 + mu),
p_ref = p_H - Gamma0 rho_ref e_H = p_H (1 - Gamma0 chi / 2);

for expansion (mu < 0) the acoustic line p_ref = rho_ref C^2 mu, which meets the compressed
branch with the same slope at mu = 0 (e_H is of order mu^2). The sound speed is
c^2 = p_ref'(rho) + Gamma0 rho_ref p / rho^2 (Menikoff & Plohr 1989, eq 2.4). The compressed
branch holds for mu < 1 / (S - 1), where the Hugoniot's pressure diverges.

The defaults C = 1480 m/s (water's sound speed near 20 C), S = 1.92 and Gamma0 = 0.1 are
illustrative values for water: published fits differ (S from 1.75 to 2.6, Gamma0 from 0.1 to 0.5,
some with higher-order terms in u_p); set them from the Hugoniot data you trust.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit
from pydantic import Field

from sphfw.sdk import Parameters, SceneContext

from ._energy_eos import EnergyEOS


@njit(inline="always")
def reference_curve(rho, params):  # type: ignore[no-untyped-def]
    """(p_ref, dp_ref / drho) at the density rho."""
    sound, slope, gruneisen, rho_ref = params.sound_speed, params.hugoniot_slope, params.gruneisen, params.rho_ref
    mu = rho / rho_ref - 1.0
    bulk = rho_ref * sound * sound
    if mu < 0.0:
        return bulk * mu, bulk / rho_ref
    denominator = 1.0 - (slope - 1.0) * mu
    hugoniot = bulk * mu * (1.0 + mu) / (denominator * denominator)
    hugoniot_slope = bulk * ((1.0 + 2.0 * mu) * denominator + 2.0 * (slope - 1.0) * mu * (1.0 + mu)) / denominator**3
    chi = mu / (1.0 + mu)
    factor = 1.0 - 0.5 * gruneisen * chi
    return hugoniot * factor, (hugoniot_slope * factor - hugoniot * 0.5 * gruneisen / (1.0 + mu) ** 2) / rho_ref


@njit(inline="always")
def mie_gruneisen_state(i, rho, e, params):  # type: ignore[no-untyped-def]
    gruneisen_rho = params.gruneisen * params.rho_ref
    p_ref, p_ref_slope = reference_curve(rho[i], params)
    p = p_ref + gruneisen_rho * e[i]
    return p, math.sqrt(max(p_ref_slope + gruneisen_rho * p / (rho[i] * rho[i]), 0.0))


class MieGruneisenParameters(Parameters):
    sound_speed: float = Field(1480.0, gt=0, json_schema_extra={"unit": "m/s"},
                               description="C, the bulk sound speed: intercept of the shock law U_s = C + S u_p")
    hugoniot_slope: float = Field(1.92, ge=1.0, le=5.0, json_schema_extra={"unit": "1"},
                                  description="S, slope of the shock law U_s = C + S u_p")
    gruneisen: float = Field(0.1, ge=0.0, le=3.0, json_schema_extra={"unit": "1"},
                             description="Gamma0, the Grueneisen coefficient at rho_ref")
    reference_density: float = Field(1000.0, gt=0, json_schema_extra={"unit": "kg/m^3"},
                                     description="rho_ref, the density at rest (p = 0, e = 0)")


class MieGruneisenRuntime(NamedTuple):
    sound_speed: float
    """C"""
    hugoniot_slope: float
    """S"""
    gruneisen: float
    """Gamma0"""
    rho_ref: float


class MieGruneisen(EnergyEOS):
    __doc__ = __doc__
    Parameters = MieGruneisenParameters
    state = staticmethod(mie_gruneisen_state)

    def constants(self) -> MieGruneisenRuntime:
        """(C, S, Gamma0, rho_ref), the run-time parameters of ``mie_gruneisen_state``."""
        p = self.params
        return MieGruneisenRuntime(p.sound_speed, p.hugoniot_slope, p.gruneisen, p.reference_density)  # type: ignore[attr-defined]

    def runtime_parameters(self, ctx: SceneContext) -> MieGruneisenRuntime:
        return self.constants()

    def reference_parts(self, rho: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        constants = self.constants()
        reference = np.array([reference_curve.py_func(value, constants)[0] for value in rho])
        return reference, np.full_like(rho, constants.gruneisen * constants.rho_ref)
