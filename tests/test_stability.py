"""Numerical stability at the extremes (issue 9; ``pytest -m stability`` runs these alone).

Every case ends one of two ways, and the test says which: the run reaches its end with every
value finite and within the bounds stated at the case, or a health check stops it cleanly (an
InstabilityError naming the check, the snapshots before it readable, the state at failure
dumped). An uncaught exception or a NaN in the output fails the test. docs/stability.md
describes each case with its measured numbers.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
from conftest import CONFIGS, REPO
from helpers import (
    assert_finite_output,
    assert_kept,
    block_in_tension,
    shake,
    simulation,
    sound_wave,
)

import sphfw
from sphfw.errors import InstabilityError
from sphfw.particles import FLUID
from sphfw.simulation import Simulation

pytestmark = pytest.mark.stability

TANK = CONFIGS / "hydrostatic_tank_2d.yaml"
TAYLOR_GREEN = CONFIGS / "taylor_green_2d.yaml"
GRAVITY_WAVE_SPEED = math.sqrt(9.81 * 1.0)
"""sqrt(g H) of the 1 m deep tank: the speed scale its spurious currents are measured against."""


def outcome(config: Path, overrides: list[str], outdir: Path) -> InstabilityError | None:
    """Run ``config`` with ``overrides`` to its end: None, the output checked finite, or the
    InstabilityError that stopped it, what it kept checked."""
    cfg = sphfw.load_config(config, [*overrides, "run.progress=false"])
    try:
        sphfw.run(cfg, outdir, progress=False)
    except InstabilityError as exc:
        assert exc.exit_code == 3
        assert_kept(outdir)
        return exc
    assert_finite_output(outdir)
    return None


def advance_to(sim: Simulation, t_end: float) -> InstabilityError | None:
    """Step an in-process simulation to ``t_end``: None, its state checked finite, or the
    InstabilityError that stopped it."""
    try:
        while sim.state.time < t_end * (1 - 1e-12):
            sim.advance(t_end)
    except InstabilityError as exc:
        return exc
    for name in sim.state.evolved:
        assert np.isfinite(sim.state.fields[name]).all(), name
    return None


# ---- Courant numbers up to and past each integrator's limit -------------------------------------

STABILITY_MAP = REPO / "docs" / "stability.md"
SHIPPED = "monaghan_artificial alpha=0.1"
VISCOSITY = {SHIPPED: [], "none": ["physics.viscosity=none"]}
"""The map's viscosity labels checked here, with their overrides of the shipped tank."""
CFL_LIMITS = {
    # (integrator, viscosity): (largest stable, first unstable) Courant number of the tank at
    # dx = 0.05 m to t = 1 s, from the map in docs/stability.md (configs/studies/stability_cfl.yaml);
    # every integrator with the shipped viscosity, and without any viscosity the default
    # integrator and forward Euler, which amplifies an undamped oscillation at every step size
    # (|1 + i omega dt| > 1) and so has no stable Courant number at all.
    # Four limits sit on a knife-edge that the processor moves: on this project's second machine
    # (an AMD EPYC, where numba's code rounds differently) euler failed at 0.15, leapfrog ran at
    # 0.7, predictor_corrector at 1.0 and symplectic at 1.2, each limit one step of the map away
    # (measured: euler stable at 0.1, unstable at 0.2; leapfrog unstable at 0.8; predictor-
    # corrector at 1.2; symplectic at 1.4). Those four check the bracket both machines agree on.
    ("euler", SHIPPED): (0.1, 0.2),
    ("leapfrog", SHIPPED): (0.6, 0.8),
    ("predictor_corrector", SHIPPED): (0.9, 1.2),
    ("rk4", SHIPPED): (3.0, 4.0),
    ("symplectic", SHIPPED): (1.0, 1.4),
    ("tvd_rk3", SHIPPED): (2.0, 2.5),
    ("velocity_verlet", SHIPPED): (1.0, 1.2),
    ("verlet", SHIPPED): (0.7, 0.8),
    ("symplectic", "none"): (0.6, 0.7),
    ("euler", "none"): (None, 0.05),
}
MACHINE_DEPENDENT = {("euler", SHIPPED), ("leapfrog", SHIPPED), ("predictor_corrector", SHIPPED), ("symplectic", SHIPPED)}
"""The limits checked a step either side of the map's (the comment in CFL_LIMITS says why)."""


def tank_at(integrator: str, viscosity: str, cfl: float) -> list[str]:
    return ["scene.dx=0.05", "run.t_end=1.0", "output.every=0.5", f"physics.integrator={integrator}",
            *VISCOSITY[viscosity], f"physics.timestep.cfl={cfl}"]


@pytest.mark.parametrize(("integrator", "viscosity"), sorted(CFL_LIMITS))
def test_each_integrator_runs_at_its_mapped_courant_number_and_stops_cleanly_past_it(
        tmp_path: Path, integrator: str, viscosity: str) -> None:
    stable, unstable = CFL_LIMITS[integrator, viscosity]
    if stable is not None:
        assert outcome(TANK, tank_at(integrator, viscosity, stable), tmp_path / "stable") is None
    stopped = outcome(TANK, tank_at(integrator, viscosity, unstable), tmp_path / "unstable")
    assert stopped is not None, f"{integrator} ran at CFL {unstable}, past its mapped limit"


