"""Cell lists and the Verlet lists built from them find exactly the pairs all-pairs search finds."""
from __future__ import annotations

import numpy as np
import pytest

from sphfw.neighbours import all_pairs, build_cells, build_neighbour_list, is_valid, neighbour_list_pairs


def as_set(pairs: np.ndarray) -> set[tuple[int, int]]:
    return {(int(i), int(j)) for i, j in pairs}


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("seed", range(5))
def test_cell_lists_equal_all_pairs(dim: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = {1: 300, 2: 600, 3: 800}[dim]
    x = rng.uniform(-1.0, 2.0, size=(n, dim)) * rng.uniform(0.3, 3.0, size=dim)
    radius = rng.uniform(0.05, 0.5)
    expected = as_set(all_pairs(x, radius))
    assert as_set(neighbour_list_pairs(x, radius)) == expected
    assert as_set(neighbour_list_pairs(x, radius, skin=0.3 * radius)) == expected
    assert len(expected) > n // 10  # the test exercises real neighbourhoods


def test_clustered_points_and_cell_boundaries() -> None:
    # Points on a lattice whose spacing equals the radius: pairs at exactly r = radius are excluded.
    g = np.arange(10) * 0.1
    x = np.stack(np.meshgrid(g, g, indexing="ij"), -1).reshape(-1, 2)
    x = np.concatenate([x, x[:5] + 1e-9])
    assert as_set(neighbour_list_pairs(x, 0.1 + 1e-12)) == as_set(all_pairs(x, 0.1 + 1e-12))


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
    nl = build_neighbour_list(x, radius, skin)
    listed = {(i, int(j)) for i in range(len(x)) for j in nl.index[nl.start[i]:nl.start[i + 1]]}
    step = rng.normal(size=x.shape)
    step *= 0.499 * skin / np.linalg.norm(step, axis=1).max()  # largest move just under skin / 2
    moved = x + step
    assert is_valid(nl, moved)
    assert as_set(all_pairs(moved, radius)) <= listed
    assert not is_valid(nl, x + 1.01 * step / 0.499 * 0.5)
