"""Sod's shock tube against the exact Riemann solution (issue 4, acceptance 1)."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import CONFIGS, load_yaml
from helpers import shock_tube_l1, simulation

from sphfw.particles import FLUID
from sphfw.simulation import Simulation

LEFT, RIGHT, GAMMA, X0, T = (1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 1.4, 0.5, 0.2
WINDOW = (0.1, 0.9)
U_STAR = 0.9274526  # Toro (1999) table 4.3, test 1


def total_energy(sim: Simulation) -> float:
    f = sim.state.fields
    return float((f["m"] * (0.5 * (f["v"] ** 2).sum(axis=1) + f["e"])).sum())


def l1_errors(sim: Simulation) -> dict[str, float]:
    return shock_tube_l1(sim, T, X0, LEFT, RIGHT, GAMMA, U_STAR, WINDOW)


@pytest.fixture(scope="module")
def runs() -> dict[int, tuple[Simulation, float]]:
    """The shipped config (400 particles in the left half) and one at half its resolution,
    each with its total energy at t = 0."""
    return {n: run(n) for n in (200, 400)}


def run(particles_in_left_half: int, viscosity: dict | None = None) -> tuple[Simulation, float]:  # type: ignore[type-arg]
    data = load_yaml(CONFIGS / "sod_shock_tube_1d.yaml")
    if viscosity is not None:
        data["physics"]["viscosity"] = viscosity
    dx = 0.5 / particles_in_left_half
    data["scene"]["dx"] = dx
    data["scene"]["fluid"][1]["dx"] = 8.0 * dx  # equal masses: rho_L dx_L = rho_R dx_R
    data["run"]["progress"] = False
    sim = simulation(data)
    e0 = total_energy(sim)
    while sim.state.time < T - 1e-12:
        sim.advance(t_stop=T)
    return sim, e0


def test_sod_matches_the_exact_solution_and_converges(runs) -> None:  # type: ignore[no-untyped-def]
    coarse, fine = l1_errors(runs[200][0]), l1_errors(runs[400][0])
    print("L1 errors, 200 / 400 particles in the left half:", coarse, fine)
    for name in ("density", "velocity", "pressure"):
        # The bound, 1 %; measured 0.18 / 0.43 / 0.19 % (density, velocity, pressure).
        # A first-order error in the shock position or a missing heating term costs several %.
        assert fine[name] < 0.01, (name, fine[name])
        assert fine[name] < 0.8 * coarse[name], (name, coarse[name], fine[name])  # converges


def test_sod_conserves_total_energy(runs) -> None:  # type: ignore[no-untyped-def]
    for sim, e0 in runs.values():
        assert abs(total_energy(sim) / e0 - 1.0) < 1e-3


def test_sod_conserves_momentum_and_mass(runs) -> None:  # type: ignore[no-untyped-def]
    for sim, _ in runs.values():
        f = sim.state.fields
        fluid = f["kind"] == FLUID
        assert abs((f["m"][fluid] * f["v"][fluid, 0]).sum()) < 1e-12 * (f["m"] * np.abs(f["v"][:, 0])).sum()
        assert np.all(f["m"] == f["m"][0])  # equal masses, as set up


SHOCK = 0.8504  # exact shock position at t = 0.2 (Toro 1999, test 1: shock speed 1.7522)


def test_morris_monaghan_switch_lowers_alpha_away_from_the_shock(runs) -> None:  # type: ignore[no-untyped-def]
    # Viscosity issue, acceptance 5. Away from the shock region (|x - x_shock| > 0.05, five
    # particle spacings of the right state, wider than the smeared shock), inside 0.1 <= x <= 0.9:
    # mean alpha below 0.2 alpha_max (measured 0.103 with alpha_max = 1: the rarefaction and the
    # contact expand, so alpha decays to alpha_min there), and the L1 density error within 10 %
    # of the constant alpha = 1, beta = 2 run's (measured 0.00172 against 0.00177: lower).
    switched, e0 = run(400, {"name": "morris_monaghan_switch", "alpha_max": 1.0})
    f = switched.state.fields
    x = f["x"][:, 0]
    away = (x >= WINDOW[0]) & (x <= WINDOW[1]) & (np.abs(x - SHOCK) > 0.05)
    assert f["av_alpha"][away].mean() < 0.2 * 1.0, f["av_alpha"][away].mean()
    assert f["av_alpha"][np.abs(x - SHOCK) < 0.02].max() > 0.3  # the switch does turn on at the shock
    constant = l1_errors(runs[400][0])["density"]
    assert l1_errors(switched)["density"] < 1.1 * constant, (l1_errors(switched)["density"], constant)
    assert abs(total_energy(switched) / e0 - 1.0) < 1e-3  # the heating term follows alpha_ij
