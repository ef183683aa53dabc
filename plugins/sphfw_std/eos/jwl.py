"""Jones-Wilkins-Lee equation of state of detonation products (Lee, Horning & Kury 1968; in the
form of Menikoff 2016, LA-UR-15-29536, eq 1; used for TNT by Liu, Liu, Zong & Lam 2003):

p = A (1 - omega eta / R1) exp(-R1 / eta) + B (1 - omega eta / R2) exp(-R2 / eta) + omega rho e,

with eta = rho / rho_ref the density relative to the unreacted explosive and e the specific
internal energy (J/kg), evolved by the energy equation. It is of the Mie-Grueneisen form with
Gamma = omega, so the sound speed is c^2 = (dp/drho)_e + omega p / rho, where

(dp/drho)_e = sum_k (C_k / rho_ref) exp(-R_k / eta) [R_k / eta^2 (1 - omega eta / R_k) - omega / R_k] + omega e,

C_1 = A, C_2 = B. The defaults are TNT's (Dobratz & Crawford 1985, LLNL Explosives Handbook,
UCRL-52997, table 8-3), the set Liu et al. (2003) use: A = 3.712e11 Pa, B = 3.231e9 Pa,
R1 = 4.15, R2 = 0.95, omega = 0.30, rho_ref = 1630 kg/m^3; the detonation energy
E0 = 7.0e9 J/m^3 (per unit volume of unreacted TNT) is the products' initial rho_ref e.

``detonation_origin`` makes the explosive burn by a programmed front (Wilkins 1964; as in
Liu, Liu, Zong & Lam 2003 for the TNT slab): every explosive particle starts at rest holding the
energy ``detonation_energy`` (e = E0 / rho_ref) at zero pressure, and turns into products, with
the JWL pressure, once the front, spreading from the origin at the detonation speed
``detonation_speed`` (TNT: D = 6930 m/s, Dobratz & Crawford 1985), has reached it:
p = F p_JWL with F = 1 where |x - origin| <= D t, else 0. The sound speed is the products'
everywhere (it bounds the time step before the front arrives).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit
from pydantic import Field

from sphfw.sdk import FLUID, ConfigError, Parameters, SceneContext, Term

from ._energy_eos import EnergyEOS


@njit(inline="always")
def cold_pressure(rho, params):  # type: ignore[no-untyped-def]
    """The two exponential terms of p and their slope (dp/drho at fixed e, without omega e) at the
    density rho (from the constants of ``JWLRuntime``)."""
    a, b, r1, r2, omega, rho_ref = params.a, params.b, params.r1, params.r2, params.omega, params.rho_ref
    eta = rho / rho_ref
    exp1 = math.exp(-r1 / eta)
    exp2 = math.exp(-r2 / eta)
    pressure = a * (1.0 - omega * eta / r1) * exp1 + b * (1.0 - omega * eta / r2) * exp2
    slope = (a * exp1 * (r1 / (eta * eta) * (1.0 - omega * eta / r1) - omega / r1)
             + b * exp2 * (r2 / (eta * eta) * (1.0 - omega * eta / r2) - omega / r2)) / rho_ref
    return pressure, slope


@njit(inline="always")
def jwl_state(i, rho, e, params):  # type: ignore[no-untyped-def]
    """(p, c) from the JWL constants of ``JWLRuntime``."""
    omega = params.omega
    cold, cold_slope = cold_pressure(rho[i], params)
    p = cold + omega * rho[i] * e[i]
    return p, math.sqrt(max(cold_slope + omega * e[i] + omega * p / rho[i], 0.0))


@njit
def jwl_detonation_state(i, rho, e, x, params):  # type: ignore[no-untyped-def]
    """(F p_JWL, c_JWL)."""
    p, c = jwl_state(i, rho, e, params)
    origin = (params.origin_x, params.origin_y, params.origin_z)
    distance2 = 0.0
    for d in range(x.shape[1]):
        distance2 += (x[i, d] - origin[d]) ** 2
    front = params.detonation_speed * params.time
    return (p if distance2 <= front * front else 0.0), c


class JWLRuntime(NamedTuple):
    """The JWL constants, then the programmed detonation's (unused without one)."""

    a: float
    b: float
    r1: float
    r2: float
    omega: float
    rho_ref: float
    origin_x: float = 0.0
    origin_y: float = 0.0
    origin_z: float = 0.0
    detonation_speed: float = 0.0
    time: float = 0.0
    """The simulated time (the evaluator fills it in)"""


