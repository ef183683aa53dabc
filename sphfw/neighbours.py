"""Neighbour search: cell lists with cells of the search radius, then Verlet lists.

Cell lists (review section 2.4: particles binned in cells of the kernel support, each looking
only into the 3^D adjacent cells) find the pairs within the support radius plus a skin; the
resulting Verlet list serves every pass of every evaluation until some particle has moved far
enough to miss a pair, so the cell walk, which costs as much as the physics, is paid once every
few steps. Along a periodic axis the cells wrap around and distances are minimum images. A
direct all-pairs search is the reference the tests check both against.

Every search returns CSR arrays: the neighbours of i (itself included) are
``index[start[i]:start[i+1]]``; inactive particles (taken out of the computation) have none and
are nobody's neighbour.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from .errors import InstabilityError

MAX_CELLS_PER_PARTICLE = 64
"""A grid with more cells than this per particle (beyond ``FREE_CELLS``) means particles have
flown far apart: the grid's memory would grow without bound."""
FREE_CELLS = 2**22
"""Cells any grid may have (32 MB of cell offsets), however few the particles."""


@dataclass
class CellList:
    origin: np.ndarray  # (D,) lower corner of cell (0, ..., 0)
    size: np.ndarray  # (D,) cell side per axis: at least the search radius
    shape: np.ndarray  # (D,) int64 number of cells per axis
    periodic: np.ndarray  # (D,) bool: the cells of this axis wrap around
    coords: np.ndarray  # (N, D) int64 cell of each particle
    start: np.ndarray  # (ncells + 1,) int64: particles of cell k are order[start[k]:start[k+1]]
    order: np.ndarray  # (N,) int64 particle indices sorted by cell


@njit(inline="always")
def minimum_image(delta, period):  # type: ignore[no-untyped-def]
    """The component ``delta`` of a separation folded into [-period/2, period/2) (period > 0)."""
    return delta - period * np.floor(delta / period + 0.5)


@njit(cache=True)
def _sort_by_cell(x, origin, size, shape, periodic):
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
            c = int(np.floor((x[i, d] - origin[d]) / size[d]))
            c = c % shape[d] if periodic[d] else min(max(c, 0), shape[d] - 1)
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


def _no_period(dim: int) -> np.ndarray:
    return np.zeros(dim)


def build_cells(x: np.ndarray, radius: float, lower: np.ndarray | None = None,
                period: np.ndarray | None = None) -> CellList:
    """Cell list of positions ``x`` (N, D) with cells no smaller than ``radius``.

    Along an axis with ``period[d] > 0`` the grid spans [lower[d], lower[d] + period[d]) in a
    whole number of cells and wraps around; elsewhere it spans the particles.
    """
    dim = x.shape[1]
    period = _no_period(dim) if period is None else np.asarray(period, dtype=float)
    lo, hi = _bounds(x)
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
        raise InstabilityError("non-finite particle position found while building the cell list")
    periodic = period > 0
    shape = np.floor((hi - lo) / radius).astype(np.int64) + 1
    size = np.full(dim, float(radius))
    origin = lo.copy()
    if periodic.any():
        assert lower is not None
        shape[periodic] = np.maximum(np.floor(period[periodic] / radius), 1).astype(np.int64)
        size[periodic] = period[periodic] / shape[periodic]
        origin[periodic] = np.asarray(lower, dtype=float)[periodic]
    if float(np.prod(shape.astype(float))) > MAX_CELLS_PER_PARTICLE * x.shape[0] + FREE_CELLS:
        raise InstabilityError(
            f"particles spread over {np.round(hi - lo, 3).tolist()} m, more than "
            f"{MAX_CELLS_PER_PARTICLE} kernel-support cells per particle: particles have flown away"
        )
    coords, start, order = _sort_by_cell(x, origin, size, shape, periodic)
    return CellList(origin, size, shape, periodic, coords, start, order)


