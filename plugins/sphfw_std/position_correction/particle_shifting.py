"""Fickian particle shifting (Lind, Xu, Stansby & Rogers 2012, J. Comput. Phys. 231, 1499-1523,
section 3; the shifting coefficient of Skillen, Lind, Stansby & Rogers 2013, Comput. Methods Appl.
Mech. Engrg. 265, 163-173):

particles move down the gradient of their own concentration, delta r_i = -D grad C_i with
D = A h |v_i| dt, so each step shifts a particle by a fraction of the distance it travels. As a
correction of the position rate (dx_i/dt = v_i + dx_i, dt cancels):

dx_i = -A h_i |v_i| sum_j V_j (1 + R (W_ij / W(dx))^n) grad_i W_ij,   V_j = m_j / rho_j,

with Lind et al.'s tensile term R = 0.2, n = 4, which pushes apart particles closer than dx
(W_ij > W(dx)) and keeps them from clustering, and A = 2 (1 <= A <= 6 in Skillen et al.). On a
uniform lattice the sum vanishes. Walls that take part in the sums count in C, so particles are
not shifted into them. A shifted particle carries its velocity to a place where the flow's differs;
with ``correct_velocity`` (default) the rate of v gets the Taylor correction Lind et al. apply to
the shifted values, dv_i/dt += (delta u_i . grad) v_i = sum_j V_j (delta u_i . grad_i W_ij)(v_j - v_i),
with delta u_i from a neighbour pass before the force pass (this term is not antisymmetric:
momentum is conserved only as far as the shift is small). Densities are not corrected (with
summation density they follow the positions; with continuity density the error is first order
in the shift distance). With ``reference_speed`` U given, D = A h U dt for every particle: the form of
the delta+-SPH scheme (Sun, Colagrossi, Marrone & Zhang 2017, Comput. Methods Appl. Mech. Engrg.
315, 25-49: delta r = -CFL Ma (2h)^2 grad C per step, i.e. A = 4 with U = Ma c0), which also
shifts particles near stagnation points, where |v_i| vanishes and disorder starts. Near a free surface C falls and the shift points out of the fluid: this form is
for flows without a free surface (Lind et al. remove the normal component at the surface).
"""
from __future__ import annotations

import math
from typing import NamedTuple

from numba import njit
from pydantic import Field

from sphfw.sdk import (
    FieldSpec,
    Parameters,
    PositionCorrectionPlugin,
    SceneContext,
    Term,
    dot,
    row,
    scaled,
)


class ParticleShiftingParameters(Parameters):
    coefficient: float = Field(2.0, gt=0.0, le=6.0, json_schema_extra={"unit": "1"}, description="A in D = A h |v| dt")
    reference_speed: float | None = Field(
        None, gt=0.0, json_schema_extra={"unit": "m/s"},
        description="U (m/s): D = A h U dt for every particle instead of its own speed |v_i| "
                    "(the delta+-SPH form with U the largest flow speed); default the particle's speed")
    tensile_weight: float = Field(0.2, ge=0.0, le=1.0, json_schema_extra={"unit": "1"},
                                  description="R of the tensile term")
    tensile_exponent: float = Field(4.0, ge=1.0, le=8.0, json_schema_extra={"unit": "1"},
                                    description="n of the tensile term")
    correct_velocity: bool = Field(True, json_schema_extra={"unit": "-"},
                                   description="add (delta u . grad) v to dv/dt: the velocity a particle "
                                               "carries follows the flow field to where it is shifted")


class ParticleShiftingRuntime(NamedTuple):
    coefficient: float
    tensile_weight: float
    tensile_exponent: float
    w_dx: float
    """W(dx, h), the kernel at the initial spacing"""
    reference_speed: float
    """U, or 0 for each particle's own speed"""


@njit(inline="always")
def _shift_coefficient(i, j, w, v, rho, m, h, params):  # type: ignore[no-untyped-def]
    """a of the pair's contribution a grad_i W_ij to the shifting velocity of i."""
    speed = params.reference_speed
    if speed == 0.0:
        speed2 = 0.0
        for d in range(v.shape[1]):
            speed2 += v[i, d] * v[i, d]
        speed = math.sqrt(speed2)
    weight = 1.0 + params.tensile_weight * (w / params.w_dx) ** params.tensile_exponent
    return -params.coefficient * h[i] * speed * m[j] / rho[j] * weight


@njit(inline="always")
def shift_sum(i, j, r, w, xij, vij, gradw, v, rho, m, h, params):  # type: ignore[no-untyped-def]
    return scaled(gradw, _shift_coefficient(i, j, w, v, rho, m, h, params))


@njit(inline="always")
def shift_rate(i, j, r, w, xij, vij, gradw, v, rho, m, h, params):  # type: ignore[no-untyped-def]
    return _shift_coefficient(i, j, w, v, rho, m, h, params), 0.0, 0.0


@njit(inline="always")
def velocity_correction(i, j, r, w, xij, vij, gradw, rho, m, shift_velocity, params):  # type: ignore[no-untyped-def]
    """(delta u_i . grad) v_i = sum_j V_j (delta u_i . grad_i W_ij) (v_j - v_i): the c coefficient of v_ij."""
    return 0.0, 0.0, -m[j] / rho[j] * dot(row(shift_velocity, i, xij), gradw)


class ParticleShifting(PositionCorrectionPlugin):
    __doc__ = __doc__
    Parameters = ParticleShiftingParameters

    def terms(self) -> list[Term]:
        shift = Term(stage="force", func=shift_rate, reads=("v", "rho", "m", "h"), target="dx", directions=("gradw",))
        if not self.params.correct_velocity:  # type: ignore[attr-defined]
            return [shift]
        return [
            Term(stage="sum", func=shift_sum, reads=("v", "rho", "m", "h"), target="shift_velocity"),
            shift,
            Term(stage="force", func=velocity_correction, reads=("rho", "m", "shift_velocity"), target="dv",
                 directions=("vij",)),
        ]

    def auxiliary_fields(self) -> list[FieldSpec]:
        if not self.params.correct_velocity:  # type: ignore[attr-defined]
            return []
        return [FieldSpec("shift_velocity", ("dim",), "delta u_i, the shifting velocity, for the velocity correction")]

    def runtime_parameters(self, ctx: SceneContext) -> ParticleShiftingRuntime:
        p = self.params
        reference = float(p.reference_speed or 0.0)  # type: ignore[attr-defined]
        return ParticleShiftingRuntime(p.coefficient, p.tensile_weight, p.tensile_exponent, ctx.kernel_at_dx, reference)  # type: ignore[attr-defined]
