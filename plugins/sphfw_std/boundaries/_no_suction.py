"""The ``no_suction`` option of walls whose pressure comes from the fluid (Adami's walls, mirror
ghosts): the wall pressure floored at 0, so that a wall never pulls fluid in.

In a free-surface flow the fluid next to a wall goes into tension where a surface leaves the wall
(the film a collapsing column leaves behind); a wall that continues that tension pulls the film's
particles into it. The floor is ours, as for ``modified_dynamic`` (whose floor is on by default);
it is off by default here because in a closed flow the pressure is only relative (a lid-driven
cavity without background pressure has negative wall pressures that belong to the solution).
"""
from __future__ import annotations

from pydantic import Field

from sphfw.plugin import Parameters


class NoSuction(Parameters):
    no_suction: bool = Field(False, json_schema_extra={"unit": "-"},
                             description="floor the wall pressure at 0, so that a wall never pulls fluid in "
                                         "(free-surface flows; not where the pressure is only relative, as in a cavity)")

    def pressure_floor(self) -> float:
        """The floor as a run-time parameter: minus infinity when off, so switching never recompiles."""
        return 0.0 if self.no_suction else -1.0e300
