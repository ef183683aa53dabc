"""Laminar viscosity plus the sub-particle-scale (SPS) turbulence model of Dalrymple & Rogers
(2006, Coastal Eng. 53, 141-147, section 2.3, after Gotoh, Shibahara & Sakai 2001), as used for
coastal flows:

dv_i/dt += (Morris, Fox & Zhu's laminar term, ``morris_laminar``)
           + sum_j m_j (tau_i / rho_i^2 + tau_j / rho_j^2) . grad_i W_ij,
tau^ab / rho = nu_t (2 S^ab - (2/3) S^cc delta^ab) - (2/3) C_I Delta^2 |S|^2 delta^ab,
nu_t = (C_s Delta)^2 |S|,   |S| = sqrt(2 S^ab S^ab),   S^ab = (d v^a / d x^b + d v^b / d x^a) / 2,

a Smagorinsky eddy viscosity with Yoshizawa's isotropic part, C_s = 0.12 and C_I = 0.0066 as
Dalrymple & Rogers, Delta the particle spacing. The velocity gradient is ``newtonian_stress``'s
neighbour pass (dv^b/dx^a = sum_j V_j (v_j - v_i)^b d_a W_ij), the SPS stress a particle pass,
the divergence the symmetric pair form, antisymmetric in i and j (momentum conserved). Over a
shear flow the eddy stress removes kinetic energy at the rate rho (C_s Delta)^2 |S|^3 per unit
volume (tests/test_laminar_sps.py checks it on the Taylor-Green field). Only the laminar nu
enters the diffusive time-step condition: nu_t follows the flow and is small where the
resolution suits the scene (nu_t << c0 h).
"""
from __future__ import annotations

import math
from typing import NamedTuple

from numba import njit
from pydantic import Field

from sphfw.sdk import FieldSpec, SceneContext, Term

from .morris_laminar import MorrisLaminar, MorrisLaminarParameters
from .newtonian_stress import stress_row, velocity_gradient


@njit(inline="always")
def _entry(g, k, d, eddy, isotropic):  # type: ignore[no-untyped-def]
    """Entry k (row-major over d x d) of tau / rho; 0 beyond d x d."""
    if k >= d * d:
        return 0.0
    a, b = k // d, k % d
    value = eddy * (g[a, b] + g[b, a])  # nu_t 2 S^ab
    return value + isotropic if a == b else value


@njit
def sps_stress(i, velocity_gradient, params):  # type: ignore[no-untyped-def]
    """tau_i / rho_i from the velocity gradient of particle i."""
    smagorinsky, yoshizawa = params.smagorinsky, params.yoshizawa
    g = velocity_gradient[i]
    d = g.shape[0]
    strain2 = 0.0
    divergence = 0.0
    for a in range(d):
        divergence += g[a, a]
        for b in range(d):
            s = 0.5 * (g[a, b] + g[b, a])
            strain2 += s * s
    strain_norm2 = 2.0 * strain2
    eddy = smagorinsky * math.sqrt(strain_norm2)
    isotropic = -2.0 / 3.0 * (eddy * divergence + yoshizawa * strain_norm2)
    return ((_entry(g, 0, d, eddy, isotropic), _entry(g, 1, d, eddy, isotropic), _entry(g, 2, d, eddy, isotropic),
             _entry(g, 3, d, eddy, isotropic), _entry(g, 4, d, eddy, isotropic), _entry(g, 5, d, eddy, isotropic),
             _entry(g, 6, d, eddy, isotropic), _entry(g, 7, d, eddy, isotropic), _entry(g, 8, d, eddy, isotropic)),)


@njit(inline="always")
def sps_acceleration(i, j, r, w, xij, vij, gradw, rho, m, sps_stress, params):  # type: ignore[no-untyped-def]
    wi, wj = m[j] / rho[i], m[j] / rho[j]  # tau / rho^2 = (tau / rho) / rho
    return (stress_row(sps_stress, i, j, 0, wi, wj, gradw), stress_row(sps_stress, i, j, 1, wi, wj, gradw),
            stress_row(sps_stress, i, j, 2, wi, wj, gradw))  # read up to the dimension


class LaminarSPSParameters(MorrisLaminarParameters):
    smagorinsky: float = Field(0.12, gt=0.0, le=1.0, json_schema_extra={"unit": "1"},
                               description="C_s of the eddy viscosity")
    yoshizawa: float = Field(0.0066, ge=0.0, le=1.0, json_schema_extra={"unit": "1"},
                             description="C_I of the isotropic SPS stress")
    filter_width: float | None = Field(None, gt=0.0, json_schema_extra={"unit": "m"},
                                       description="Delta (m); default the particle spacing dx")


class LaminarSPSRuntime(NamedTuple):
    nu: float
    smagorinsky: float
    """(C_s Delta)^2"""
    yoshizawa: float
    """C_I Delta^2"""


class LaminarSPS(MorrisLaminar):
    __doc__ = __doc__
    Parameters = LaminarSPSParameters

    def terms(self) -> list[Term]:
        return [
            *super().terms(),
            Term(stage="sum", func=velocity_gradient, reads=("rho", "m"), target="velocity_gradient"),
            Term(stage="particle", func=sps_stress, reads=("velocity_gradient",), writes=("sps_stress",)),
            Term(stage="force", func=sps_acceleration, reads=("rho", "m", "sps_stress"), target="dv", dv_form="vector"),
        ]

    def auxiliary_fields(self) -> list[FieldSpec]:
        return [
            FieldSpec("velocity_gradient", ("dim", "dim"), "(grad v)^ab = d v^b / d x^a"),
            FieldSpec("sps_stress", ("dim", "dim"), "tau / rho, the sub-particle-scale stress per unit density (m^2/s^2)"),
        ]

    def runtime_parameters(self, ctx: SceneContext) -> LaminarSPSRuntime:  # type: ignore[override]
        p = self.params
        width = p.filter_width if p.filter_width is not None else ctx.dx  # type: ignore[attr-defined]
        return LaminarSPSRuntime(float(p.nu), (p.smagorinsky * width) ** 2, p.yoshizawa * width**2)  # type: ignore[attr-defined]
