"""Wall treatments keep fluid out; the repulsive force of eq 19 pushes, never pulls."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import small_tank
from helpers import run_steps, simulation
from sphfw_std.boundary import monaghan_repulsive

from sphfw.particles import FLUID
from sphfw.registry import get_registry


@pytest.mark.parametrize("r_over_r0", [0.3, 0.5, 0.8, 0.99])
def test_repulsive_force_pushes_fluid_away_from_the_wall(r_over_r0: float) -> None:
    r0 = 0.01
    r = r_over_r0 * r0
    xij = (0.0, r)  # fluid particle i above wall particle j
    a, b, c = monaghan_repulsive.acceleration.py_func(0, 1, r, 0.0, xij, (0.0, 0.0), (0.0, 0.0), monaghan_repulsive.RepulsiveRuntime(5.0, r0, 12.0, 4.0))
    assert a == 0.0 and c == 0.0
    assert b * xij[1] > 0.0  # along x_i - x_j: away from the wall


@pytest.mark.parametrize("r_over_r0", [1.0, 1.5, 3.0])
def test_repulsive_force_vanishes_beyond_r0(r_over_r0: float) -> None:
    r0 = 0.01
    out = monaghan_repulsive.acceleration.py_func(0, 1, r_over_r0 * r0, 0.0, (r_over_r0 * r0, 0.0), (0.0, 0.0), (0.0, 0.0), monaghan_repulsive.RepulsiveRuntime(5.0, r0, 12.0, 4.0))
    assert out == (0.0, 0.0, 0.0)


def test_literal_review_exponents_are_rejected() -> None:
    # The review prints n2 = 14 > n1 = 12, which makes the force attractive inside r0.
    from sphfw.config import resolve
    from sphfw.errors import ConfigError

    data = small_tank(boundary={"name": "monaghan_repulsive", "n1": 12, "n2": 14})
    with pytest.raises(ConfigError, match="n1 .* must exceed n2"):
        resolve(data)


@pytest.mark.parametrize("boundary", ["dynamic_particles", "monaghan_repulsive"])
def test_a_falling_particle_layer_does_not_cross_the_floor(boundary: str) -> None:
    data = small_tank(dx=0.05, depth=0.3, width=0.5, boundary=boundary)
    data["scene"]["hydrostatic_start"] = False
    sim = simulation(data)
    f = sim.state.fields
    fluid = f["kind"] == FLUID
    f["v"][fluid, 1] = -2.0  # thrown at the floor
    sim.refresh()
    run_steps(sim, 400)
    fluid = f["kind"] == FLUID  # particles are re-sorted in memory as they move
    assert f["x"][fluid, 1].min() > 0.0, "fluid crossed the wall surface z = 0"


def test_leakage_counts_particles_through_closed_sides_only() -> None:
    from sphfw.scene.geometry import behind_wall

    points = np.array([
        [0.5, 0.5],    # inside the tank
        [-0.01, 0.5],  # in the left wall
        [0.5, -0.2],   # below the floor, beyond the wall layers
        [-0.01, -0.01],  # in the bottom-left corner block
        [0.5, 1.2],    # above the open top: a splash, not a leak
        [1.1, 1.2],    # went over the top and down the outside of the right wall
    ])
    leaked = behind_wall(points, [0.0, 0.0], [1.0, 1.0], ["top"])
    assert leaked.tolist() == [False, True, True, True, False, False]


def test_leaked_particles_are_in_the_diagnostics() -> None:
    data = small_tank(dx=0.1, boundary="dynamic_particles")
    sim = simulation(data)
    assert sim.diagnostics(0.0)["leaked_particles"] == 0
    f = sim.state.fields
    first_fluid = np.flatnonzero(f["kind"] == FLUID)[:2]
    f["x"][first_fluid, 1] = -0.05  # put two fluid particles into the floor
    assert sim.diagnostics(0.0)["leaked_particles"] == 2


THROWN_C0 = 20.0


def _thrown_particle_lowest_height(boundary: str | dict, speed_fraction: float, c0: float = THROWN_C0) -> float:
    """The lowest height a single fluid particle reaches when thrown at the floor of a tank at
    the given fraction of the sound speed (it starts 2.5 dx above the floor surface z = 0)."""
    data = {
        "scene": {"dimension": 2, "dx": 0.05, "gravity": [0.0, -9.81], "hydrostatic_start": False,
                  "fluid": [{"box": {"lower": [0.25, 0.1], "upper": [0.3, 0.15]}}],
                  "walls": [{"inner": {"lower": [0.0, 0.0], "upper": [0.6, 0.6]}, "layers": 4}]},
        "physics": {"kernel": {"name": "wendland_c2", "h_factor": 1.5}, "density": "continuity",
                    "eos": {"name": "tait", "c0": c0}, "viscosity": {"name": "monaghan_artificial", "alpha": 0.1},
                    "boundary": boundary},
        # thrown at up to the sound speed on purpose: the Mach check would stop it, and at c0 the
        # impact compresses the particle past 1.5 rho0 (1.53 measured, Adami and mirror walls),
        # which the density check would stop; the test asks only whether it crosses the wall
        "run": {"t_end": 1.0, "progress": False, "health": {"mach": {"action": "off"}, "density": {"action": "off"}}},
        "output": {"every": 1.0},
    }
    sim = simulation(data)
    f = sim.state.fields
    f["v"][f["kind"] == FLUID] = [0.0, -speed_fraction * c0]
    sim.refresh()
    lowest = np.inf
    for _ in range(600):
        sim.advance()
        fluid = f["kind"] == FLUID
        lowest = min(lowest, float(f["x"][fluid, 1].min()))
        if f["v"][fluid, 1].min() > 0.0 and f["x"][fluid, 1].min() > 0.1:
            break  # it bounced and is back where it started
    return lowest


BOUNDARIES = get_registry().names("boundary")


@pytest.mark.parametrize("speed_fraction", [0.1, 0.3, 1.0])
@pytest.mark.parametrize("boundary", BOUNDARIES)
def test_a_particle_thrown_at_a_wall_up_to_the_sound_speed_does_not_cross_it(boundary: str, speed_fraction: float,
                                                                            request) -> None:  # type: ignore[no-untyped-def]
    # Boundary issue, acceptance 4. Measured lowest heights (dx = 0.05 m) at 0.1 / 0.3 / 1 c0:
    # dynamic_particles 1.00 / 0.56 / -0.15 dx, monaghan_repulsive 0.35 / 0.27 / 0.25 dx,
    # adami_generalised_wall 1.21 / 0.85 / 0.33 dx, liu_virtual 1.00 / 0.56 / 0.17 dx,
    # monaghan_kajtar (K = U^2) 0.81 / 0.93 / 0.96 dx, mirror_ghost 1.21 / 0.85 / 0.33 dx,
    # modified_dynamic 1.07 / 0.66 / -0.04 dx.
    if boundary in ("dynamic_particles", "modified_dynamic") and speed_fraction == 1.0:
        request.applymarker(pytest.mark.xfail(strict=True, reason="known: at c0 the particle's centre goes "
                                              "0.15 dx (mDBC: 0.04 dx) into the wall before the wall's "
                                              "pressure stops it"))
    section: str | dict = boundary
    if boundary == "monaghan_kajtar":
        # K is the largest squared speed the wall stops (its default g D, a dam break's): with the
        # default, D = one particle here, the particle goes through at every speed tried
        section = {"name": boundary, "strength": (speed_fraction * THROWN_C0) ** 2}
    assert _thrown_particle_lowest_height(section, speed_fraction) > 0.0


SUCTION_FREE = sorted(name for name in get_registry().names("boundary")
                      if "no_suction" in get_registry().get("boundary", name).cls.Parameters.model_fields
                      and name not in ("dynamic_particles", "modified_dynamic"))
"""Walls whose pressure comes from the fluid and that floor it at the fluid's tension (the
dynamic walls floor their density at rho0: dynamic particles are tested with a fluid leaving the
wall, below, mDBC in test_modified_dynamic.py)."""


@pytest.mark.parametrize("no_suction", [False, True])
@pytest.mark.parametrize("boundary", SUCTION_FREE)
def test_no_suction_walls_do_not_continue_a_tension(boundary: str, no_suction: bool) -> None:
    # Fluid at rest at p = -500 Pa without gravity: a wall whose state comes from the fluid
    # continues the tension (within the linear EOS's round-off), unless no_suction floors it at the
    # largest tension among its fluid neighbours, +500 Pa, where no wall-fluid pair attracts.
    data = small_tank(dx=0.05, kernel={"name": "wendland_c2", "h_factor": 1.5}, density="continuity",
                      eos={"name": "linear", "c0": 20.0}, boundary={"name": boundary, "no_suction": no_suction})
    data["scene"]["walls"][0]["layers"] = 4
    data["scene"]["gravity"] = None
    data["scene"]["hydrostatic_start"] = False
    data["scene"]["fluid"][0]["pressure"] = -500.0
    f = simulation(data).state.fields
    fluid, walls = f["kind"] == FLUID, f["kind"] != FLUID
    np.testing.assert_allclose(f["p"][fluid], -500.0, rtol=1e-9)
    seeing = walls & (np.abs(f["p"]) > 1.0)  # wall particles beyond every fluid particle's reach keep p = 0
    assert seeing.sum() > 20
    np.testing.assert_allclose(f["p"][seeing], 500.0 if no_suction else -500.0, rtol=1e-6)
    if no_suction:
        assert np.all(f["p"][walls] >= 0.0)


@pytest.mark.parametrize("no_suction", [False, True])
def test_dynamic_particles_without_suction_let_a_leaving_fluid_go(no_suction: bool) -> None:
    # A block lifting off the floor at 0.5 m/s without gravity: the continuity equation expands the
    # floor's particles as the fluid leaves them. Unfloored, their density falls below rho0 and
    # their tension pulls on the block's lowest row; floored at rho0 (DualSPHysics' rule for its
    # boundary particles), no wall particle ever has a negative pressure. Measured at t = 0.05 s: the
    # lowest row keeps 0.56 of its speed with the floor (the rest is its own tension: it expands as
    # it leaves the wall's particles) and 0.016 without (the wall, at 960 kg/m^3, holds it).
    speed = 0.5
    data = small_tank(dx=0.05, kernel={"name": "wendland_c2", "h_factor": 1.5}, density="continuity",
                      eos={"name": "tait", "gamma": 7.0, "c0": 20.0},
                      boundary={"name": "dynamic_particles", "no_suction": no_suction})
    data["scene"]["gravity"] = None
    data["scene"]["hydrostatic_start"] = False
    sim = simulation(data)
    f = sim.state.fields
    f["v"][f["kind"] == FLUID] = [0.0, speed]
    sim.refresh()
    lowest_row_ids = f["id"][(f["kind"] == FLUID) & (f["x"][:, 1] < 0.05)]
    lowest_wall_density = np.inf
    while sim.state.time < 0.05:
        sim.advance()
        walls = f["kind"] != FLUID  # particles are re-sorted now and then: masks go stale
        lowest_wall_density = min(lowest_wall_density, float(f["rho"][walls].min()))
        if no_suction:
            assert f["p"][walls].min() >= 0.0
    retained = float(f["v"][np.isin(f["id"], lowest_row_ids), 1].mean()) / speed
    if no_suction:
        assert lowest_wall_density >= 1000.0
        assert retained > 0.4
    else:
        assert lowest_wall_density < 990.0  # the scene does pull on the wall: the floor is tested
        assert retained < 0.1


def test_the_wall_density_floor_runs_before_the_equation_of_state_in_one_loop() -> None:
    # The EOS then serves the walls' floored density too. Run after it, the floor needed a second
    # EOS run for the walls behind a branch, which made the dam break's particle pass twice as slow
    # (docs/performance.md).
    sim = simulation(small_tank(dx=0.1))
    particle_passes = [p for p in sim.evaluate.scheme.source.passes if p.kind == "particle"]
    aliases = [bt.alias for p in particle_passes for bt in p.terms]
    assert len(particle_passes) == 1
    assert aliases.index("boundary_0_floored_wall_value") < aliases.index("eos_0_pressure_and_sound_speed")
    assert not any(alias.startswith("eos_wall_") for alias in aliases)
