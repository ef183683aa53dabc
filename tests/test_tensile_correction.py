"""Monaghan (2000) artificial pressure against the tensile instability.

A periodic block at rest under uniform tension (linear EOS, background pressure -5000 Pa, i.e.
p = -0.05 rho0 c0^2), its lattice shaken by 2 % of dx. Without a correction the attraction
between particles in tension pairs them up (measured over the test's 300 steps: the closest pair
at 0.03 dx); with the artificial pressure the closest pair stays at 0.79 dx over those steps and
above 0.39 dx over 1500 (measured separately). The bounds, 0.15 dx and 0.3 dx, sit between the
two with room for the random start.
"""
from __future__ import annotations

import numpy as np
import pytest
from helpers import block_in_tension, run_steps, shake, simulation

DX = 0.05  # helpers.block_in_tension's spacing


def closest_pair_over(correction: str, steps: int) -> tuple[float, np.ndarray]:
    sim = simulation(block_in_tension(correction))
    shake(sim, 0.02, seed=2)
    f = sim.state.fields
    momentum0 = (f["m"][:, None] * f["v"]).sum(axis=0)
    closest = np.inf
    for _ in range(steps // 50):
        run_steps(sim, 50)
        closest = min(closest, float(sim.state.rates["rmin"].min()) / DX)
    momentum = (f["m"][:, None] * f["v"]).sum(axis=0) - momentum0
    return closest, momentum / (f["m"][:, None] * np.abs(f["v"])).sum()


@pytest.mark.parametrize("correction, paired", [("none", True), ("monaghan_artificial_pressure", False)])
def test_artificial_pressure_prevents_pairing_under_tension(correction: str, paired: bool) -> None:
    closest, momentum = closest_pair_over(correction, 300)
    if paired:
        assert closest < 0.15, closest
    else:
        assert closest > 0.3, closest
    assert np.all(np.abs(momentum) < 1e-10)  # the pair force is antisymmetric
