"""Cell-list neighbour search (review section 2.4; Hockney & Eastwood 1988, linked lists).

Particles are binned in cells a third of the search radius across (``CELL_REACH`` in
sphfw/neighbours.py), so every neighbour of a particle lies within three cells of its own along
each axis (7^D cells, walked row by row: each row is one run of the particles sorted by cell);
the cost is linear in N for a bounded number of particles per cell. Periodic axes wrap the cells
around. The same cells answer the queries near points (mirror points, probes), and their order is
the order the run stores the particles in every few steps, so that neighbours are near in memory.
"""
from __future__ import annotations

import numpy as np

from sphfw.sdk import NeighbourSearchPlugin
from sphfw.sdk.neighbours import cell_list_neighbours, cell_order, point_neighbours


class CellList(NeighbourSearchPlugin):
    __doc__ = __doc__

    def find(self, x: np.ndarray, radius: float, lower: np.ndarray, period: np.ndarray,
             active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return cell_list_neighbours(x, radius, lower, period, active)

    def near_points(self, points: np.ndarray, queried: np.ndarray, x: np.ndarray, radius: float,
                    lower: np.ndarray, period: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return point_neighbours(points, queried, x, radius, lower, period, active)

    def spatial_order(self, x: np.ndarray, radius: float, lower: np.ndarray, period: np.ndarray) -> np.ndarray:
        return cell_order(x, radius, lower, period)
