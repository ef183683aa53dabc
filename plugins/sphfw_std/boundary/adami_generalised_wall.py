"""Generalised wall boundary condition of Adami, Hu & Adams (2012, J. Comput. Phys. 231, 7057).

Wall particles are fixed dummy particles that take part in every interior sum, like dynamic
particles, but their state is not evolved: each evaluation sets it from the fluid around them.
Over the fluid neighbours f of a wall particle w (r_wf = x_w - x_f):

* pressure from the local force balance at the wall (eq 27),
  p_w = (sum_f p_f W_wf + (g - a_w) . sum_f rho_f r_wf W_wf) / sum_f W_wf,
  so a fluid at rest under gravity sees the hydrostatic pressure continued into the wall;
* density from the equation of state at p_w (eq 28; the EOS's own inverse, so any weakly
  compressible EOS works);
* velocity from the smoothed fluid velocity v~_w = sum_f v_f W_wf / sum_f W_wf (eq 23) and the
  wall's prescribed velocity v_a: no slip, v_w = 2 v_a - v~_w (eq 22), so the velocity the
  viscous terms see vanishes relative to the wall on the wall surface; free slip mirrors the
  normal component of v~_w - v_a only, with the normal n = sum_f V_f grad_w W_wf (pointing into
  the fluid), so the tangential velocity carries no shear into the wall.

``no_suction`` floors p_w at 0 and at the largest tension among the wall particle's fluid
neighbours (``_no_suction``): for free-surface flows, where the wall would otherwise pull in the
film a surface leaves on it.

The prescribed velocity (a lid) is the wall's ``velocity`` in the scene, or its ``motion`` law's;
the wall's ``v`` field then holds the extrapolated velocity the pair terms use (also in
snapshots). a_w is the motion law's acceleration (a shaken tank, an oscillating piston), zero for
fixed walls and walls at constant velocity.
"""
from __future__ import annotations

from typing import Literal, NamedTuple

from numba import njit
from pydantic import Field

from sphfw.sdk import (
    WALL_ACCELERATION_FIELD,
    WALL_VELOCITY_FIELD,
    BoundaryPlugin,
    FieldSpec,
    Requirement,
    SceneContext,
    Term,
    combined,
    dot,
    padded_row,
    row,
    scaled,
)

from ._no_suction import TENSION_FIELD, NoSuction, floored


@njit(inline="always")
def kernel_weight(i, j, r, w, xij, vij, gradw, params):  # type: ignore[no-untyped-def]
    return w


@njit(inline="always")
def pressure_moment(i, j, r, w, xij, vij, gradw, p, rho, wall_acceleration, params):  # type: ignore[no-untyped-def]
    """p_f W_wf + rho_f ((g - a_w) . r_wf) W_wf."""
    gravity = (params.gx, params.gy, params.gz)
    body_force = 0.0
    for d in range(len(xij)):
        body_force += (gravity[d] - wall_acceleration[i, d]) * xij[d]
    return (p[j] + rho[j] * body_force) * w


@njit(inline="always")
def velocity_moment(i, j, r, w, xij, vij, gradw, v, params):  # type: ignore[no-untyped-def]
    return scaled(row(v, j, xij), w)


@njit(inline="always")
def normal_moment(i, j, r, w, xij, vij, gradw, rho, m, params):  # type: ignore[no-untyped-def]
    return scaled(gradw, m[j] / rho[j])


@njit(inline="always")
def _smoothed_velocity(i, weight, wall_fluid_velocity, wall_velocity):  # type: ignore[no-untyped-def]
    """(v~_w, v_a) as padded 3-tuples; v~_w = v_a for a wall particle without fluid neighbours."""
    prescribed = padded_row(wall_velocity, i)
    if weight[i] <= 0.0:
        return prescribed, prescribed
    return scaled(padded_row(wall_fluid_velocity, i), 1.0 / weight[i]), prescribed


@njit(inline="always")
def _pressure(i, weight, wall_pressure_sum, wall_fluid_tension, params):  # type: ignore[no-untyped-def]
    p_w = wall_pressure_sum[i] / weight[i] if weight[i] > 0.0 else 0.0
    return floored(p_w, i, wall_fluid_tension, params.no_suction > 0.0)


@njit  # not inlined: parfors mis-analyse an inlined (float, tuple) return
def no_slip_state(i, wall_weight, wall_pressure_sum, wall_fluid_tension, wall_fluid_velocity, wall_velocity, params):  # type: ignore[no-untyped-def]
    """(p_w, v_w) with v_w = 2 v_a - v~_w."""
    smoothed, prescribed = _smoothed_velocity(i, wall_weight, wall_fluid_velocity, wall_velocity)
    p_w = _pressure(i, wall_weight, wall_pressure_sum, wall_fluid_tension, params)
    return p_w, combined(scaled(prescribed, 2.0), smoothed, -1.0)


