"""Every registered integrator on a harmonic oscillator at the plugin level: the error falls with
dt at the scheme's formal order (integrator issue, acceptance 1), and a field the plugins evolve
besides x and v is integrated like them."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import small_tank
from helpers import run_steps, simulation, sound_wave

from sphfw.particles import FLUID
from sphfw.registry import get_registry
from sphfw.sdk.testing import check_integrator_order

REG = get_registry()
ORDER = {"euler": 1, "leapfrog": 2, "velocity_verlet": 2, "symplectic": 2, "predictor_corrector": 2,
         "tvd_rk3": 3, "rk4": 4, "verlet": 2}
"""Formal orders. ``verlet``'s Euler step every 40 steps slows its convergence at coarse dt:
measured slopes 1.6, 1.7, 1.92, 1.98 from 64 to 1024 steps per period (2.00 throughout without
the Euler steps)."""


@pytest.mark.parametrize("name", REG.names("integrator"))
def test_error_falls_at_the_formal_order(name: str) -> None:
    # acceptance: slope within 0.3 of the formal order (sphfw.sdk.testing.check_integrator_order)
    check_integrator_order(REG.get("integrator", name).cls, ORDER[name])


def test_every_integrator_has_an_expected_order() -> None:
    assert set(REG.names("integrator")) == set(ORDER)


EVOLVING = {
    "rho": {"density": "continuity", "eos": "tait", "viscosity": "monaghan_artificial"},
    "p": {"density": "continuity", "eos": "edac", "viscosity": "monaghan_artificial"},
    "h, av_alpha": {"density": "continuity", "eos": "tait", "smoothing_length": "continuity",
                    "viscosity": "morris_monaghan_switch"},
}
"""Physics choices that make the integrators advance fields besides x and v."""


@pytest.mark.parametrize("evolved", EVOLVING)
@pytest.mark.parametrize("name", REG.names("integrator"))
def test_every_integrator_advances_every_evolved_field_in_the_tank(name: str, evolved: str) -> None:
    # The integrator is plain Python over whatever fields the plugins evolve, so it is tested on
    # one compiled scheme per set of evolved fields rather than in the pairwise combinations
    # (test_combinations.py), where each row compiles a scheme of its own.
    data = small_tank(dx=0.05, depth=0.5, width=0.5, kernel={"name": "wendland_c2", "h_factor": 1.5},
                      boundary="dynamic_particles", integrator=name, **EVOLVING[evolved])
    data["scene"]["walls"][0]["layers"] = 4
    sim = simulation(data)
    assert set(evolved.split(", ")) <= set(sim.state.evolved)
    start = {field: sim.state.fields[field].copy() for field in sim.state.evolved}
    run_steps(sim, 50)
    f = sim.state.fields
    fluid = f["kind"] == FLUID
    for field in sim.state.evolved:
        assert np.all(np.isfinite(f[field])), field
    for field in evolved.split(", "):
        assert not np.array_equal(f[field][fluid], start[field][fluid]), f"{field} did not change"
    x = f["x"][fluid]
    assert x[:, 0].min() > 0.0 and x[:, 0].max() < 0.5 and x[:, 1].min() > 0.0


@pytest.mark.slow
@pytest.mark.parametrize("name", ["symplectic", "verlet", "leapfrog"])
def test_total_energy_of_an_inviscid_sound_wave_holds_over_ten_thousand_steps(name: str) -> None:
    # Integrator issue, acceptance 2: the semi-discrete equations (symmetric pressure force,
    # pressure work of the thermal energy equation) conserve kinetic plus internal energy
    # exactly, so the change is the integrator's: within 0.5 % over 10^4 steps. Measured: see the
    # assertion message; docs/validation.md has every integrator's drift.
    sim = run_steps(simulation(sound_wave(name, 10_000)), 10_000)
    start = simulation(sound_wave(name, 10_000)).diagnostics(0.0)["total_energy"]
    drift = sim.diagnostics(0.0)["total_energy"] / start - 1.0
    assert sim.state.step == 10_000
    assert abs(drift) < 0.005, drift


def test_the_time_step_takes_the_integrators_courant_number_unless_the_config_gives_one() -> None:
    def first_dt(integrator: str, timestep: str | dict = "cfl") -> float:  # type: ignore[type-arg]
        data = small_tank(dx=0.1, kernel={"name": "wendland_c2", "h_factor": 1.5}, density="continuity",
                          integrator=integrator, timestep=timestep)
        return simulation(data).dt

    default = REG.get("integrator", "euler").cls.default_cfl / REG.get("integrator", "symplectic").cls.default_cfl
    assert default == pytest.approx(0.3)  # 0.075 / 0.25: euler is stable on a tank at rest up to 0.1 only (docs/stability.md)
    assert first_dt("euler") / first_dt("symplectic") == pytest.approx(default, rel=1e-12)
    given = {"name": "cfl", "cfl": 0.3}
    assert first_dt("euler", given) == pytest.approx(first_dt("symplectic", given), rel=1e-12)


def test_a_fixed_time_step_is_taken_as_given_and_named_in_the_diagnostics() -> None:
    data = small_tank(dx=0.1, kernel={"name": "wendland_c2", "h_factor": 1.5}, density="continuity",
                      timestep={"name": "fixed", "dt": 1.0e-4})
    sim = run_steps(simulation(data), 5)
    assert sim.state.time == pytest.approx(5.0e-4, rel=1e-12)
    assert sim.diagnostics(0.0)["dt_limit"] == "fixed"
