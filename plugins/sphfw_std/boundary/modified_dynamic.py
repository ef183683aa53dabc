"""Modified dynamic boundary conditions, mDBC (English, Domínguez, Vacondio, Crespo, Stansby,
Lind, Chiapponi & Gómez-Gesteira 2022, Comput. Part. Mech. 9, 1-15).

Wall particles are dynamic boundary particles (layers on the fluid's lattice, fixed, in every
interior pair term, velocity the wall's), but their density is not their own: each evaluation
sets it from the fluid at the particle's ghost node x_g, its mirror image across the wall
surface (through the corner behind two walls), by a first-order Taylor step from there,

    rho_b = rho_g + (x_b - x_g) . grad rho_g,

with rho_g and grad rho_g from the first-order consistent interpolation at x_g (their section 3,
after Liu & Liu 2006): the Taylor expansion rho_f = rho_g + (x_f - x_g) . grad rho_g, multiplied
by V_f W_gf and by V_f grad W_gf and summed over the fluid f near x_g, gives the linear system

    sum_f V_f (W_gf, grad W_gf) (x) (1, x_f - x_g) [rho_g, grad rho_g] = sum_f m_f (W_gf, grad W_gf),

solved per wall particle (here in the unknowns rho_g and h grad rho_g, whose matrix entries are of
order one). Where the system is nearly singular (|det| below 1e-3 of the product of its row
norms: too few fluid neighbours, as near a free surface) the zeroth-order Shepard value
rho_g = sum_f m_f W_gf / sum_f V_f W_gf is used and the gradient dropped, as English et al. do; a
wall particle with no fluid near its ghost node has the reference density. The pressure follows
from the EOS.

With an EOS that evolves the pressure instead of deriving it from the density (``eos: edac``),
the same first-order step extrapolates p, and the density follows from the EOS's inverse.

``no_suction`` (default on) floors the wall density at rho0 (the pressure at 0), so that a wall
never pulls fluid in:
where a free surface leaves a wall, its ghost nodes keep few neighbours and the extrapolated
density falls below rho0. Measured without the floor: the dam break (dx = 0.02 m) stopped at
t = 0.67 s with a fluid particle 2.5 dx deep in the left wall. The wall's pressure thus continues the fluid's (a hydrostatic gradient included)
instead of building up from the wall's own compression, which removes the unphysical gap DBC
keeps between fluid and wall.

Not a hard barrier at the sound speed: a single particle thrown at the floor at c0 gets 0.04 dx
past the wall's surface before the wall's pressure stops it; at 0.3 c0 it turns 0.66 dx above it
(dx = 0.05 m, ``tests/test_boundaries.py``).
"""
from __future__ import annotations

from typing import NamedTuple

from numba import njit

from sphfw.sdk import (
    FieldSpec,
    Requirement,
    SceneContext,
    SchemeView,
    Term,
    outer,
    scaled,
    solve_small,
)

from .dynamic_particles import DynamicParticles

SINGULAR = 1e-3
"""|det| / (product of the row norms) below which the ghost node's moment matrix counts as singular."""


@njit(inline="always")
def _kernel_row(w, gradw, h):  # type: ignore[no-untyped-def]
    """(W, h grad W): the weights the Taylor expansion is multiplied by, scaled to order one."""
    return (w,) + scaled(gradw, h)


@njit(inline="always")
def ghost_moments(i, j, r, w, xij, vij, gradw, rho, m, h, params):  # type: ignore[no-untyped-def]
    """V_f (W, h grad W) (x) (1, (x_f - x_g) / h); xij = x_g - x_f at the ghost node."""
    return scaled(outer(_kernel_row(w, gradw, h[i]), (1.0,) + scaled(xij, -1.0 / h[i])), m[j] / rho[j])


@njit(inline="always")
def ghost_density_moments(i, j, r, w, xij, vij, gradw, m, h, params):  # type: ignore[no-untyped-def]
    """m_f (W, h grad W): rho_f V_f, the right-hand side for the density."""
    return scaled(_kernel_row(w, gradw, h[i]), m[j])


