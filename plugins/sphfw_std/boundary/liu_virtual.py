"""Virtual boundary particles of two types (Liu & Liu 2003, Smoothed Particle Hydrodynamics: a
Meshfree Particle Method, section 4.4.8, after Liu et al. 2002): type I particles on the wall
surface exert the repulsive force of Monaghan (1994, review eq 19) on fluid particles closer than
r0; type II particles fill the layers outside the wall and take part in the fluid's kernel sums,
so that the fluid near the wall sees a full stencil.

The repulsive force is ``monaghan_repulsive``'s, PB_ij = D ((r0/r)^n1 - (r0/r)^n2) x_ij / r^2
for r < r0 (n1 = 12, n2 = 4, D = c0^2/40 by default, r0 = dx: Liu & Liu's initial spacing between
the fluid and the type I particles, so the force is zero at rest and acts on fluid that comes
closer). Liu & Liu assign the type II particles the mirrored values of the fluid; sphfw's wall
particles are fixed, so they carry the dynamic boundary treatment's state instead (Crespo et al.
2007: continuity or summation density and the fluid's EOS, at rest or at the wall's prescribed
velocity), which gives the same full stencil and a pressure that rises as fluid approaches.

Layout: sphfw's fluid sits at cell centres, dx/2 inside the wall's box, so the type I row that is
dx from the fluid, as in Liu & Liu's layout, is the first lattice row dx/2 outside the box, and
the type II rows follow dx apart (``layers`` rows in all). (A type I row on the box surface itself,
dx/2 from the fluid, was measured to put 27 % too little pressure on the tank floor at dx = 0.05:
the wall's mass then reaches half a spacing into the fluid's stencil.) The force acts from every
wall particle; the type II rows are 2 dx or more from the fluid at rest, so they repel only fluid
that has got past the type I row.
"""
from __future__ import annotations

from sphfw.sdk import SceneContext, Term

from .dynamic_particles import DynamicParticles
from .monaghan_repulsive import (
    MonaghanRepulsiveParameters,
    acceleration,
    repulsive_parameters,
)


class LiuVirtual(DynamicParticles):
    __doc__ = __doc__
    Parameters = MonaghanRepulsiveParameters

    def terms(self) -> list[Term]:
        return [Term(stage="force", func=acceleration, target="dv", pairs="fluid_wall", directions=("xij",))]

    def runtime_parameters(self, ctx: SceneContext) -> tuple[float, ...]:
        return repulsive_parameters(self.params, ctx, default_r0=ctx.dx)  # type: ignore[arg-type]