@njit  # not inlined: parfors mis-analyse an inlined (float, tuple) return
def free_slip_state(i, wall_weight, wall_pressure_sum, wall_fluid_tension, wall_fluid_velocity, wall_velocity,  # type: ignore[no-untyped-def]
                    wall_normal, params):
    """(p_w, v_w) with v_w = v~_w - 2 ((v~_w - v_a) . n) n / |n|^2."""
    smoothed, prescribed = _smoothed_velocity(i, wall_weight, wall_fluid_velocity, wall_velocity)
    normal = padded_row(wall_normal, i)
    norm2 = dot(normal, normal)
    normal_speed = dot(combined(smoothed, prescribed, -1.0), normal) / norm2 if norm2 > 0.0 else 0.0
    p_w = _pressure(i, wall_weight, wall_pressure_sum, wall_fluid_tension, params)
    return p_w, combined(smoothed, normal, -2.0 * normal_speed)


class AdamiGeneralisedWallParameters(NoSuction):
    slip: Literal["no_slip", "free_slip"] = Field(
        "no_slip", json_schema_extra={"unit": "-"},
        description="no_slip: v_w = 2 v_a - v~ (viscous flows, a lid); free_slip: only the normal "
                    "velocity is mirrored")


class AdamiGeneralisedWallRuntime(NamedTuple):
    gx: float
    gy: float
    gz: float
    """The body acceleration g, padded with zeros to three components."""
    no_suction: float
    """1.0 to floor the wall pressure (``no_suction``), 0.0 not to."""


class AdamiGeneralisedWall(BoundaryPlugin):
    __doc__ = __doc__
    Parameters = AdamiGeneralisedWallParameters
    walls_in_sums = True

    @property
    def free_slip(self) -> bool:
        return self.params.slip == "free_slip"  # type: ignore[attr-defined]

    def terms(self) -> list[Term]:
        sums = [
            Term(stage="sum", func=kernel_weight, target="wall_weight", pairs="wall_fluid"),
            Term(stage="sum", func=pressure_moment, reads=("p", "rho", WALL_ACCELERATION_FIELD), target="wall_pressure_sum",
                 pairs="wall_fluid"),
            Term(stage="sum", func=velocity_moment, reads=("v",), target="wall_fluid_velocity", pairs="wall_fluid"),
            *self.params.tension_terms(),  # type: ignore[attr-defined]
        ]
        reads = ("wall_weight", "wall_pressure_sum", TENSION_FIELD, "wall_fluid_velocity", WALL_VELOCITY_FIELD)
        if self.free_slip:
            sums.append(Term(stage="sum", func=normal_moment, reads=("rho", "m"), target="wall_normal", pairs="wall_fluid"))
            state = Term(stage="particle", func=free_slip_state, reads=(*reads, "wall_normal"), writes=("p", "v"), particles="wall")
        else:
            state = Term(stage="particle", func=no_slip_state, reads=reads, writes=("p", "v"), particles="wall")
        return [*sums, state]

    def auxiliary_fields(self) -> list[FieldSpec]:
        fields = [
            FieldSpec("wall_weight", (), "sum_f W_wf over a wall particle's fluid neighbours"),
            FieldSpec("wall_pressure_sum", (), "sum_f (p_f + rho_f (g - a_w) . r_wf) W_wf"),
            FieldSpec("wall_fluid_velocity", ("dim",), "sum_f v_f W_wf"),
            FieldSpec(WALL_VELOCITY_FIELD, ("dim",), "the wall's prescribed velocity v_a"),
            FieldSpec(WALL_ACCELERATION_FIELD, ("dim",), "the wall's prescribed acceleration a_w"),
            self.params.tension_field(),  # type: ignore[attr-defined]
        ]
        if self.free_slip:
            fields.append(FieldSpec("wall_normal", ("dim",), "sum_f V_f grad_w W_wf, pointing into the fluid"))
        return fields

    def runtime_parameters(self, ctx: SceneContext) -> AdamiGeneralisedWallRuntime:
        return AdamiGeneralisedWallRuntime(*ctx.gravity_xyz, float(self.params.no_suction))  # type: ignore[attr-defined]

    def requirements(self) -> list[Requirement]:
        return [Requirement("wall_state", "p", family="eos", why="sets the wall pressure from the fluid's (and the wall density from it)")]