@njit(inline="always")
def ghost_pressure_moments(i, j, r, w, xij, vij, gradw, p, rho, m, h, params):  # type: ignore[no-untyped-def]
    """p_f V_f (W, h grad W): the right-hand side for the pressure."""
    return scaled(_kernel_row(w, gradw, h[i]), p[j] * m[j] / rho[j])


@njit(inline="always")
def _extrapolated(i, x, mirror_x, h, moments, rhs, fallback, lowest):  # type: ignore[no-untyped-def]
    """phi_b = phi_g + (x_b - x_g) . grad phi_g from the first-order system (Shepard's phi_g where
    it is singular, ``fallback`` without fluid), floored at ``lowest``."""
    ok, solution = solve_small(moments[i], rhs[i], SINGULAR)
    if not ok:
        volume = moments[i, 0, 0]
        return max(rhs[i, 0] / volume if volume > 0.0 else fallback, lowest)
    value = solution[0]
    for d in range(x.shape[1]):
        value += solution[1 + d] * (x[i, d] - mirror_x[i, d]) / h[i]
    return max(value, lowest)


@njit
def extrapolated_density(i, x, mirror_x, h, ghost_moments, ghost_rhs, params):  # type: ignore[no-untyped-def]
    """rho_b."""
    return (_extrapolated(i, x, mirror_x, h, ghost_moments, ghost_rhs, params.rho0, params.lowest_density),)


@njit
def extrapolated_pressure(i, x, mirror_x, h, ghost_moments, ghost_rhs, params):  # type: ignore[no-untyped-def]
    """p_b (an EOS that evolves p: EDAC)."""
    return (_extrapolated(i, x, mirror_x, h, ghost_moments, ghost_rhs, 0.0, params.lowest_pressure),)


class ModifiedDynamicRuntime(NamedTuple):
    rho0: float
    """The density where the extrapolation fails (too few fluid neighbours)."""
    lowest_density: float
    lowest_pressure: float
    """The floors of the extrapolated value (rho0 and 0 with ``no_suction``)."""


class ModifiedDynamic(DynamicParticles):
    __doc__ = __doc__
    extrapolated: str = "rho"
    """The field extrapolated: ``rho``, or ``p`` with an EOS that evolves the pressure (set when the
    plugins are checked, from the chosen EOS)."""

    def terms(self) -> list[Term]:
        if self.extrapolated == "rho":
            rhs = Term(stage="sum", func=ghost_density_moments, reads=("m", "h"), target="ghost_rhs", pairs="mirror_fluid")
            state = extrapolated_density
        else:
            rhs = Term(stage="sum", func=ghost_pressure_moments, reads=("p", "rho", "m", "h"), target="ghost_rhs",
                       pairs="mirror_fluid")
            state = extrapolated_pressure
        return [
            Term(stage="sum", func=ghost_moments, reads=("rho", "m", "h"), target="ghost_moments", pairs="mirror_fluid"),
            rhs,
            Term(stage="particle", func=state, particles="wall", writes=(self.extrapolated,),
                 reads=("x", "mirror_x", "h", "ghost_moments", "ghost_rhs")),
        ]

    def auxiliary_fields(self) -> list[FieldSpec]:
        return [
            FieldSpec("ghost_moments", ("dim+1", "dim+1"), "sum_f V_f (W, h grad W) (x) (1, (x_f - x_g) / h) at the ghost node"),
            FieldSpec("ghost_rhs", ("dim+1",), "sum_f m_f (W, h grad W), or sum_f p_f V_f (W, h grad W), at the ghost node"),
        ]

    def runtime_parameters(self, ctx: SceneContext) -> ModifiedDynamicRuntime:
        if self.params.no_suction:  # type: ignore[attr-defined]
            return ModifiedDynamicRuntime(ctx.rho0, ctx.rho0, 0.0)
        return ModifiedDynamicRuntime(ctx.rho0, 0.0, -1.0e300)

    def adapt(self, scheme: SchemeView) -> None:
        self.extrapolated = "rho" if scheme.computes("p", ("rho",)) else "p"

    def requirements(self) -> list[Requirement]:
        if self.extrapolated == "rho":
            return []
        return [Requirement("wall_state", "p", family="eos",
                            why="extrapolates the wall pressure where the EOS does not give p from rho alone")]
