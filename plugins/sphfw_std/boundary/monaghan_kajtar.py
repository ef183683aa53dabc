"""Boundary force particles of Monaghan & Kajtar (2009, Comput. Phys. Commun. 180, 1811-1820,
eq 3.1 and section 4): one row of wall particles on the wall surface, beta times closer together
than the fluid particles, each pushing a fluid particle a away along the line joining them,

f_ak = (K / beta) x_ak / r_ak^2 Phi(r_ak / h) 2 m_k / (m_a + m_k),
Phi(q) = 1.77/32 (1 + 5q/2 + 2q^2) (2 - q)^5 for q < 2 (0 beyond),

Phi being the one-dimensional Wendland C4 shape normalised to Phi(0) = 1.77 (section 4). With the
particles dx / beta apart, the summed force on a fluid particle varies little as it slides along
the wall (Monaghan & Kajtar show the ripple falls fast with beta; beta = 3 is their usual choice,
the default here); the force depends on the wall particles' positions only, so any curved or
polygonal boundary made of particles works. K is of the order of the largest squared speed:
Monaghan & Kajtar take K = g D with D the fluid depth (the default, or c0^2 / 200, the same for
c0 = 10 sqrt(2 g D), without gravity). Wall particles take no part in density sums, pressure or
viscosity (free slip). sphfw lays the row on each closed side of ``scene.walls.<k>.inner`` or of
an ``obstacle`` (the sides must hold whole multiples of dx / beta), and within dx / beta below the
surface of a sphere, cylinder or mesh, where no lattice row lies on it; ``layers`` is ignored.

Not hydrostatically accurate next to a wall: the fluid there sees a truncated kernel and the wall
supplies no pressure, only this force, which also holds the fluid about one dx off the wall. In
the hydrostatic tank (docs/validation.md, "Wall treatments compared") the pressure is 9.6 % above
rho g (H - z) in the bottom row and 26 % at mid-depth; a dam break needs K of its largest squared
speed (4 g H, not the default g D) to leak nothing.
"""
from __future__ import annotations

from typing import NamedTuple

from numba import njit
from pydantic import Field

from sphfw.sdk import BoundaryPlugin, Parameters, SceneContext, Term, WallLayout


@njit(inline="always")
def wendland_c4_1d(q):  # type: ignore[no-untyped-def]
    """Phi(q) of Monaghan & Kajtar's section 4."""
    if q >= 2.0:
        return 0.0
    return 1.77 / 32.0 * (1.0 + 2.5 * q + 2.0 * q * q) * (2.0 - q) ** 5


@njit(inline="always")
def acceleration(i, j, r, w, xij, vij, gradw, m, h, params):  # type: ignore[no-untyped-def]
    strength_over_beta = params.strength_over_beta
    if r == 0.0:  # coincident particles have no direction to push along
        return 0.0, 0.0, 0.0
    mass_factor = 2.0 * m[j] / (m[i] + m[j])
    return 0.0, strength_over_beta * wendland_c4_1d(r / h[i]) / (r * r) * mass_factor, 0.0


class MonaghanKajtarParameters(Parameters):
    strength: float | None = Field(None, gt=0, json_schema_extra={"unit": "m^2/s^2"},
                                   description="K (m^2/s^2); default g D with D the fluid height")
    spacing_ratio: float = Field(3.0, ge=1.0, le=8.0, json_schema_extra={"unit": "1"},
                                 description="beta = dx / (wall particle spacing)")


class MonaghanKajtarRuntime(NamedTuple):
    strength_over_beta: float
    """K / beta"""


class MonaghanKajtar(BoundaryPlugin):
    __doc__ = __doc__
    Parameters = MonaghanKajtarParameters
    walls_in_sums = False

    def terms(self) -> list[Term]:
        return [Term(stage="force", func=acceleration, reads=("m", "h"), target="dv", pairs="fluid_wall",
                     directions=("xij",))]

    def wall_layout(self) -> WallLayout:
        return WallLayout(spacing_ratio=float(self.params.spacing_ratio), first_row="on_boundary", layers=1)  # type: ignore[attr-defined]

    def runtime_parameters(self, ctx: SceneContext) -> MonaghanKajtarRuntime:
        p = self.params
        g = sum(component * component for component in ctx.gravity) ** 0.5
        default = g * ctx.fluid_height if g > 0.0 else ctx.sound_speed**2 / 200.0
        strength = p.strength if p.strength is not None else default  # type: ignore[attr-defined]
        return MonaghanKajtarRuntime(float(strength) / float(p.spacing_ratio))  # type: ignore[attr-defined]
