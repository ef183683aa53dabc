"""The ``no_suction`` option of walls whose pressure comes from the fluid (Adami's walls, mirror
ghosts): a wall that never pulls fluid in.

In a free-surface flow the fluid next to a wall goes into tension where a surface leaves the wall
(the film a collapsing column leaves behind). A wall that continues that tension pulls the film's
particles into it, and so does a wall at p_w = 0: the pressure force on a fluid particle f from a
wall particle w, -m_w (p_f / rho_f^2 + p_w / rho_w^2) grad W (or with p_f + p_w, the other pair
forms), attracts while p_f + p_w < 0, whatever the wall's sign. The option therefore floors each
wall particle's pressure at the largest tension among its fluid neighbours,

    p_w >= max(0, max_f (-p_f)),

so that no pair between a wall particle and a fluid particle attracts (to within rho_w / rho_f,
1 + O(p / (rho0 c0^2)), for the symmetric form). The floor is ours, as for ``modified_dynamic``
(whose floor, on the density, is on by default); it is off by default here because in a closed
flow the pressure is only relative (a lid-driven cavity without background pressure has negative
wall pressures that belong to the solution).
"""
from __future__ import annotations

from numba import njit
from pydantic import Field

from sphfw.sdk import FieldSpec, Parameters, Term

TENSION_FIELD = "wall_fluid_tension"


@njit(inline="always")
def fluid_tension(i, j, r, w, xij, vij, gradw, p, params):  # type: ignore[no-untyped-def]
    """-p_f, reduced by max from 0: the largest tension among wall particle i's fluid neighbours."""
    return -p[j]


@njit(inline="always")
def floored(p_w, i, wall_fluid_tension, no_suction):  # type: ignore[no-untyped-def]
    """p_w, with ``no_suction`` floored at max(0, max_f (-p_f))."""
    return max(p_w, wall_fluid_tension[i]) if no_suction else p_w


class NoSuction(Parameters):
    no_suction: bool = Field(False, json_schema_extra={"unit": "-"},
                             description="floor each wall particle's pressure at the largest tension among its fluid "
                                         "neighbours (and at 0), so that a wall never pulls fluid in (free-surface "
                                         "flows; not where the pressure is only relative, as in a cavity)")

    def tension_terms(self) -> list[Term]:
        """The reduction the floor needs, compiled only with the option on."""
        if not self.no_suction:
            return []
        return [Term(stage="sum", func=fluid_tension, reads=("p",), target=TENSION_FIELD, pairs="wall_fluid",
                     reduction="max")]

    def tension_field(self) -> FieldSpec:
        return FieldSpec(TENSION_FIELD, (), "max(0, max_f (-p_f)) over a wall particle's fluid neighbours "
                                            "(no_suction's floor of p_w)")