class JWLParameters(Parameters):
    a: float = Field(3.712e11, gt=0, json_schema_extra={"unit": "Pa"}, description="A, first exponential's coefficient")
    b: float = Field(3.231e9, ge=0, json_schema_extra={"unit": "Pa"}, description="B, second exponential's coefficient")
    r1: float = Field(4.15, gt=0, json_schema_extra={"unit": "1"}, description="R1, first exponential's rate")
    r2: float = Field(0.95, gt=0, json_schema_extra={"unit": "1"}, description="R2, second exponential's rate")
    omega: float = Field(0.30, gt=0, le=2.0, json_schema_extra={"unit": "1"},
                         description="omega, the Grueneisen coefficient of the products")
    reference_density: float = Field(1630.0, gt=0, json_schema_extra={"unit": "kg/m^3"},
                                     description="rho_ref, the unreacted explosive's density (eta = rho / rho_ref)")
    detonation_origin: list[float] | None = Field(
        None, min_length=1, max_length=3, json_schema_extra={"unit": "m"},
        description="where a programmed detonation starts (one entry per dimension); default none: the "
                    "particles are products from the start")
    detonation_speed: float = Field(6930.0, gt=0, json_schema_extra={"unit": "m/s"},
                                    description="D, the speed of the programmed detonation front")
    detonation_energy: float = Field(7.0e9, gt=0, json_schema_extra={"unit": "J/m^3"},
                                     description="E0, the chemical energy per unit volume of unreacted explosive, "
                                                 "held by every particle until the front reaches it")


class JWL(EnergyEOS):
    __doc__ = __doc__
    Parameters = JWLParameters
    state = staticmethod(jwl_state)

    @property
    def detonates(self) -> bool:
        """Whether a programmed detonation front turns the explosive into products."""
        return self.params.detonation_origin is not None  # type: ignore[attr-defined]

    @property
    def needs_initial_pressure(self) -> bool:
        return not self.detonates

    def terms(self) -> list[Term]:
        if not self.detonates:
            return super().terms()
        return [Term(stage="particle", func=jwl_detonation_state, reads=("rho", "e", "x"), writes=("p", "c"))]

    def constants(self) -> JWLRuntime:
        """(A, B, R1, R2, omega, rho_ref), the run-time parameters of ``jwl_state``."""
        p = self.params
        return JWLRuntime(p.a, p.b, p.r1, p.r2, p.omega, p.reference_density)  # type: ignore[attr-defined]

    def runtime_parameters(self, ctx: SceneContext) -> JWLRuntime:
        p = self.params
        if p.detonation_origin is None:  # type: ignore[attr-defined]
            return self.constants()
        if len(p.detonation_origin) != ctx.dimension:  # type: ignore[attr-defined]
            raise ConfigError(f"physics.eos.detonation_origin: needs {ctx.dimension} coordinates "
                              f"(got {p.detonation_origin})")  # type: ignore[attr-defined]
        origin = [*p.detonation_origin, 0.0, 0.0][:3]  # type: ignore[attr-defined]
        return self.constants()._replace(origin_x=origin[0], origin_y=origin[1], origin_z=origin[2],
                                         detonation_speed=p.detonation_speed)  # type: ignore[attr-defined]

    def start(self, fields: dict[str, np.ndarray], ctx: SceneContext) -> None:
        """With a programmed detonation, every fluid particle is unreacted explosive holding E0."""
        if self.detonates:
            fluid = fields["kind"] == FLUID
            fields["e"][fluid] = self.initial_state(fields["rho"][fluid], fields["p"][fluid], ctx)[1]

    def initial_state(self, rho: np.ndarray, p: np.ndarray, ctx: SceneContext) -> tuple[np.ndarray, np.ndarray]:
        """Products at the pressure ``p``; with a programmed detonation, unreacted explosive holding
        e = E0 / rho_ref (its pressure is zero until the front arrives)."""
        if self.params.detonation_origin is None:  # type: ignore[attr-defined]
            return super().initial_state(rho, p, ctx)
        return rho, np.full_like(rho, self.params.detonation_energy / self.params.reference_density)  # type: ignore[attr-defined]

    def reference_parts(self, rho: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        constants = self.constants()
        cold = np.array([cold_pressure.py_func(value, constants)[0] for value in rho])
        return cold, constants.omega * rho
