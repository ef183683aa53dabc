"""Cell lists find exactly the pairs a direct all-pairs search finds."""
from __future__ import annotations

import numpy as np
import pytest

from sphfw.neighbours import all_pairs, build_cells, cell_list_pairs


def as_set(pairs: np.ndarray) -> set[tuple[int, int]]:
    return {(int(i), int(j)) for i, j in pairs}


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("seed", range(5))
def test_cell_lists_equal_all_pairs(dim: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = {1: 300, 2: 600, 3: 800}[dim]
    x = rng.uniform(-1.0, 2.0, size=(n, dim)) * rng.uniform(0.3, 3.0, size=dim)
    radius = rng.uniform(0.05, 0.5)
    found = as_set(cell_list_pairs(x, radius))
    expected = as_set(all_pairs(x, radius))
    assert found == expected
    assert len(expected) > n // 10  # the test exercises real neighbourhoods


def test_clustered_points_and_cell_boundaries() -> None:
    # Points on a lattice whose spacing equals the radius: pairs at exactly r = radius are excluded.
    g = np.arange(10) * 0.1
    x = np.stack(np.meshgrid(g, g, indexing="ij"), -1).reshape(-1, 2)
    x = np.concatenate([x, x[:5] + 1e-9])
    assert as_set(cell_list_pairs(x, 0.1 + 1e-12)) == as_set(all_pairs(x, 0.1 + 1e-12))


def test_every_particle_is_in_exactly_one_cell() -> None:
    x = np.random.default_rng(1).normal(size=(1000, 3))
    cells = build_cells(x, 0.3)
    assert sorted(cells.order.tolist()) == list(range(1000))
    assert cells.start[-1] == 1000
