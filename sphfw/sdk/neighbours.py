"""The neighbour-search primitives a neighbour-search plugin wraps: a cell-list search and the
direct all-pairs reference (``sphfw.neighbours``), each returning CSR neighbour lists."""
from __future__ import annotations

from ..neighbours import cell_list_neighbours, direct_neighbours

__all__ = ["cell_list_neighbours", "direct_neighbours"]