def test_the_documented_map_is_the_one_checked_here() -> None:
    """The rows of the generated table in docs/stability.md."""
    rows = re.findall(r"^\| (\w+) \| ([\w .=]+?) \| (\S+) \| (\S+)", STABILITY_MAP.read_text(), re.MULTILINE)
    documented = {(name, viscosity): (None if stable == "none" else float(stable), None if first == "none" else float(first))
                  for name, viscosity, stable, first in rows}
    for key, (stable, unstable) in CFL_LIMITS.items():
        assert key in documented, key
        mapped_stable, mapped_unstable = documented[key]
        if key in MACHINE_DEPENDENT:  # the checked bracket holds the map's (see CFL_LIMITS)
            assert stable <= mapped_stable < mapped_unstable <= unstable, key
        else:
            assert (stable, unstable) == (mapped_stable, mapped_unstable), key


# ---- vanishing viscosity and low sound speed -----------------------------------------------------

def test_taylor_green_at_reynolds_ten_thousand(tmp_path: Path) -> None:
    """nu = 1e-4 (Re = U L / nu = 10^4) at 20 x 20 particles to t = 1 s: the exact vortex keeps
    exp(-16 pi^2 t / Re) = 0.984 of its kinetic energy. Measured 0.907 (the remaining decay is
    the scheme's own dissipation at this resolution) and never above the start. The lower bound
    0.8 tells a run at Re 10^4 from one whose scheme is as dissipative as Monaghan's artificial
    viscosity with alpha = 0.1 (nu ~ alpha c h / 8 = 0.006, Re ~ 160: 0.37 at t = 1 s)."""
    done = outcome(TAYLOR_GREEN, ["scene.dx=0.05", "run.t_end=1.0", "output.every=0.25",
                                  "physics.viscosity={name: morris_laminar, nu: 0.0001}"], tmp_path)
    assert done is None, done
    energy = sphfw.open_run(tmp_path).diagnostics["kinetic_energy"].values
    assert energy.max() <= energy[0] * (1 + 1e-9)
    assert 0.8 < energy[-1] / energy[0] < math.exp(-16 * math.pi**2 / 1e4), energy[-1] / energy[0]


MACH_HALF = ["scene.dx=0.05", "run.t_end=1.0", "output.every=0.25",
             "physics.eos={name: tait, c0: 2.0, background_pressure: 1000.0}"]
"""Taylor-Green vortices (U = 1 m/s) with c0 = 2 m/s: Mach 0.5 at the fastest particles."""


def test_mach_half_is_stopped_by_the_mach_check(tmp_path: Path) -> None:
    """Density errors grow as Ma^2: at Ma = 0.5 the weakly compressible model no longer holds,
    and the default check stops the run the first time a particle passes 0.5 (measured: step
    33, Mach 0.501)."""
    stopped = outcome(TAYLOR_GREEN, MACH_HALF, tmp_path)
    assert stopped is not None and "check 'mach' failed" in str(stopped), stopped


def test_mach_half_runs_stably_when_the_check_only_warns(tmp_path: Path) -> None:
    """With the check warning only, the run is stable, only inaccurate: the density stays within
    the check's band and the kinetic energy only decays (measured: 0.22 of the start at t = 1 s,
    where at c0 = 10 m/s 0.91 remains: compressibility takes the rest)."""
    assert outcome(TAYLOR_GREEN, [*MACH_HALF, "run.health.mach.action=warn"], tmp_path) is None
    diagnostics = sphfw.open_run(tmp_path).diagnostics
    energy = diagnostics["kinetic_energy"].values
    assert energy.max() <= energy[0] * (1 + 1e-9) and energy[-1] > 0
    assert 0.1 * 1000.0 < diagnostics["min_density"].min() and diagnostics["max_density"].max() < 1.5 * 1000.0


# ---- the tensile instability ---------------------------------------------------------------------

@pytest.mark.parametrize("correction", ["none", "monaghan_artificial_pressure"])
def test_tensile_instability_is_caught_and_the_monaghan_correction_prevents_it(correction: str) -> None:
    """The block under uniform tension of test_tensile_correction, its lattice shaken by 2 % of
    dx, to t = 1 s (about 600 steps) with the clumping check failing below 0.1 dx: without a
    correction the particles pair up (closest pair 0.03 dx within 300 steps) and the check stops
    the run; with Monaghan's (2000) artificial pressure it runs to the end."""
    data = block_in_tension(correction)
    data["run"]["health"] = {"clumping": {"action": "fail", "fraction": 0.1}}
    sim = simulation(data)
    shake(sim, 0.02, seed=2)
    stopped = advance_to(sim, 1.0)
    if correction == "none":
        assert stopped is not None and "check 'clumping' failed" in str(stopped), stopped
    else:
        assert stopped is None, stopped
        assert sim.state.rates["rmin"].min() > 0.1 * sim.ctx.dx


# ---- strong disorder, very coarse and very fine resolution ---------------------------------------

