"""Direct all-pairs neighbour search: every pair tested, O(N^2).

The reference the cell list is checked against, and a fallback free of any binning
assumption; refused above ``max_particles`` because its cost grows with the square of N. It
answers the pairs only: the queries near points (mirror points, probes) and the memory order of
the particles are the plugin base class's (the cell list's).
"""
from __future__ import annotations

import numpy as np
from pydantic import Field

from sphfw.sdk import ConfigError, NeighbourSearchPlugin, Parameters, SceneContext
from sphfw.sdk.neighbours import direct_neighbours


class AllPairsParameters(Parameters):
    max_particles: int = Field(20_000, ge=1, le=200_000, json_schema_extra={"unit": "1"},
                               description="refuse scenes with more particles (cost ~ N^2)")


class AllPairs(NeighbourSearchPlugin):
    __doc__ = __doc__
    Parameters = AllPairsParameters

    def check_scene(self, ctx: SceneContext, fields: dict[str, np.ndarray]) -> None:
        n = len(fields["x"])
        if n > self.params.max_particles:  # type: ignore[attr-defined]
            raise ConfigError(
                f"physics.neighbour_search: all_pairs costs N^2 and the scene has {n} particles, more than "
                f"max_particles = {self.params.max_particles}; use cell_list"  # type: ignore[attr-defined]
            )

    def find(self, x: np.ndarray, radius: float, lower: np.ndarray, period: np.ndarray,
             active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return direct_neighbours(x, radius, lower, period, active)
