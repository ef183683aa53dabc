"""Every registered neighbour search finds exactly the pairs a dense numpy search finds, with
and without periodic axes; Verlet lists built from them stay complete while they claim to."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sphfw import neighbours
from sphfw.errors import InstabilityError
from sphfw.neighbours import (
    all_pairs,
    build_cells,
    build_neighbour_list,
    cell_list_neighbours,
    is_valid,
    list_pairs,
    point_neighbours,
)
from sphfw.registry import get_registry

REG = get_registry()
SEARCHES = REG.names("neighbour_search")


def searcher(name: str):  # type: ignore[no-untyped-def]
    cls = REG.get("neighbour_search", name).cls
    return cls(cls.Parameters()).find


def as_set(pairs: np.ndarray) -> set[tuple[int, int]]:
    return {(int(i), int(j)) for i, j in pairs}


@st.composite
def clouds(draw, dim: int):  # type: ignore[no-untyped-def]
    """Points in a box, uniform or in tight clusters (with exact duplicates), some axes periodic.

    Along periodic axes points may lie up to 10 % of a period outside the box, as they do in
    the middle of a time step before positions are wrapped.
    """
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    n = draw(st.integers(2, 250))
    lengths = np.array([draw(st.floats(0.5, 3.0)) for _ in range(dim)])
    periodic = np.array([draw(st.booleans()) for _ in range(dim)])
    period = np.where(periodic, lengths, 0.0)
    limit = 0.5 * lengths[periodic].min() if periodic.any() else 1.0
    radius = draw(st.floats(0.05, min(0.5, limit)))
    if draw(st.booleans()):
        x = rng.uniform(0.0, 1.0, size=(n, dim)) * lengths
    else:
        centres = rng.uniform(0.0, 1.0, size=(draw(st.integers(1, 5)), dim)) * lengths
        x = centres[rng.integers(0, len(centres), n)] + rng.normal(scale=0.3 * radius, size=(n, dim))
        x[: n // 10] = x[n // 10: 2 * (n // 10)]  # coincident points
    x = np.where(periodic, x + rng.uniform(-0.1, 0.1, size=x.shape) * lengths, x)
    return np.ascontiguousarray(x), radius, period


@pytest.fixture(params=[1, 2, 3], ids=lambda reach: f"reach{reach}")
def cell_reach(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> int:
    """The cell-list searches with cells 1, 1/2 and 1/3 of the radius across (the default is
    ``neighbours.CELL_REACH``): periodic axes of few cells wrap differently at each."""
    monkeypatch.setattr(neighbours, "CELL_REACH", request.param)
    return int(request.param)


@pytest.mark.parametrize("name", SEARCHES)
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_search_equals_dense_reference(name: str, dim: int, cell_reach: int) -> None:
    find = searcher(name)

    @settings(max_examples=40, deadline=None)
    @given(clouds(dim))
    def check(cloud: tuple[np.ndarray, float, np.ndarray]) -> None:
        x, radius, period = cloud
        nl = build_neighbour_list(find, x, radius, 0.0, np.zeros(dim), period)
        assert as_set(list_pairs(nl, x, radius, period)) == as_set(all_pairs(x, radius, period))
        # Each particle lists itself once and nobody twice.
        for i in range(len(x)):
            listed = nl.index[nl.start[i]:nl.start[i + 1]]
            assert len(set(listed.tolist())) == len(listed) and i in listed

    check()


@pytest.mark.parametrize("margin", [1e-3, 1.5])
def test_a_particle_beyond_its_buffer_room_walks_again(monkeypatch: pytest.MonkeyPatch, margin: float) -> None:
    """The cell-list search walks each particle once into ``room`` buffer slots; with a margin so
    small that there is one slot, every particle overflows it and walks a second time into its
    place. Both give the dense reference's pairs, in the same order."""
    monkeypatch.setattr(neighbours, "BUFFER_MARGIN", margin)
    x = np.random.default_rng(3).uniform(0.0, 1.0, size=(400, 2))
    nl = build_neighbour_list(cell_list_neighbours, x, 0.1, 0.0, np.zeros(2), np.zeros(2))
    assert as_set(list_pairs(nl, x, 0.1, np.zeros(2))) == as_set(all_pairs(x, 0.1, np.zeros(2)))
    monkeypatch.setattr(neighbours, "BUFFER_MARGIN", 1.5)
    again = build_neighbour_list(cell_list_neighbours, x, 0.1, 0.0, np.zeros(2), np.zeros(2))
    assert np.array_equal(nl.index, again.index) and np.array_equal(nl.start, again.start)


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_point_search_finds_the_particles_near_each_queried_point(dim: int, cell_reach: int) -> None:
    # the mirror points of wall particles against the fluid: query points anywhere (outside
    # the particles' grid too), only the queried ones get neighbours, inactive particles none
    @settings(max_examples=30, deadline=None)
    @given(clouds(dim), st.integers(0, 2**32 - 1))
    def check(cloud: tuple[np.ndarray, float, np.ndarray], seed: int) -> None:
        x, radius, period = cloud
        rng = np.random.default_rng(seed)
        lo, hi = x.min(axis=0) - 2 * radius, x.max(axis=0) + 2 * radius
        points = np.ascontiguousarray(rng.uniform(lo, hi, size=(60, dim)))
        queried = rng.uniform(size=60) < 0.7
        active = rng.uniform(size=len(x)) < 0.8
        start, index = point_neighbours(points, queried, x, radius, np.zeros(dim), period, active)
        candidates = np.concatenate([points, x])
        found = {(int(i), int(j) + 60) for i in range(60) for j in index[start[i]:start[i + 1]]}
        expected = {(int(i), int(j)) for i, j in all_pairs(candidates, radius, period)
                    if i < 60 and queried[i] and j >= 60 and active[j - 60]}
        assert found == expected

    check()


