"""Repulsive wall particles (Monaghan 1994; review eq 19 in the form of Liu & Liu 2003, eq 4.93).

A wall particle j acts on a fluid particle i only through the central force per unit mass
PB_ij = D ((r0/r_ij)^n1 - (r0/r_ij)^n2) x_ij / r_ij^2 for r_ij < r0 and zero beyond, with
n1 = 12, n2 = 4, r0 the initial spacing and D of the order of the largest squared speed.

The review prints n2 = 14 and the condition as r0/r_ij <= 1; taken literally either makes the
force pull fluid into the wall (n2 > n1 makes the bracket negative inside r0; r0/r <= 1 acts
only beyond r0 where the bracket is negative). sphfw uses Liu & Liu's n1 > n2 and r < r0, so
the force is zero at r0 and repulsive inside it; a test checks that it pushes outward.
Wall particles take no part in density sums, pressure or viscosity.

Not hydrostatically accurate next to a wall: the fluid there sees a truncated kernel and the wall
supplies no pressure, only this force. In the hydrostatic tank (docs/validation.md, "Wall
treatments compared") the bottom row's pressure is 20 % above rho g (H - z) and mid-depth 7.5 %
below while the column bounces on the force; impermeable (no leak in the tank or the dam break).
"""
from __future__ import annotations

from typing import NamedTuple

from numba import njit
from pydantic import Field, model_validator

from sphfw.sdk import BoundaryPlugin, Parameters, SceneContext, Term


@njit(inline="always")
def acceleration(i, j, r, w, xij, vij, gradw, params):  # type: ignore[no-untyped-def]
    strength, r0, n1, n2 = params.strength, params.r0, params.n1, params.n2
    if r >= r0 or r == 0.0:  # coincident particles have no direction to push along
        return 0.0, 0.0, 0.0
    ratio = r0 / r
    return 0.0, strength * (ratio**n1 - ratio**n2) / (r * r), 0.0


class MonaghanRepulsiveParameters(Parameters):
    strength: float | None = Field(None, gt=0, json_schema_extra={"unit": "m^2/s^2"},
                                   description="D (m^2/s^2); default c0^2/40, i.e. 5 g H for the default c0")
    r0: float | None = Field(None, gt=0, json_schema_extra={"unit": "m"},
                             description="cut-off distance (m); default the particle spacing dx")
    n1: float = Field(12.0, gt=0, json_schema_extra={"unit": "1"}, description="repulsive exponent")
    n2: float = Field(4.0, gt=0, json_schema_extra={"unit": "1"}, description="attractive exponent, below n1")

    @model_validator(mode="after")
    def _repulsive(self) -> MonaghanRepulsiveParameters:
        if self.n1 <= self.n2:
            raise ValueError(f"n1 ({self.n1}) must exceed n2 ({self.n2}) for the force to repel")
        return self


class MonaghanRepulsive(BoundaryPlugin):
    __doc__ = __doc__
    Parameters = MonaghanRepulsiveParameters
    walls_in_sums = False

    def terms(self) -> list[Term]:
        return [Term(stage="force", func=acceleration, target="dv", pairs="fluid_wall", directions=("xij",))]

    def runtime_parameters(self, ctx: SceneContext) -> tuple[float, ...]:
        return repulsive_parameters(self.params, ctx, default_r0=ctx.dx)  # type: ignore[arg-type]


class RepulsiveRuntime(NamedTuple):
    strength: float
    """D (m^2/s^2)"""
    r0: float
    n1: float
    n2: float


def repulsive_parameters(p: MonaghanRepulsiveParameters, ctx: SceneContext, default_r0: float) -> RepulsiveRuntime:
    """(D, r0, n1, n2) of the force, D defaulting to c0^2/40."""
    strength = p.strength if p.strength is not None else ctx.sound_speed**2 / 40.0
    r0 = p.r0 if p.r0 is not None else default_r0
    return RepulsiveRuntime(strength, r0, p.n1, p.n2)
