"""Lax's shock tube against the exact Riemann solution (issue 35, item 4): the shipped config
(configs/lax_shock_tube_1d.yaml, dx = 0.002) coarsened to dx = 0.004 and 0.008, the same scheme
as Sod's tube (tests/test_sod_shock_tube.py). Its gas is at rho = 0.445 and 0.5: a scene rho0
left at its default 1000 must not change the run (h follows each particle's own m and rho)."""
from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from conftest import CONFIGS, load_yaml
from helpers import shock_tube_l1, simulation
from sphfw_std.theory.riemann import star_state

from sphfw.particles import FLUID
from sphfw.simulation import Simulation

LEFT, RIGHT, GAMMA, X0, T = (0.445, 0.698, 3.528), (0.5, 0.0, 0.571), 1.4, 0.5, 0.14
WINDOW = (0.1, 0.9)
U_STAR = star_state(LEFT, RIGHT, GAMMA)[1]  # 1.5287
SHOCK = 0.8471  # exact shock position at t = 0.14 (sphfw_std.theory.riemann: shock speed 2.4793)
RIGHT_SPACING = 0.89  # equal masses: rho_L dx_L = rho_R dx_R, dx_R = 0.445 / 0.5 dx_L


def lax(dx: float, keep_rho0: bool = True) -> dict[str, Any]:
    """The shipped config at left spacing ``dx`` (the right block at 0.89 dx, as long as before)."""
    data = load_yaml(CONFIGS / "lax_shock_tube_1d.yaml")
    data["scene"]["dx"] = dx
    right = data["scene"]["fluid"][1]
    right["dx"] = RIGHT_SPACING * dx
    right["box"]["upper"] = [0.5 + round(0.7 / (RIGHT_SPACING * dx)) * RIGHT_SPACING * dx]  # whole spacings
    if not keep_rho0:
        del data["scene"]["rho0"]  # left at its default, 1000 kg/m^3
    data["run"]["progress"] = False
    return data


def total_energy(sim: Simulation) -> float:
    f = sim.state.fields
    return float((f["m"] * (0.5 * (f["v"] ** 2).sum(axis=1) + f["e"])).sum())


def run(data: dict[str, Any]) -> tuple[Simulation, float, float]:
    """Stepped to t = 0.14, with the total energy and momentum at t = 0."""
    sim = simulation(data)
    f = sim.state.fields
    e0, p0 = total_energy(sim), float((f["m"] * f["v"][:, 0]).sum())
    while sim.state.time < T - 1e-12:
        sim.advance(t_stop=T)
    return sim, e0, p0


def l1_errors(sim: Simulation) -> dict[str, float]:
    return shock_tube_l1(sim, T, X0, LEFT, RIGHT, GAMMA, U_STAR, WINDOW)


@pytest.fixture(scope="module")
def runs() -> dict[float, tuple[Simulation, float, float]]:
    return {dx: run(lax(dx)) for dx in (0.004, 0.008)}


def test_lax_matches_the_exact_solution_and_converges(runs) -> None:  # type: ignore[no-untyped-def]
    fine, coarse = l1_errors(runs[0.004][0]), l1_errors(runs[0.008][0])
    print("L1 errors, dx = 0.004 / 0.008:", fine, coarse)
    # Measured at dx = 0.004: 1.44 / 0.73 / 0.57 % (density, velocity, pressure). Each bound sits
    # between that and the nearest wrong scheme measured at the same dx: alpha = 0.1, beta = 0.2
    # (too little viscosity: post-shock ringing) 3.23 / 2.14 / 1.05 %; constant h instead of
    # h from density 2.82 / 1.18 / 1.16 %; cubic spline at h = 1.3 dx (over-smoothed) 2.90 / 1.95 /
    # 0.92 %. The shipped dx = 0.002 gives 0.79 / 0.44 / 0.30 % (docs/validation.md).
    bounds = {"density": 0.020, "velocity": 0.010, "pressure": 0.008}
    for name, bound in bounds.items():
        assert fine[name] < bound, (name, fine[name])
        # first-order convergence at the shock: measured ratios 0.47 / 0.34 / 0.41 from
        # dx = 0.008 to 0.004; a scheme that stops converging (an error floor) fails 0.7
        assert fine[name] < 0.7 * coarse[name], (name, coarse[name], fine[name])


def test_lax_shock_stands_where_the_exact_solution_has_it(runs) -> None:  # type: ignore[no-untyped-def]
    # The last particle above the midpoint of the post- and pre-shock densities (1.3041 and 0.5):
    # measured 0.8465 at dx = 0.004 (0.0006 behind the exact 0.8471). A wrong post-shock state
    # (a lost heating term, a wrong gamma) moves the shock by its speed error times 0.14 s;
    # two right-block spacings (0.0071 m) allow the smearing over a few h.
    f = runs[0.004][0].state.fields
    x, rho = f["x"][:, 0], f["rho"]
    shock = x[(x < 1.0) & (rho > 0.5 * (1.3041 + 0.5))].max()
    assert abs(shock - SHOCK) < 2 * RIGHT_SPACING * 0.004, shock
    plateau = (x > 0.74) & (x < 0.82)  # between the contact (0.714) and the shock
    assert abs(rho[plateau].mean() / 1.3041 - 1.0) < 0.01, rho[plateau].mean()  # measured 1.3041


def test_lax_conserves_energy_and_momentum(runs) -> None:  # type: ignore[no-untyped-def]
    for sim, e0, p0 in runs.values():
        f = sim.state.fields
        assert abs(total_energy(sim) / e0 - 1.0) < 1e-3  # the viscous heating returns what it removes
        assert abs(float((f["m"] * f["v"][:, 0]).sum()) / p0 - 1.0) < 1e-12  # free ends: no wall, no force
        assert np.all(f["kind"] == FLUID) and np.all(f["m"] == f["m"][0])  # equal masses, as set up


def test_a_scene_rho0_left_at_its_default_changes_nothing() -> None:
    """Issue 35, item 4: the Lax tube written without scene.rho0 (default 1000 kg/m^3, its gas at
    0.445 and 0.5) ran with h = h0 rho0 / rho = 2000 dx and exited 0 with an L1 density error
    above 100 %. h now follows each particle's own mass and density, so the run is the same
    bit for bit as with rho0 = 0.5."""
    data = lax(0.008, keep_rho0=False)
    default = simulation(data)
    assert default.cfg.scene.rho0 == 1000.0
    f = default.state.fields
    # after the first evaluation, away from the free ends: h = h_factor dx of each block
    x = f["x"][:, 0]
    for lower, upper, spacing in ((-0.4, 0.4, 0.008), (0.6, 1.0, RIGHT_SPACING * 0.008)):
        inside = (x > lower) & (x < upper)
        assert np.allclose(f["h"][inside], spacing, rtol=1e-3), (f["h"][inside].min(), f["h"][inside].max())
    with_rho0 = run(lax(0.008))[0]
    while default.state.time < T - 1e-12:
        default.advance(t_stop=T)
    assert default.state.step == with_rho0.state.step
    for name in ("x", "v", "rho", "p", "e", "h"):
        np.testing.assert_array_equal(default.state.fields[name], with_rho0.state.fields[name], err_msg=name)
