"""Dynamic boundary particles (Dalrymple & Knio 2001; Crespo, Gomez-Gesteira & Dalrymple 2007).

Wall particles obey the same continuity (or summation) density and equation of state as the
fluid and enter every interior pair term, but do not move: a fluid particle approaching the
wall compresses the wall particles' density, their pressure rises and pushes it back. This is
the default wall of SPHysics and DualSPHysics.

``no_suction`` (default on) floors the wall density at rho0 at every evaluation, as DualSPHysics
does after each density update of its boundary particles ("to prevent absorption of fluid
particles by boundaries", ``JSphCpu``/``JSphGpu`` ``ComputeSymplectic*``, Dominguez et al. 2022,
Comput. Part. Mech. 9, 867-895). Where a free surface leaves a wall, the continuity equation
expands the wall particles below rho0; their pressure then turns to suction, and the film the
collapsing column leaves on the wall sticks to it or is pulled in (measured without the floor:
the dam break at dx = 0.02 m keeps a film up the left wall to y = 2 m at t = 0.8 s, and from
t = 0.26 s a fluid particle sits 0.05 dx behind the left wall's surface). Off, the wall density
follows the continuity equation freely. With an EOS that evolves the pressure (``eos: edac``)
the floor applies to the wall pressure (at 0), and the density follows from the EOS's inverse.
A gas (an EOS p(rho, e)) has no reference density to floor at: its walls are never floored.

Not a hard barrier at the sound speed: a single particle thrown at the floor at c0 gets 0.15 dx
past the wall's surface before the wall particles' pressure stops it; at 0.3 c0 it turns 0.56 dx
above it (dx = 0.05 m, ``tests/test_boundaries.py``).
"""
from __future__ import annotations

from typing import NamedTuple

from numba import njit
from pydantic import Field

from sphfw.sdk import (
    BoundaryPlugin,
    Parameters,
    SceneContext,
    SchemeView,
    Term,
)


@njit
def floored_wall_value(i, value, params):  # type: ignore[no-untyped-def]
    """max(value_i, floor) for the floored field (rho or p)."""
    return (max(value[i], params.floor),)


class DynamicParticlesParameters(Parameters):
    no_suction: bool = Field(True, json_schema_extra={"unit": "-"},
                             description="floor the wall density at rho0 (the pressure at 0): a wall never "
                                         "pulls fluid in")


class DynamicParticlesRuntime(NamedTuple):
    floor: float
    """The floor of the floored wall field: rho0 for rho, 0 for p."""


class DynamicParticles(BoundaryPlugin):
    __doc__ = __doc__
    Parameters = DynamicParticlesParameters
    walls_in_sums = True
    floored: str = "rho"
    """The wall field ``no_suction`` floors: ``rho``, ``p`` with an EOS that evolves p, or ``""``
    (nothing) for a gas; set when the plugins are checked."""

    def terms(self) -> list[Term]:
        if not self.params.no_suction or not self.floored:  # type: ignore[attr-defined]
            return []
        return [Term(stage="particle", func=floored_wall_value, particles="wall", reads=(self.floored,),
                     writes=(self.floored,))]

    def runtime_parameters(self, ctx: SceneContext) -> tuple[float, ...]:
        return DynamicParticlesRuntime(ctx.rho0 if self.floored == "rho" else 0.0)

    def adapt(self, scheme: SchemeView) -> None:
        if scheme.computes("p", ("rho",)):
            self.floored = "rho"
        else:
            self.floored = "p" if scheme.gives_wall_state("p") else ""
