"""Mirror ghost particles: Libersky et al. (1993, J. Comput. Phys. 109, 67) ghosts with the values
of Randles & Libersky (1996, Comput. Methods Appl. Mech. Eng. 139, 375), at fixed positions.

Ghost particles fill the layers behind planar walls and take part in every interior sum. Each
ghost carries the fluid state at its image across the wall, its *mirror point* x_m (across one
wall, or through a corner behind two or three), so the fluid near a wall sees the flow continued
symmetrically across it:

* pressure and density mirrored, p_g = p(x_m), rho_g from the EOS at p_g;
* velocity relative to the wall's prescribed velocity v_a reflected (``free_slip``: the normal
  components change sign) or reversed (``no_slip``: v_g = 2 v_a - v(x_m), so the velocity vanishes relative to the wall on
  its surface).

Libersky's ghosts are images of the moving fluid particles, generated anew as they move. Here the
ghosts stay where the scene builder lays them out (the wall layers on the fluid's lattice) and the
fluid state at their fixed mirror points is interpolated with the Shepard sum
phi(x_m) = sum_f phi_f V_f W(x_m - x_f) / sum_f V_f W(x_m - x_f), V_f = m_f / rho_f: the fixed
ghosts of Marrone et al. (2011, Comput. Methods Appl. Mech. Eng. 200, 1526, section 3.1), with a
zeroth- instead of their first-order interpolation. For a fluid on the lattice the two coincide;
the particle count stays fixed.

A mirrored pressure has zero normal gradient at the wall, so under gravity the fluid next to a
floor feels no hydrostatic support from below. ``pressure: hydrostatic`` adds the body-force term
of the normal momentum balance at a wall at rest, p_g = p(x_m) + rho(x_m) g . (x_g - x_m)
(Marrone et al. 2011, section 3.1), which continues the hydrostatic pressure into the wall.

``no_suction`` floors p_g at 0 and at the largest tension among the ghost's fluid neighbours
(``_no_suction``), so that a ghost never pulls fluid in (free-surface flows).

The scene builder gives each ghost its mirror point and the linear part M of its mirror map
(``sphfw.plugin.MIRROR_MAP_FIELD``): a reflection across each face of a box the ghost lies behind,
the point reflection -I through a corner, I - 2 n n^T across an oblique polyline segment. Free
slip maps the relative velocity with M, v_g = v_a + M (v(x_m) - v_a), which reflects the normal
components and keeps the tangential one.
"""
from __future__ import annotations

from typing import Literal, NamedTuple

from numba import njit
from pydantic import Field

from sphfw.sdk import (
    WALL_VELOCITY_FIELD,
    BoundaryPlugin,
    FieldSpec,
    Requirement,
    SceneContext,
    Term,
    row,
    scaled,
)

from ._no_suction import TENSION_FIELD, NoSuction, floored


@njit(inline="always")
def shepard_weight(i, j, r, w, xij, vij, gradw, rho, m, params):  # type: ignore[no-untyped-def]
    """V_f W(x_m - x_f)."""
    return m[j] / rho[j] * w


@njit(inline="always")
def pressure_moment(i, j, r, w, xij, vij, gradw, p, rho, m, params):  # type: ignore[no-untyped-def]
    return p[j] * m[j] / rho[j] * w


@njit(inline="always")
def density_moment(i, j, r, w, xij, vij, gradw, m, params):  # type: ignore[no-untyped-def]
    """rho_f V_f W = m_f W."""
    return m[j] * w


@njit(inline="always")
def velocity_moment(i, j, r, w, xij, vij, gradw, v, rho, m, params):  # type: ignore[no-untyped-def]
    return scaled(row(v, j, xij), m[j] / rho[j] * w)


@njit(inline="always")
def _ghost_velocity(i, d, mirror_map, mirror_weight, mirror_velocity, wall_velocity, no_slip):  # type: ignore[no-untyped-def]
    """Component d of v_g (0 beyond the dimension): v_a + M (v(x_m) - v_a) with the mirror map's
    linear part M (free slip), v_a - (v(x_m) - v_a) (no slip); v_a where no fluid is near x_m."""
    dim = mirror_map.shape[1]
    if d >= dim:
        return 0.0
    prescribed = wall_velocity[i, d]
    if mirror_weight[i] <= 0.0:
        return prescribed
    if no_slip:
        return 2.0 * prescribed - mirror_velocity[i, d] / mirror_weight[i]
    mapped = 0.0
    for e in range(dim):
        mapped += mirror_map[i, d, e] * (mirror_velocity[i, e] / mirror_weight[i] - wall_velocity[i, e])
    return prescribed + mapped


