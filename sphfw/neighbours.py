"""Neighbour search: cell lists, then Verlet lists.

Cell lists (review section 2.4: particles binned in cells of the kernel support, each looking
only into the 3^D adjacent cells; here cells a third of the search radius (support plus skin)
across, each looking into the 7^D around it, row by row, which tests fewer far candidates) find
the pairs within the support radius plus a skin; the resulting Verlet list serves every pass
of every evaluation until some particle has moved far enough to miss a pair, so the cell walk,
which costs as much as the physics, is paid once every few steps. Along a periodic axis the cells wrap around and distances are minimum images. A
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
CELL_REACH = 3
"""The searches' cells are this many times smaller than the search radius across, so that the
cells walked (2 CELL_REACH + 1 along each axis) hug the search ball: at 1 the 3^D cells hold
2.9 (2D) to 6.4 (3D) times the particles within the radius, at 3 1.7 and 3.0 times."""


@dataclass
class CellList:
    origin: np.ndarray  # (D,) lower corner of cell (0, ..., 0)
    size: np.ndarray  # (D,) cell side per axis: at least the search radius / reach
    reach: int  # a particle's neighbours lie within this many cells of its own along each axis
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
                period: np.ndarray | None = None, reach: int = 1) -> CellList:
    """Cell list of positions ``x`` (N, D <= 3) with cells no smaller than ``radius / reach``, or
    than radius / (reach - 1), ... where the finer grid would have more cells than particles
    scattered far apart justify (``MAX_CELLS_PER_PARTICLE``); ``reach`` of the result says which.

    Along an axis with ``period[d] > 0`` the grid spans [lower[d], lower[d] + period[d]) in a
    whole number of cells and wraps around; elsewhere it spans the particles.
    """
    dim = x.shape[1]
    if not 1 <= dim <= 3:
        raise ValueError(f"cell lists are for 1 to 3 dimensions, not {dim}")
    period = _no_period(dim) if period is None else np.asarray(period, dtype=float)
    lo, hi = _bounds(x)
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
        raise InstabilityError("non-finite particle position found while building the cell list")
    periodic = period > 0
    most = MAX_CELLS_PER_PARTICLE * x.shape[0] + FREE_CELLS
    for cells_per_radius in range(reach, 0, -1):  # coarser cells where finer ones would not fit
        side = radius / cells_per_radius
        shape = np.floor((hi - lo) / side).astype(np.int64) + 1
        if periodic.any():
            shape[periodic] = np.maximum(np.floor(period[periodic] / side), 1).astype(np.int64)
        if float(np.prod(shape.astype(float))) <= most:
            break
    else:
        raise InstabilityError(
            f"particles spread over {np.round(hi - lo, 3).tolist()} m, more than "
            f"{MAX_CELLS_PER_PARTICLE} cells of the search radius per particle: particles have flown away"
        )
    size = np.full(dim, float(side))
    origin = lo.copy()
    if periodic.any():
        assert lower is not None
        size[periodic] = period[periodic] / shape[periodic]
        origin[periodic] = np.asarray(lower, dtype=float)[periodic]
    coords, start, order = _sort_by_cell(x, origin, size, shape, periodic)
    return CellList(origin, size, cells_per_radius, shape, periodic, coords, start, order)


@njit(inline="always")
def _visited(n, reach, wraps):
    """Cells visited along an axis of ``n`` cells: 2 reach + 1 around a particle's, or all of
    them once along a periodic axis too short for that (so that no pair is found twice)."""
    return n if wraps and n <= 2 * reach else 2 * reach + 1


@njit(inline="always")
def _visited_cell(c, m, n, reach, wraps):
    """Coordinate of the m-th cell visited around cell c along an axis, or -1 off the grid."""
    if wraps:
        return m if n <= 2 * reach else (c - reach + m) % n
    c = c - reach + m
    return c if 0 <= c < n else -1


@njit(inline="always")
def _row_ranges(c, n, reach, wraps):
    """The cells visited around cell c along the last axis as up to two inclusive ranges
    (a0..b0, a1..b1; the second empty unless the row wraps): cells adjacent along the last axis
    are adjacent in the cell order, so each range is one run of sorted particles."""
    if wraps and n <= 2 * reach:
        return 0, n - 1, 0, -1
    lo, hi = c - reach, c + reach
    if not wraps:
        return max(lo, 0), min(hi, n - 1), 0, -1
    if lo < 0:
        return lo + n, n - 1, 0, hi
    if hi >= n:
        return lo, n - 1, 0, hi - n
    return lo, hi, 0, -1


@njit(inline="always")
def _component2(point, x, j, d, period):
    delta = point[d] - x[j, d]
    if period is not None and period[d] > 0.0:
        delta = minimum_image(delta, period[d])
    return delta * delta


@njit(inline="always")
def _close(point, x, j, radius2, period):
    # the axes spelled out, not looped over: the search's innermost test, 8 % faster so
    r2 = _component2(point, x, j, 0, period)
    if x.shape[1] > 1:
        r2 += _component2(point, x, j, 1, period)
    if x.shape[1] > 2:
        r2 += _component2(point, x, j, 2, period)
    return r2 < radius2


@njit(inline="always")
def _is_active(active, i):  # type: ignore[no-untyped-def]
    return active is None or active[i]


UNLIMITED = np.iinfo(np.int64).max


@njit(inline="always")
def _scan(point, x, radius2, period, active, order, first, last, index, slot, found, room):
    """Test the sorted particles order[first:last] against ``point``; returns ``found`` plus
    those within the radius, having written them on from index[slot + found] while there is room."""
    for k in range(first, last):
        j = order[k]
        if _is_active(active, j) and _close(point, x, j, radius2, period):
            if index is not None and found < room:
                index[slot + found] = j
            found += 1
    return found


@njit(inline="always")
def _cell_walk(point, cell_of_point, x, radius2, start, order, shape, reach, periodic, period, active, index,
               slot, room=UNLIMITED):
    """Count the particles near ``point`` (in cell ``cell_of_point``) in the cells up to ``reach``
    away along every axis (D <= 3), row by row along the last axis; write the first ``room`` of
    them to index[slot:] unless index is None."""
    dim = x.shape[1]
    found = 0
    # the axes before the last as two nested loops (a 1-cell axis 'p' in 2D, both in 1D): rows are
    # a few particles long, so decoding row numbers by division would cost as much as the tests
    p, q, last = dim - 3, dim - 2, dim - 1
    p_cells = _visited(shape[p], reach, _wraps(periodic, p)) if p >= 0 else 1
    q_cells = _visited(shape[q], reach, _wraps(periodic, q)) if q >= 0 else 1
    a0, b0, a1, b1 = _row_ranges(cell_of_point[last], shape[last], reach, _wraps(periodic, last))
    for mp in range(p_cells):
        cp = _visited_cell(cell_of_point[p], mp, shape[p], reach, _wraps(periodic, p)) if p >= 0 else 0
        if cp < 0:
            continue
        for mq in range(q_cells):
            cq = _visited_cell(cell_of_point[q], mq, shape[q], reach, _wraps(periodic, q)) if q >= 0 else 0
            if cq < 0:
                continue
            row = (cp * shape[q] + cq if q >= 0 else 0) * shape[last]
            found = _scan(point, x, radius2, period, active, order, start[row + a0], start[row + b0 + 1], index,
                          slot, found, room)
            if a1 <= b1:
                found = _scan(point, x, radius2, period, active, order, start[row + a1], start[row + b1 + 1],
                              index, slot, found, room)
    return found


@njit(inline="always")
def _wraps(periodic, d):
    return periodic is not None and d >= 0 and periodic[d]


@njit(parallel=True, cache=True)
def _cell_neighbours(x, radius, coords, start, order, shape, reach, periodic, period, active, room):
    """One walk per particle, into a buffer of ``room`` slots each, then the CSR arrays filled
    from it; a particle with more neighbours than that walks again into its place. (Counting in
    one walk and filling in a second cost twice the walk.)"""
    n = x.shape[0]
    radius2 = radius * radius
    counts = np.zeros(n + 1, dtype=np.int64)
    buffer = np.empty(n * room, dtype=np.int32)
    for i in prange(n):
        if _is_active(active, i):
            counts[i + 1] = _cell_walk(x[i], coords[i], x, radius2, start, order, shape, reach, periodic, period,
                                       active, buffer, i * room, room)
    offsets = np.cumsum(counts)
    index = np.empty(offsets[-1], dtype=np.int64)
    for i in prange(n):
        found = counts[i + 1]
        if found <= room:
            for k in range(found):
                index[offsets[i] + k] = buffer[i * room + k]
        else:
            _cell_walk(x[i], coords[i], x, radius2, start, order, shape, reach, periodic, period, active, index,
                       offsets[i])
    return offsets, index


BUFFER_MARGIN = 1.5
"""Room per particle in the one-walk build: this many times the neighbours a particle has on
average, estimated from the particles per cell (see ``_room``)."""


@njit(cache=True)
def _occupancy_seen(start):  # type: ignore[no-untyped-def]
    """Sum over cells of their particle count squared: n times the mean count of a particle's own
    cell (one compiled pass; numpy's took a tenth of a build with cells a third of the radius)."""
    total = 0.0
    for k in range(start.shape[0] - 1):
        total += float(start[k + 1] - start[k]) ** 2
    return total


def _room(cells: CellList, n: int) -> int:
    """Buffer slots per particle: the mean particles in a particle's cell times the cells the
    search ball covers (2 reach in 1D, pi reach^2 in 2D, 4/3 pi reach^3 in 3D), with a margin;
    the few particles beyond it (a crowd at a wall) walk twice. At most 2^25 / n slots (int32:
    128 MB in all, so that a million particles in 3D do not hold a quarter of a gigabyte for it)."""
    dim = cells.shape.shape[0]
    per_cell = _occupancy_seen(cells.start) / max(n, 1)
    ball = {1: 2.0, 2: np.pi, 3: 4.0 * np.pi / 3.0}[dim] * cells.reach**dim
    room = int(BUFFER_MARGIN * per_cell * ball) + 1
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
    cells = build_cells(x, radius, lower, period, CELL_REACH)
    periodic = period > 0
    room = _room(cells, x.shape[0])
    if not periodic.any():
        return _cell_neighbours(x, radius, cells.coords, cells.start, cells.order, cells.shape, cells.reach, None,
                                None, _unless_all(active), room)
    return _cell_neighbours(x, radius, cells.coords, cells.start, cells.order, cells.shape, cells.reach,
                            cells.periodic, period, _unless_all(active), room)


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
def _point_neighbours(points, queried, x, radius, origin, size, shape, reach, start, order, periodic, period,
                      active):
    n = points.shape[0]
    radius2 = radius * radius
    counts = np.zeros(n + 1, dtype=np.int64)
    for i in prange(n):
        if queried[i]:
            cell = _cell_of(points[i], origin, size, shape, periodic)
            counts[i + 1] = _cell_walk(points[i], cell, x, radius2, start, order, shape, reach, periodic, period,
                                       active, None, 0)
    offsets = np.cumsum(counts)
    index = np.empty(offsets[-1], dtype=np.int64)
    for i in prange(n):
        if queried[i]:
            cell = _cell_of(points[i], origin, size, shape, periodic)
            _cell_walk(points[i], cell, x, radius2, start, order, shape, reach, periodic, period, active, index,
                       offsets[i])
    return offsets, index


def point_neighbours(points: np.ndarray, queried: np.ndarray, x: np.ndarray, radius: float, lower: np.ndarray,
                     period: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each point i with ``queried[i]``, the active particles of ``x`` within ``radius`` of
    ``points[i]`` (``points`` and ``x`` may differ: mirror points of wall particles and the fluid),
    in the CSR form of the searches; the other points have none."""
    _check_period(radius, period)
    cells = build_cells(x, radius, lower, period, CELL_REACH)
    return _point_neighbours(points, queried, x, radius, cells.origin, cells.size, cells.shape, cells.reach,
                             cells.start, cells.order, cells.periodic, period, active)


def cell_order(x: np.ndarray, radius: float, lower: np.ndarray, period: np.ndarray) -> np.ndarray:
    """The particles in the order of the cells of ``build_cells`` (cells a search radius across)."""
    return build_cells(x, radius, lower, period).order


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