@pytest.mark.parametrize("name", SEARCHES)
def test_inactive_particles_are_nobodys_neighbour(name: str) -> None:
    rng = np.random.default_rng(3)
    x = rng.uniform(0.0, 1.0, size=(300, 2))
    active = rng.uniform(size=300) > 0.3
    start, index = searcher(name)(x, 0.15, np.zeros(2), np.zeros(2), active)
    assert np.all(np.diff(start)[~active] == 0)
    assert np.all(active[index])


@pytest.mark.parametrize("name", SEARCHES)
def test_a_period_shorter_than_two_radii_is_refused(name: str) -> None:
    x = np.random.default_rng(0).uniform(size=(50, 2))
    with pytest.raises(InstabilityError, match="periodic length"):
        searcher(name)(x, 0.3, np.zeros(2), np.array([0.5, 0.0]), np.ones(50, dtype=bool))


def test_periodic_images_are_found_across_the_seam() -> None:
    x = np.array([[0.01, 0.5], [0.99, 0.5], [0.5, 0.5]])
    pairs = as_set(all_pairs(x, 0.05, np.array([1.0, 0.0])))
    assert pairs == {(0, 1), (1, 0)}
    nl = build_neighbour_list(cell_list_neighbours, x, 0.05, 0.0, np.zeros(2), np.array([1.0, 0.0]))
    assert as_set(list_pairs(nl, x, 0.05, np.array([1.0, 0.0]))) == pairs


def test_every_particle_is_in_exactly_one_cell() -> None:
    x = np.random.default_rng(1).normal(size=(1000, 3))
    cells = build_cells(x, 0.3)
    assert sorted(cells.order.tolist()) == list(range(1000))
    assert cells.start[-1] == 1000


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_verlet_list_holds_every_pair_until_half_the_skin_is_used(dim: int) -> None:
    rng = np.random.default_rng(dim)
    x = rng.uniform(0.0, 1.0, size=(400, dim))
    radius, skin = 0.2, 0.04
    nl = build_neighbour_list(cell_list_neighbours, x, radius, skin)
    listed = {(i, int(j)) for i in range(len(x)) for j in nl.index[nl.start[i]:nl.start[i + 1]]}
    step = rng.normal(size=x.shape)
    step *= 0.499 * skin / np.linalg.norm(step, axis=1).max()  # largest move just under skin / 2
    moved = x + step
    assert is_valid(nl, moved)
    assert as_set(all_pairs(moved, radius)) <= listed
    assert not is_valid(nl, x + 1.01 * step / 0.499 * 0.5)
    # A growing support radius (variable h) uses up the skin too.
    assert is_valid(nl, x, radius + 0.99 * skin) and not is_valid(nl, x, radius + 1.01 * skin)