@njit(inline="always")
def _stencil_cell(cell_of_point, s, shape, periodic):
    """Linear index of the s-th of the 3^D cells around the cell ``cell_of_point`` (D cell
    coordinates), or -1 if there is none.

    On a periodic axis of one or two cells, offsets that wrap onto a cell already visited are
    skipped, so that no pair is found twice.
    """
    dim = cell_of_point.shape[0]
    cell = 0
    for d in range(dim):
        offset = s // 3**d % 3 - 1
        c = cell_of_point[d] + offset
        if periodic is not None and periodic[d]:
            if offset != 0 and shape[d] <= 2 and (offset == -1 or shape[d] == 1):
                return -1
            c = c % shape[d]
        elif c < 0 or c >= shape[d]:
            return -1
        cell = cell * shape[d] + c
    return cell


@njit(inline="always")
def _close(point, x, j, radius2, period):
    r2 = 0.0
    for d in range(x.shape[1]):
        delta = point[d] - x[j, d]
        if period is not None and period[d] > 0.0:
            delta = minimum_image(delta, period[d])
        r2 += delta * delta
    return r2 < radius2


@njit(inline="always")
def _is_active(active, i):  # type: ignore[no-untyped-def]
    return active is None or active[i]


UNLIMITED = np.iinfo(np.int64).max


@njit(inline="always")
def _cell_walk(point, cell_of_point, x, radius2, start, order, shape, periodic, period, active, index, slot,
               room=UNLIMITED):
    """Count the particles near ``point`` (in cell ``cell_of_point``) in its 3^D cells; write the
    first ``room`` of them to index[slot:] unless index is None."""
    found = 0
    for s in range(3 ** x.shape[1]):
        cell = _stencil_cell(cell_of_point, s, shape, periodic)
        if cell >= 0:
            for k in range(start[cell], start[cell + 1]):
                j = order[k]
                if _is_active(active, j) and _close(point, x, j, radius2, period):
                    if index is not None and found < room:
                        index[slot + found] = j
                    found += 1
    return found


@njit(parallel=True, cache=True)
def _cell_neighbours(x, radius, coords, start, order, shape, periodic, period, active, room):
    """One walk per particle, into a buffer of ``room`` slots each, then the CSR arrays filled
    from it; a particle with more neighbours than that walks again into its place. (Counting in
    one walk and filling in a second cost twice the walk.)"""
    n = x.shape[0]
    radius2 = radius * radius
    counts = np.zeros(n + 1, dtype=np.int64)
    buffer = np.empty(n * room, dtype=np.int32)
    for i in prange(n):
        if _is_active(active, i):
            counts[i + 1] = _cell_walk(x[i], coords[i], x, radius2, start, order, shape, periodic, period, active,
                                       buffer, i * room, room)
    offsets = np.cumsum(counts)
    index = np.empty(offsets[-1], dtype=np.int64)
    for i in prange(n):
        found = counts[i + 1]
        if found <= room:
            for k in range(found):
                index[offsets[i] + k] = buffer[i * room + k]
        else:
            _cell_walk(x[i], coords[i], x, radius2, start, order, shape, periodic, period, active, index, offsets[i])
    return offsets, index


BUFFER_MARGIN = 1.5
"""Room per particle in the one-walk build: this many times the neighbours a particle has on
average, estimated from the particles per cell (see ``_room``)."""


