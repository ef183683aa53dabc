"""Transport-velocity formulation of Adami, Hu & Adams (2013, J. Comput. Phys. 241, 292-307,
eq 3, 10 and 13): particles are advected with a transport velocity v~ that differs from the
momentum velocity v by the push of a constant background pressure p_b,

v~_i = v_i + dt/2 a~_i,   a~_i = -(p_b / m_i) sum_j (V_i^2 + V_j^2) grad_i W_ij,   V = m / rho,

the half step of their kick-drift scheme: over a step a particle is displaced by dt^2/2 a~_i
more than its velocity carries it. A uniform p_b exerts no net force on a uniform particle
distribution, so a~ vanishes on a regular lattice and pushes particles towards uniform spacing
where it is not; it is what keeps weakly compressible SPH from clustering along the stagnation
lines of a vortex flow, without the tensile instability a pressure floor brings. The momentum
equation then gets the divergence of the stress the velocity difference carries (eq 13 and the
discretisation of eq 10):

dv_i/dt += (1 / m_i) sum_j (V_i^2 + V_j^2) (A_i + A_j)/2 . grad_i W_ij,   A = rho v ⊗ (v~ - v).

In sphfw's terms the position rate is dx/dt = v + dx with dx_i = v~_i - v_i = dt/2 a~_i, so the
plugin takes the step size (the ``dt`` field of its run-time parameters). Both sums run over fluid and wall neighbours
(walls that take part in the sums count in the particle distribution); a~ is computed once in a
neighbour pass for the stress term and again in the force pass for dx. Adami et al. take p_b
as the reference pressure of their equation of state; the default here is rho0 c0^2. Usable
with any viscosity and pressure gradient; like particle shifting, meant for flows without a free
surface (at a surface the background pressure pushes particles out of the fluid).
"""
from __future__ import annotations

from typing import NamedTuple

from numba import njit
from pydantic import Field

from sphfw.sdk import (
    FLUID,
    FieldSpec,
    Parameters,
    PositionCorrectionPlugin,
    SceneContext,
    Term,
    combined,
    dot,
    row,
    scaled,
)


@njit(inline="always")
def _push(i, j, rho, m, kind, params):  # type: ignore[no-untyped-def]
    """a with dt/2 a~_i = sum_j a grad_i W_ij (zero for a particle that does not move)."""
    if kind[i] != FLUID:
        return 0.0
    vi, vj = m[i] / rho[i], m[j] / rho[j]
    return -0.5 * params.dt * params.background_pressure / m[i] * (vi * vi + vj * vj)


@njit(inline="always")
def offset_sum(i, j, r, w, xij, vij, gradw, rho, m, kind, params):  # type: ignore[no-untyped-def]
    return scaled(gradw, _push(i, j, rho, m, kind, params))


@njit(inline="always")
def offset_rate(i, j, r, w, xij, vij, gradw, rho, m, kind, params):  # type: ignore[no-untyped-def]
    return _push(i, j, rho, m, kind, params), 0.0, 0.0


@njit(inline="always")
def stress_acceleration(i, j, r, w, xij, vij, gradw, v, rho, m, transport_offset, params):  # type: ignore[no-untyped-def]
    """(1/m_i)(V_i^2 + V_j^2) (A_i + A_j)/2 . gradw with A . g = rho v (delta . g), delta = v~ - v."""
    vi, vj = m[i] / rho[i], m[j] / rho[j]
    weight = 0.5 * (vi * vi + vj * vj) / m[i]
    along_i = rho[i] * dot(row(transport_offset, i, gradw), gradw)
    along_j = rho[j] * dot(row(transport_offset, j, gradw), gradw)
    return scaled(combined(scaled(row(v, i, gradw), along_i), row(v, j, gradw), along_j), weight)


class TransportVelocityParameters(Parameters):
    background_pressure: float | None = Field(
        None, gt=0.0, json_schema_extra={"unit": "Pa"},
        description="p_b (Pa); default rho0 c0^2 with c0 the EOS reference sound speed")
    stress_term: bool = Field(True, json_schema_extra={"unit": "-"},
                              description="add the divergence of A = rho v (v~ - v) to dv/dt (Adami et al.'s eq 10)")


class TransportVelocityRuntime(NamedTuple):
    background_pressure: float
    dt: float = 0.0
    """The step being taken (the evaluator fills it in)"""


class TransportVelocity(PositionCorrectionPlugin):
    __doc__ = __doc__
    Parameters = TransportVelocityParameters

    def terms(self) -> list[Term]:
        push = ("rho", "m", "kind")
        rate = Term(stage="force", func=offset_rate, reads=push, target="dx", directions=("gradw",))
        if not self.params.stress_term:  # type: ignore[attr-defined]
            return [rate]
        return [
            Term(stage="sum", func=offset_sum, reads=push, target="transport_offset"),
            rate,
            Term(stage="force", func=stress_acceleration, reads=("v", "rho", "m", "transport_offset"), target="dv",
                 dv_form="vector"),
        ]

    def auxiliary_fields(self) -> list[FieldSpec]:
        if not self.params.stress_term:  # type: ignore[attr-defined]
            return []
        return [FieldSpec("transport_offset", ("dim",), "v~ - v = dt/2 a~, the transport velocity's offset")]

    def runtime_parameters(self, ctx: SceneContext) -> TransportVelocityRuntime:
        p_b = self.params.background_pressure  # type: ignore[attr-defined]
        return TransportVelocityRuntime(float(p_b if p_b is not None else ctx.rho0 * ctx.sound_speed**2))
