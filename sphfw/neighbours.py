"""Neighbour search: cell lists with cells of the kernel support, particles sorted by cell.

The compiled passes walk the 3^D cells around a particle's own cell (see
``sphfw.assembly``); this module builds the lists and offers a direct all-pairs search as
the reference the tests check the cell lists against (review section 2.4).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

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


@njit(cache=True)
def _pairs_within(x, radius, coords, start, order, shape):
    n, dim = x.shape
    out_i = []
    out_j = []
    r2max = radius * radius
    offsets = np.empty(dim, dtype=np.int64)
    nstencil = 3**dim
    for i in range(n):
        for s in range(nstencil):
            rem = s
            cell = 0
            inside = True
            for d in range(dim):
                offsets[d] = rem % 3 - 1
                rem //= 3
                c = coords[i, d] + offsets[d]
                if c < 0 or c >= shape[d]:
                    inside = False
                cell = cell * shape[d] + c
            if not inside:
                continue
            for k in range(start[cell], start[cell + 1]):
                j = order[k]
                r2 = 0.0
                for d in range(dim):
                    r2 += (x[i, d] - x[j, d]) ** 2
                if j != i and r2 < r2max:
                    out_i.append(i)
                    out_j.append(j)
    return np.array(out_i, dtype=np.int64), np.array(out_j, dtype=np.int64)


def cell_list_pairs(x: np.ndarray, radius: float) -> np.ndarray:
    """All ordered pairs (i, j), i != j, closer than ``radius``, found through cell lists; (P, 2)."""
    cells = build_cells(x, radius)
    i, j = _pairs_within(x, radius, cells.coords, cells.start, cells.order, cells.shape)
    return np.stack([i, j], axis=1)


def all_pairs(x: np.ndarray, radius: float) -> np.ndarray:
    """The same pairs by direct O(N^2) search: the reference for the cell lists."""
    d2 = ((x[:, None, :] - x[None, :, :]) ** 2).sum(axis=-1)
    np.fill_diagonal(d2, np.inf)
    i, j = np.nonzero(d2 < radius * radius)
    return np.stack([i, j], axis=1)
