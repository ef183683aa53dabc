"""Cell-list neighbour search (review section 2.4; Hockney & Eastwood 1988, linked lists).

Particles are binned in cells a third of the search radius across (``CELL_REACH`` in
sphfw/neighbours.py), so every neighbour of a particle lies within three cells of its own along
each axis (7^D cells, walked row by row: each row is one run of the particles sorted by cell);
the cost is linear in N for a bounded number of particles per cell. Periodic axes wrap the cells
around. The queries near points (mirror points, probes) and the memory order of the particles
(cells a whole search radius across, re-sorted every few steps) are the plugin base class's, of
the same cell-list kind.
"""
from __future__ import annotations

import numpy as np

from sphfw.sdk import NeighbourSearchPlugin
from sphfw.sdk.neighbours import cell_list_neighbours


class CellList(NeighbourSearchPlugin):
    __doc__ = __doc__

    def find(self, x: np.ndarray, radius: float, lower: np.ndarray, period: np.ndarray,
             active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return cell_list_neighbours(x, radius, lower, period, active)
