"""Every combination of the installed plugins runs the hydrostatic tank for 200 steps.

PySDM-style: parametrised over every registered choice of every slot, so a new plugin is
tested with all the others the moment it is installed. When the catalogue grows past what CI
can afford, switch ALL_COMBINATIONS to a pairwise-covering sample.
"""
from __future__ import annotations

import itertools

import numpy as np
import pytest
from conftest import small_tank
from helpers import run_steps, simulation

from sphfw.particles import FLUID
from sphfw.registry import get_registry

REG = get_registry()
SLOTS = ("kernel", "density", "eos", "viscosity", "boundary", "integrator")
ALL_COMBINATIONS = list(itertools.product(*(REG.names(slot) for slot in SLOTS)))


@pytest.mark.parametrize(",".join(SLOTS), ALL_COMBINATIONS)
def test_combination_runs_the_tank_without_nan(kernel: str, density: str, eos: str, viscosity: str, boundary: str, integrator: str) -> None:
    # A free surface cannot hold tension. Summation density under-counts there (the kernel is
    # truncated), and without a floor the tension (up to -B for Tait) tears the surface and pulls
    # it into dynamic walls within 40 steps (measured); with it, 1000 steps stay calm.
    data = small_tank(dx=0.05, depth=0.5, width=0.5, kernel=kernel, density=density,
                      eos={"name": eos, "pressure_floor": 0.0}, viscosity=viscosity, boundary=boundary,
                      integrator=integrator)
    sim = run_steps(simulation(data), 200)
    f = sim.state.fields
    for name in ("x", "v", "rho", "p"):
        assert np.all(np.isfinite(f[name])), name
    fluid = f["kind"] == FLUID
    x = f["x"][fluid]
    # Wall particles sit from dx/2 outside the walls' inner surface; fluid must stay inside it.
    assert x[:, 0].min() > 0.0 and x[:, 0].max() < 0.5 and x[:, 1].min() > 0.0
    assert sim.state.time > 0.0