@pytest.mark.parametrize("density", ["continuity", "summation"])
def test_a_tank_started_with_particles_twenty_percent_of_dx_off_their_lattice(density: str) -> None:
    """The tank (dx = 0.05 m, hydrostatic start) with each fluid particle moved by up to
    +-0.2 dx along each axis, to t = 1 s. Continuity density starts at rho0 whatever the
    disorder, so only the pressure field's gradient errors drive the particles: they settle
    (measured: max |v| 0.041 m/s = 0.013 sqrt(g H) at t = 1 s; closest pair 0.57 dx); the bound
    0.05 sqrt(g H) leaves room for another random start. Summation density reads the holes and
    crowds of the disordered lattice as density errors of up to 44 % at the surface, whose
    pressure kicks pass Mach 0.5 at step 4: the Mach check stops that run."""
    sim = Simulation.from_config(sphfw.load_config(TANK, ["scene.dx=0.05", f"physics.density={density}"]))
    shake(sim, 0.2, seed=1)
    stopped = advance_to(sim, 1.0)
    if density == "summation":
        assert stopped is not None and "check 'mach' failed" in str(stopped), stopped
        return
    assert stopped is None, stopped
    f = sim.state.fields
    fluid = f["kind"] == FLUID
    assert np.sqrt((f["v"][fluid] ** 2).sum(axis=1)).max() < 0.05 * GRAVITY_WAVE_SPEED


@pytest.mark.parametrize(("dx", "t_end"), [(0.2, 2.0), (0.0125, 0.1)], ids=["5x5", "80x80"])
def test_a_tank_at_very_coarse_and_very_fine_resolution_stays_at_rest(tmp_path: Path, dx: float, t_end: float) -> None:
    """The shipped tank at 5 x 5 particles to t = 2 s (1200 steps) and at 80 x 80 to t = 0.1 s
    (960 steps). At rest from a hydrostatic start the only motion is spurious (measured: max |v|
    at most 0.0049 and 0.0011 m/s); the bound, 1 % of sqrt(g H), is 6 times the larger."""
    assert outcome(TANK, [f"scene.dx={dx}", f"run.t_end={t_end}", f"output.every={t_end / 4}"], tmp_path) is None
    diagnostics = sphfw.open_run(tmp_path).diagnostics
    assert diagnostics["max_speed"].max() < 0.01 * GRAVITY_WAVE_SPEED
    assert diagnostics["leaked_particles"].max() == 0


# ---- a long run --------------------------------------------------------------------------------

STEPS = 100_000


@pytest.mark.slow
def test_a_hundred_thousand_steps_conserve_mass_momentum_and_energy(tmp_path: Path) -> None:
    """10^5 symplectic steps of helpers.sound_wave at velocity amplitude 10^-4 c. At this
    amplitude the wave would steepen into a shock only after 1/(((gamma + 1)/2) k u0) = 1100 s,
    five times the run's 211 s, so the semi-discrete equations conserve its energy exactly and
    any drift is the time integration's and the round-off's. Mass is a sum of constant masses: exact.
    Momentum: the pair forces cancel to round-off (measured 4e-15; the wave's sum m |v| is
    7.5e-5). Total energy: measured to drift by 1.3e-12 of itself, linearly: round-off, as
    e_i ~ 2.5 gains dt de_i/dt ~ 1e-9 a step and each step rounds at ~1e-16 of E, ~1e-11 over
    10^5 steps, the bound. The total is dominated by the gas's internal energy, so the wave's
    own acoustic energy sum m (|v|^2 + c^2 (rho/rho0 - 1)^2) / 2 is checked too, at every
    snapshot: measured within 2e-4 of its start; the bound, 1 %, fails a wave that grows (an
    instability) or is damped by the time integration."""
    sphfw.run(sphfw.config.resolve(sound_wave("symplectic", STEPS, amplitude=1e-4, outputs=20)), tmp_path,
              progress=False)
    assert_finite_output(tmp_path)
    run = sphfw.open_run(tmp_path)
    diagnostics = run.diagnostics
    assert int(diagnostics["step"].values[-1]) == STEPS
    assert np.all(diagnostics["mass"].values == diagnostics["mass"].values[0])
    assert np.abs(diagnostics["momentum"].values).max() < 1e-12
    energy = diagnostics["total_energy"].values
    assert np.abs(energy / energy[0] - 1).max() < 1e-11
    acoustic = np.array([acoustic_energy(run.snapshot(k)) for k in range(len(run.times))])
    assert np.all(np.abs(acoustic / acoustic[0] - 1) < 0.01), acoustic / acoustic[0]


def acoustic_energy(snap) -> float:  # type: ignore[no-untyped-def]
    """sum m (|v|^2 + c^2 (rho / rho0 - 1)^2) / 2 of the sound wave (rho0 = 1, c^2 = gamma p0 / rho0
    = 1.4): its kinetic and compression energy, conserved by linear acoustics."""
    v, rho, m = snap["v"].values, snap["rho"].values, snap["m"].values
    return float((m * 0.5 * ((v**2).sum(axis=1) + 1.4 * (rho - 1.0) ** 2)).sum())
