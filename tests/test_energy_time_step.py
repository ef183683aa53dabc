"""The energy time-step condition for compressible runs (issue 7), on Noh's problem: a shock into
cold gas, whose exact solution (Noh 1987) is rho = 4, e = 1/2 behind the shock at |x| = t/3 and
rho = 1 ahead of it."""
from __future__ import annotations

import collections

from conftest import CONFIGS, load_yaml
from helpers import simulation
from sphfw_std.theory.measures import noh_density_error

from sphfw.particles import FLUID
from sphfw.simulation import Simulation

T, GAMMA = 0.6, 5.0 / 3.0


def run_noh(cfl: float) -> tuple[Simulation, collections.Counter[str]]:
    """The shipped config at the given Courant number: the final state and how often each
    condition limited the step."""
    data = load_yaml(CONFIGS / "noh_1d.yaml")
    data["physics"]["timestep"] = {"name": "cfl", "cfl": cfl}
    data["run"]["progress"] = False
    sim = simulation(data)
    limits: collections.Counter[str] = collections.Counter()
    while sim.state.time < T - 1e-12:
        sim.advance(t_stop=T)
        limits[sim.dt_limit] += 1
    return sim, limits


def test_the_energy_condition_keeps_a_shock_into_cold_gas_accurate() -> None:
    sim, limits = run_noh(1.2)
    # At cfl 1.2 the acoustic condition alone (energy_coefficient: null) gives an L1 error of
    # 0.137, 7 times the 0.020 of cfl 0.25; with the energy condition it is 0.024
    # (docs/validation.md). 0.03 sits between: a missing or wrong energy condition fails.
    f = sim.state.fields
    fluid = f["kind"] == FLUID
    assert noh_density_error(f["x"][fluid, 0], f["rho"][fluid], T, GAMMA) < 0.03
    assert limits["energy"] > 0.5 * sum(limits.values())  # it is the binding condition here, as reported