def _room(cells: CellList, n: int) -> int:
    """Buffer slots per particle: the mean particles in a particle's 3^D cells times the share
    of the search ball in them (pi/9 in 2D, 4 pi/81 in 3D, 2/3 in 1D), with a margin; the few
    particles beyond it (a crowd at a wall) walk twice. At most 2^25 / n slots (int32: 128 MB in
    all, so that a million particles in 3D do not hold a quarter of a gigabyte for it)."""
    dim = cells.shape.shape[0]
    occupied = np.diff(cells.start)
    per_cell = float((occupied.astype(float) ** 2).sum() / max(n, 1))  # as a particle sees it
    ball = {1: 2.0 / 3.0, 2: np.pi / 9.0, 3: 4.0 * np.pi / 81.0}[dim]
    room = int(BUFFER_MARGIN * per_cell * 3**dim * ball) + 1
    return max(1, min(room, 2**25 // max(n, 1)))


def _check_period(radius: float, period: np.ndarray) -> None:
    """Minimum images are the only images within ``radius`` only if each period is at least 2 radius."""
    periods = period[period > 0]
    if np.any(periods < 2.0 * radius):
        raise InstabilityError(
            f"the neighbour search radius {radius:.4g} m exceeds half a periodic length "
            f"({periods.tolist()} m): a particle would meet several images of another"
        )


def cell_list_neighbours(x: np.ndarray, radius: float, lower: np.ndarray, period: np.ndarray,
                         active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Neighbours within ``radius`` through a cell list: O(N) for a bounded number per cell."""
    _check_period(radius, period)
    cells = build_cells(x, radius, lower, period)
    periodic = period > 0
    room = _room(cells, x.shape[0])
    if not periodic.any():
        return _cell_neighbours(x, radius, cells.coords, cells.start, cells.order, cells.shape, None, None,
                                _unless_all(active), room)
    return _cell_neighbours(x, radius, cells.coords, cells.start, cells.order, cells.shape, cells.periodic,
                            period, _unless_all(active), room)


@njit(inline="always")
def _cell_of(point, origin, size, shape, periodic):
    """Cell coordinates of a point, clamped onto the grid along non-periodic axes (a point
    outside the grid finds its neighbours in the edge cells)."""
    dim = point.shape[0]
    cell = np.empty(dim, dtype=np.int64)
    for d in range(dim):
        c = int(np.floor((point[d] - origin[d]) / size[d]))
        cell[d] = c % shape[d] if periodic[d] else min(max(c, 0), shape[d] - 1)
    return cell


@njit(parallel=True, cache=True)
def _point_neighbours(points, queried, x, radius, origin, size, shape, start, order, periodic, period, active):
    n = points.shape[0]
    radius2 = radius * radius
    counts = np.zeros(n + 1, dtype=np.int64)
    for i in prange(n):
        if queried[i]:
            cell = _cell_of(points[i], origin, size, shape, periodic)
            counts[i + 1] = _cell_walk(points[i], cell, x, radius2, start, order, shape, periodic, period, active, None, 0)
    offsets = np.cumsum(counts)
    index = np.empty(offsets[-1], dtype=np.int64)
    for i in prange(n):
        if queried[i]:
            cell = _cell_of(points[i], origin, size, shape, periodic)
            _cell_walk(points[i], cell, x, radius2, start, order, shape, periodic, period, active, index, offsets[i])
    return offsets, index


def point_neighbours(points: np.ndarray, queried: np.ndarray, x: np.ndarray, radius: float, lower: np.ndarray,
                     period: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each point i with ``queried[i]``, the active particles of ``x`` within ``radius`` of
    ``points[i]`` (``points`` and ``x`` may differ: mirror points of wall particles and the fluid),
    in the CSR form of the searches; the other points have none."""
    _check_period(radius, period)
    cells = build_cells(x, radius, lower, period)
    return _point_neighbours(points, queried, x, radius, cells.origin, cells.size, cells.shape, cells.start, cells.order,
                             cells.periodic, period, active)


def _unless_all(active: np.ndarray) -> np.ndarray | None:
    """None when every particle is active: the compiled search then has no activity test."""
    return None if active.all() else active


@njit(inline="always")
def _direct_walk(i, x, radius2, period, active, index, slot):
    """Count the neighbours of i among all particles; write them to index[slot:] unless index is None."""
    found = 0
    for j in range(x.shape[0]):
        if _is_active(active, j) and _close(x[i], x, j, radius2, period):
            if index is not None:
                index[slot + found] = j
            found += 1
    return found


@njit(parallel=True, cache=True)
def _direct_neighbours(x, radius, period, active):
    n = x.shape[0]
    radius2 = radius * radius
    counts = np.zeros(n + 1, dtype=np.int64)
    for i in prange(n):
        if _is_active(active, i):
            counts[i + 1] = _direct_walk(i, x, radius2, period, active, None, 0)
    offsets = np.cumsum(counts)
    index = np.empty(offsets[-1], dtype=np.int64)
    for i in prange(n):
        if _is_active(active, i):
            _direct_walk(i, x, radius2, period, active, index, offsets[i])
    return offsets, index


def direct_neighbours(x: np.ndarray, radius: float, lower: np.ndarray, period: np.ndarray,
                      active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Neighbours within ``radius`` by testing every pair: O(N^2), the reference."""
    _check_period(radius, period)
    return _direct_neighbours(x, radius, period if np.any(period > 0) else None, _unless_all(active))


@dataclass
class NeighbourList:
    """Verlet list: the neighbours of i (itself included) are index[start[i]:start[i+1]].

    Built with radius = support radius + skin from positions ``x_built``; it holds every pair
    within the current support radius while twice the largest displacement plus the growth of
    the support radius stays below the skin.
    """

    start: np.ndarray
    index: np.ndarray
    x_built: np.ndarray
    support_radius: float
    skin: float


@njit(cache=True)
def _max_displacement(x, x_built, period):
    largest = 0.0
    for i in range(x.shape[0]):
        d2 = 0.0
        for d in range(x.shape[1]):
            delta = x[i, d] - x_built[i, d]
            if period[d] > 0.0:
                delta = minimum_image(delta, period[d])
            d2 += delta * delta
        largest = max(largest, d2)
    return np.sqrt(largest)


def build_neighbour_list(search, x: np.ndarray, support_radius: float, skin: float,  # type: ignore[no-untyped-def]
                         lower: np.ndarray | None = None, period: np.ndarray | None = None,
                         active: np.ndarray | None = None) -> NeighbourList:
    """Verlet list of all pairs closer than support_radius + skin, found by ``search``
    (a function with the signature of :func:`cell_list_neighbours`)."""
    n, dim = x.shape
    period = _no_period(dim) if period is None else period
    lower = np.zeros(dim) if lower is None else lower
    active = np.ones(n, dtype=np.bool_) if active is None else active
    start, index = search(x, support_radius + skin, lower, period, active)
    return NeighbourList(start, index, x.copy(), support_radius, skin)


def is_valid(neighbours: NeighbourList, x: np.ndarray, support_radius: float | None = None,
             period: np.ndarray | None = None) -> bool:
    """True while no pair closer than ``support_radius`` (default: the one at build) can be missing."""
    period = _no_period(x.shape[1]) if period is None else period
    growth = 0.0 if support_radius is None else max(support_radius - neighbours.support_radius, 0.0)
    return bool(2.0 * _max_displacement(x, neighbours.x_built, period) + growth < neighbours.skin)


def list_pairs(nl: NeighbourList, x: np.ndarray, radius: float, period: np.ndarray | None = None) -> np.ndarray:
    """Ordered pairs (i, j), i != j, of a Verlet list closer than ``radius``; (P, 2)."""
    i = np.repeat(np.arange(len(x)), np.diff(nl.start))
    pairs = np.stack([i, nl.index], axis=1)
    delta = x[pairs[:, 0]] - x[pairs[:, 1]]
    delta = _fold(delta, _no_period(x.shape[1]) if period is None else period)
    d2 = (delta**2).sum(axis=1)
    return pairs[(pairs[:, 0] != pairs[:, 1]) & (d2 < radius * radius)]


def _fold(delta: np.ndarray, period: np.ndarray) -> np.ndarray:
    safe = np.where(period > 0, period, 1.0)
    return np.where(period > 0, delta - safe * np.floor(delta / safe + 0.5), delta)


def all_pairs(x: np.ndarray, radius: float, period: np.ndarray | None = None) -> np.ndarray:
    """Ordered pairs (i, j), i != j, closer than ``radius`` by dense numpy distances: the
    independent reference for the compiled searches (small N only)."""
    delta = x[:, None, :] - x[None, :, :]
    d2 = (_fold(delta, _no_period(x.shape[1]) if period is None else period) ** 2).sum(axis=-1)
    np.fill_diagonal(d2, np.inf)
    i, j = np.nonzero(d2 < radius * radius)
    return np.stack([i, j], axis=1)