def test_wrapping_across_a_period_does_not_invalidate_the_list() -> None:
    x = np.array([[0.999, 0.5], [0.5, 0.5]])
    period = np.array([1.0, 0.0])
    nl = build_neighbour_list(cell_list_neighbours, x, 0.1, 0.02, np.zeros(2), period)
    wrapped = np.array([[0.001, 0.5], [0.5, 0.5]])  # moved 0.002 through the seam
    assert is_valid(nl, wrapped, period=period)
    assert not is_valid(nl, wrapped)  # seen without the period, it jumped a whole box


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("periods_per_radius", [2.0001, 2.2, 7.0 / 3.0 + 1e-3, 2.7, 3.5])
def test_short_periodic_axes_are_walked_once(dim: int, periods_per_radius: float, cell_reach: int) -> None:
    # periods of 6, 7, 8 cells of a third of the radius (and of 2, 3 cells of the radius): the
    # walk must neither miss an image nor visit a wrapped cell twice, along every axis
    rng = np.random.default_rng(dim)
    radius = 0.1
    period = np.full(dim, periods_per_radius * radius)
    x = np.ascontiguousarray(rng.uniform(0.0, 1.0, size=(120, dim)) * period)
    nl = build_neighbour_list(cell_list_neighbours, x, radius, 0.0, np.zeros(dim), period)
    assert as_set(list_pairs(nl, x, radius, period)) == as_set(all_pairs(x, radius, period))
    for i in range(len(x)):
        listed = nl.index[nl.start[i]:nl.start[i + 1]]
        assert len(set(listed.tolist())) == len(listed)


def test_particles_far_apart_get_coarser_cells_not_a_huge_grid() -> None:
    # two clusters 2,000 radii apart: a third-of-a-radius grid would need 36 million cells for
    # 20 particles, more than the limit; the coarser grid (4 million cells) fits, and finds the
    # same pairs
    rng = np.random.default_rng(0)
    x = np.concatenate([rng.uniform(0.0, 0.2, size=(10, 2)), 200.0 + rng.uniform(0.0, 0.2, size=(10, 2))])
    assert build_cells(x, 0.1, reach=3).reach < 3
    nl = build_neighbour_list(cell_list_neighbours, x, 0.1, 0.0)
    assert as_set(list_pairs(nl, x, 0.1)) == as_set(all_pairs(x, 0.1))


class CountingSearch(get_registry().get("neighbour_search", "cell_list").cls):  # type: ignore[misc, name-defined]
    """The cell list, counting each query the core makes of it."""

    def __init__(self, params: object) -> None:
        super().__init__(params)
        self.calls = {"find": 0, "near_points": 0, "spatial_order": 0}

    def find(self, *args: object) -> tuple[np.ndarray, np.ndarray]:
        self.calls["find"] += 1
        return super().find(*args)

    def near_points(self, *args: object) -> tuple[np.ndarray, np.ndarray]:
        self.calls["near_points"] += 1
        return super().near_points(*args)

    def spatial_order(self, *args: object) -> np.ndarray:
        self.calls["spatial_order"] += 1
        return super().spatial_order(*args)


def test_the_run_asks_the_neighbour_search_plugin_for_every_spatial_query() -> None:
    """Pairs, the fluid near a mirror-ghost wall's mirror points, a probe's points and the memory
    order of the re-sort all come from the chosen plugin (issue 36: a search of another kind can
    replace the whole of it)."""
    from conftest import small_tank

    from sphfw.config import resolve
    from sphfw.probes import Probes
    from sphfw.simulation import Simulation

    data = small_tank(boundary="mirror_ghost")
    data["output"]["probes"] = {"bottom": {"point": [0.3, 0.1]}}
    cfg = resolve(data)
    search = CountingSearch(cfg.plugins["neighbour_search"].params)
    cfg.plugins["neighbour_search"] = search
    sim = Simulation.from_config(cfg)
    for _ in range(3):
        sim.advance()
    Probes.of(cfg.output, sim.boundary, sim.state.fields, cfg.source).sample(sim)
    assert search.calls["find"] >= 1 and search.calls["spatial_order"] >= 1
    assert search.calls["near_points"] >= 2  # the mirror points' fluid, then the probe