@njit  # not inlined: parfors mis-analyse an inlined (float, tuple) return
def ghost_state(i, x, mirror_x, mirror_map, mirror_weight, mirror_pressure, mirror_density, mirror_velocity,  # type: ignore[no-untyped-def]
                wall_velocity, wall_fluid_tension, params):
    """(p_g, v_g)."""
    no_slip = params.no_slip > 0.0
    v_g = (_ghost_velocity(i, 0, mirror_map, mirror_weight, mirror_velocity, wall_velocity, no_slip),
           _ghost_velocity(i, 1, mirror_map, mirror_weight, mirror_velocity, wall_velocity, no_slip),
           _ghost_velocity(i, 2, mirror_map, mirror_weight, mirror_velocity, wall_velocity, no_slip))
    p_g = 0.0
    if mirror_weight[i] > 0.0:
        p_g = mirror_pressure[i] / mirror_weight[i]
        if params.hydrostatic > 0.0:
            gravity = (params.gx, params.gy, params.gz)
            body_force = 0.0
            for d in range(x.shape[1]):
                body_force += gravity[d] * (x[i, d] - mirror_x[i, d])
            p_g += mirror_density[i] / mirror_weight[i] * body_force
    return floored(p_g, i, wall_fluid_tension, params.no_suction > 0.0), v_g


class MirrorGhostParameters(NoSuction):
    slip: Literal["no_slip", "free_slip"] = Field(
        "no_slip", json_schema_extra={"unit": "-"},
        description="no_slip: ghost velocity 2 v_a - v(x_m) (viscous flows, a lid); free_slip: only the "
                    "normal components are reflected")
    pressure: Literal["mirrored", "hydrostatic"] = Field(
        "mirrored", json_schema_extra={"unit": "-"},
        description="mirrored: p_g = p(x_m) (Randles & Libersky 1996); hydrostatic: plus "
                    "rho(x_m) g . (x_g - x_m), the body-force term (Marrone et al. 2011)")


class MirrorGhostRuntime(NamedTuple):
    no_slip: float
    """1.0 for ``slip: no_slip``, 0.0 for free slip."""
    hydrostatic: float
    """1.0 for ``pressure: hydrostatic`` (the ghost adds rho g . (x_g - x_m)), 0.0 not to."""
    gx: float
    gy: float
    gz: float
    """The body acceleration g, padded with zeros to three components."""
    no_suction: float


class MirrorGhost(BoundaryPlugin):
    __doc__ = __doc__
    Parameters = MirrorGhostParameters
    walls_in_sums = True

    def terms(self) -> list[Term]:
        return [
            Term(stage="sum", func=shepard_weight, reads=("rho", "m"), target="mirror_weight", pairs="mirror_fluid"),
            Term(stage="sum", func=pressure_moment, reads=("p", "rho", "m"), target="mirror_pressure", pairs="mirror_fluid"),
            Term(stage="sum", func=density_moment, reads=("m",), target="mirror_density", pairs="mirror_fluid"),
            Term(stage="sum", func=velocity_moment, reads=("v", "rho", "m"), target="mirror_velocity", pairs="mirror_fluid"),
            *self.params.tension_terms(),  # type: ignore[attr-defined]
            Term(stage="particle", func=ghost_state, writes=("p", "v"), particles="wall",
                 reads=("x", "mirror_x", "mirror_map", "mirror_weight", "mirror_pressure", "mirror_density",
                        "mirror_velocity", WALL_VELOCITY_FIELD, TENSION_FIELD)),
        ]

    def auxiliary_fields(self) -> list[FieldSpec]:
        return [
            FieldSpec("mirror_weight", (), "sum_f V_f W(x_m - x_f) at the ghost's mirror point"),
            FieldSpec("mirror_pressure", (), "sum_f p_f V_f W(x_m - x_f)"),
            FieldSpec("mirror_density", (), "sum_f m_f W(x_m - x_f)"),
            FieldSpec("mirror_velocity", ("dim",), "sum_f v_f V_f W(x_m - x_f)"),
            FieldSpec(WALL_VELOCITY_FIELD, ("dim",), "the wall's prescribed velocity v_a"),
            self.params.tension_field(),  # type: ignore[attr-defined]
        ]

    def runtime_parameters(self, ctx: SceneContext) -> MirrorGhostRuntime:
        no_slip = float(self.params.slip == "no_slip")  # type: ignore[attr-defined]
        hydrostatic = float(self.params.pressure == "hydrostatic")  # type: ignore[attr-defined]
        return MirrorGhostRuntime(no_slip, hydrostatic, *ctx.gravity_xyz, float(self.params.no_suction))  # type: ignore[attr-defined]

    def requirements(self) -> list[Requirement]:
        return [Requirement("wall_state", "p", family="eos", why="sets the ghosts' pressure from the mirrored fluid (and their density from it)")]
