"""The neighbour-search primitives a neighbour-search plugin wraps (``sphfw.neighbours``): the
cell-list search of pairs and of the particles near given points, the direct all-pairs
reference, each returning CSR neighbour lists, and the cell order of the particles."""
from __future__ import annotations

from ..neighbours import (
    cell_list_neighbours,
    cell_order,
    direct_neighbours,
    point_neighbours,
)

__all__ = ["cell_list_neighbours", "cell_order", "direct_neighbours", "point_neighbours"]
