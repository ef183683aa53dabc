"""Neighbour search: cell lists with cells of the search radius, then Verlet lists.

Cell lists (review section 2.4: particles binned in cells of the kernel support, each looking
only into the 3^D adjacent cells) find the pairs within the support radius plus a skin; the
resulting Verlet list serves every pass of every evaluation until some particle has moved half
the skin, so the cell walk, which costs as much as the physics, is paid once every few steps.
A direct all-pairs search is the reference the tests check both against.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from .errors import InstabilityError

MAX_CELLS_PER_PARTICLE = 64
"""A grid with more cells than this per particle means particles have flown far apart."""


@dataclass
class CellList:
    origin: np.ndarray  # (D,) lower corner of cell (0, ..., 0)
    size: float  # cell side: the largest kernel support radius
    shape: np.ndarray  # (D,) int64 number of cells per axis
    coords: np.ndarray  # (N, D) int64 cell of each particle
    start: np.ndarray  # (ncells + 1,) int64: particles of cell k are order[start[k]:start[k+1]]
    order: np.ndarray  # (N,) int64 particle indices sorted by cell


@njit(cache=True)
def _sort_by_cell(x, origin, size, shape):
    n, dim = x.shape
    coords = np.empty((n, dim), dtype=np.int64)
    linear = np.empty(n, dtype=np.int64)
    ncells = 1
    for d in range(dim):
        ncells *= shape[d]
    counts = np.zeros(ncells + 1, dtype=np.int64)
    for i in range(n):
        cell = 0
        for d in range(dim):
            c = int((x[i, d] - origin[d]) / size)
            c = min(max(c, 0), shape[d] - 1)
            coords[i, d] = c
            cell = cell * shape[d] + c
        linear[i] = cell
        counts[cell + 1] += 1
    start = np.cumsum(counts)
    fill = start[:-1].copy()
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        order[fill[linear[i]]] = i
        fill[linear[i]] += 1
    return coords, start, order


@njit(cache=True)
def _bounds(x):
    n, dim = x.shape
    lo = np.full(dim, np.inf)
    hi = np.full(dim, -np.inf)
    for i in range(n):
        for d in range(dim):
            lo[d] = min(lo[d], x[i, d])
            hi[d] = max(hi[d], x[i, d])
    return lo, hi


def build_cells(x: np.ndarray, size: float) -> CellList:
    """Cell list of positions ``x`` (N, D) with cells of side ``size``."""
    lo, hi = _bounds(x)
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
        raise InstabilityError("non-finite particle position found while building the cell list")
    shape = np.floor((hi - lo) / size).astype(np.int64) + 1
    if float(np.prod(shape.astype(float))) > MAX_CELLS_PER_PARTICLE * x.shape[0] + 4096:
        raise InstabilityError(
            f"particles spread over {np.round(hi - lo, 3).tolist()} m, more than "
            f"{MAX_CELLS_PER_PARTICLE} kernel-support cells per particle: particles have flown away"
        )
    coords, start, order = _sort_by_cell(x, lo, size, shape)
    return CellList(lo, size, shape, coords, start, order)


@njit(inline="always")
def _stencil_cell(i, s, coords, shape):
    """Linear index of the s-th of the 3^D cells around particle i's cell, or -1 outside the grid."""
    dim = coords.shape[1]
    cell = 0
    for d in range(dim):
        c = coords[i, d] + s // 3**d % 3 - 1
        if c < 0 or c >= shape[d]:
            return -1
        cell = cell * shape[d] + c
    return cell


@njit(inline="always")
def _close(x, i, j, radius2):
    r2 = 0.0
    for d in range(x.shape[1]):
        r2 += (x[i, d] - x[j, d]) ** 2
    return r2 < radius2


@njit(parallel=True, cache=True)
def _neighbour_list(x, radius, coords, start, order, shape):
    n, dim = x.shape
    radius2 = radius * radius
    counts = np.zeros(n + 1, dtype=np.int64)
    for i in prange(n):
        found = 0
        for s in range(3**dim):
            cell = _stencil_cell(i, s, coords, shape)
            if cell >= 0:
                for k in range(start[cell], start[cell + 1]):
                    if _close(x, i, order[k], radius2):
                        found += 1
        counts[i + 1] = found
    offsets = np.cumsum(counts)
    index = np.empty(offsets[-1], dtype=np.int64)
    for i in prange(n):
        slot = offsets[i]
        for s in range(3**dim):
            cell = _stencil_cell(i, s, coords, shape)
            if cell >= 0:
                for k in range(start[cell], start[cell + 1]):
                    j = order[k]
                    if _close(x, i, j, radius2):
                        index[slot] = j
                        slot += 1
    return offsets, index


@dataclass
class NeighbourList:
    """Verlet list: the neighbours of i (itself included) are index[start[i]:start[i+1]].

    Built with radius = support radius + skin from positions ``x_built``; it holds every pair
    within the support radius for as long as no particle has moved more than skin / 2.
    """

    start: np.ndarray
    index: np.ndarray
    x_built: np.ndarray
    skin: float


@njit(cache=True)
def _max_displacement(x, x_built):
    largest = 0.0
    for i in range(x.shape[0]):
        d2 = 0.0
        for d in range(x.shape[1]):
            d2 += (x[i, d] - x_built[i, d]) ** 2
        largest = max(largest, d2)
    return np.sqrt(largest)


def build_neighbour_list(x: np.ndarray, support_radius: float, skin: float) -> NeighbourList:
    """Verlet list of all pairs closer than support_radius + skin, found through cell lists."""
    radius = support_radius + skin
    cells = build_cells(x, radius)
    start, index = _neighbour_list(x, radius, cells.coords, cells.start, cells.order, cells.shape)
    return NeighbourList(start, index, x.copy(), skin)


def is_valid(neighbours: NeighbourList, x: np.ndarray) -> bool:
    """True while every particle has moved less than half the skin since the list was built."""
    return bool(2.0 * _max_displacement(x, neighbours.x_built) < neighbours.skin)


def neighbour_list_pairs(x: np.ndarray, radius: float, skin: float = 0.0) -> np.ndarray:
    """Ordered pairs (i, j), i != j, closer than ``radius``, from a Verlet list; (P, 2)."""
    nl = build_neighbour_list(x, radius, skin)
    i = np.repeat(np.arange(len(x)), np.diff(nl.start))
    pairs = np.stack([i, nl.index], axis=1)
    d2 = ((x[pairs[:, 0]] - x[pairs[:, 1]]) ** 2).sum(axis=1)
    return pairs[(pairs[:, 0] != pairs[:, 1]) & (d2 < radius * radius)]


def all_pairs(x: np.ndarray, radius: float) -> np.ndarray:
    """The same pairs by direct O(N^2) search: the reference for the cell lists."""
    d2 = ((x[:, None, :] - x[None, :, :]) ** 2).sum(axis=-1)
    np.fill_diagonal(d2, np.inf)
    i, j = np.nonzero(d2 < radius * radius)
    return np.stack([i, j], axis=1)
