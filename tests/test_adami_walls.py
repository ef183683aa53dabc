"""Adami, Hu & Adams (2012) walls: the wall state each evaluation extrapolates from the fluid
(pressure of eq 27, density from the EOS, velocity of eqs 22-23), and the hydrostatic tank."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import CONFIGS, small_tank
from helpers import simulation

import sphfw
from sphfw.errors import ConfigError
from sphfw.particles import BOUNDARY, FLUID

G, DEPTH, WIDTH = 9.81, 0.6, 0.6


def _tank(eos: str, slip: str = "no_slip") -> dict:  # type: ignore[type-arg]
    data = small_tank(dx=0.05, depth=DEPTH, width=WIDTH, kernel={"name": "wendland_c2", "h_factor": 1.5},
                      density="continuity", eos=eos, boundary={"name": "adami_generalised_wall", "slip": slip})
    data["scene"]["walls"][0]["layers"] = 4  # thicker than the support 2 h = 3 dx
    return data


def _walls_seeing_fluid(sim) -> np.ndarray:  # type: ignore[no-untyped-def]
    f = sim.state.fields
    return (f["kind"] == BOUNDARY) & (f["wall_weight"] > 0.0)


@pytest.mark.parametrize("eos", ["tait", "linear"])
def test_wall_pressure_continues_the_hydrostatic_pressure_into_the_wall(eos: str) -> None:
    # A fluid at rest in hydrostatic balance has p_f = rho0 g (H - y_f); eq 27 adds
    # rho_f g (y_f - y_w), so p_w = rho0 g (H - y_w) up to the weighted mean of
    # (rho_f - rho0) g (y_f - y_w), bounded by max |rho_f - rho0| g times the kernel support.
    sim = simulation(_tank(eos))
    f = sim.state.fields
    walls = _walls_seeing_fluid(sim)
    fluid = f["kind"] == FLUID
    expected = 1000.0 * G * (DEPTH - f["x"][walls, 1])
    support = sim.cfg.plugins["kernel"].support * f["h"][0]
    bound = np.abs(f["rho"][fluid] - 1000.0).max() * G * support
    assert walls.sum() > 30 and bound < 0.002 * 1000.0 * G * DEPTH
    # (a wall particle whose only fluid neighbour lies a support away attains it: 1e-9 for round-off)
    assert np.abs(f["p"][walls] - expected).max() <= bound * (1 + 1e-9)


@pytest.mark.parametrize("eos", ["tait", "linear"])
def test_wall_density_is_the_eos_inverse_of_the_wall_pressure(eos: str) -> None:
    sim = simulation(_tank(eos))
    f = sim.state.fields
    walls = _walls_seeing_fluid(sim)
    inverse = sim.cfg.plugins["eos"].density_for_pressure(f["p"][walls], sim.ctx)
    np.testing.assert_allclose(f["rho"][walls], inverse, rtol=1e-12)


def _sliding_tank(slip: str, lid_speed: float = 0.0):  # type: ignore[no-untyped-def]
    """The tank's fluid moving at u0 along the floor, evaluated once (the walls' state is set)."""
    data = _tank("linear", slip)
    data["scene"]["gravity"] = [0.0, 0.0]
    data["scene"]["hydrostatic_start"] = False
    data["physics"]["eos"] = {"name": "linear", "c0": 10.0}
    data["scene"]["walls"][0]["velocity"] = [lid_speed, 0.0]
    sim = simulation(data)
    f = sim.state.fields
    f["v"][f["kind"] == FLUID] = [0.3, 0.0]
    sim.refresh()
    floor = _walls_seeing_fluid(sim) & (f["x"][:, 1] < 0.0) & (f["x"][:, 0] > 0.2) & (f["x"][:, 0] < WIDTH - 0.2)
    assert floor.sum() >= 8
    return f["v"][floor]


def test_no_slip_wall_velocity_is_twice_the_wall_speed_minus_the_fluid_speed() -> None:
    # eq 22: v_w = 2 v_a - v~, with v~ = 0.3 (uniform fluid) exactly, whatever the weights
    assert np.abs(_sliding_tank("no_slip") - [-0.3, 0.0]).max() < 1e-12
    assert np.abs(_sliding_tank("no_slip", lid_speed=0.5) - [0.7, 0.0]).max() < 1e-12


def test_free_slip_wall_keeps_the_tangential_fluid_velocity() -> None:
    # the normal of a floor particle away from the corners is vertical (by symmetry of the
    # lattice), so the tangential 0.3 passes unchanged and the normal component stays 0
    assert np.abs(_sliding_tank("free_slip") - [0.3, 0.0]).max() < 1e-9


def test_an_eos_without_inverse_is_refused_with_the_key_path() -> None:
    from sphfw.config import resolve

    data = _tank("ideal_gas")
    data["physics"]["energy"] = "thermal"
    with pytest.raises(ConfigError, match="physics.boundary: adami_generalised_wall .* physics.eos: ideal_gas does not give it"):
        resolve(data)


def test_hydrostatic_tank_pressure_within_two_percent(tmp_path) -> None:  # type: ignore[no-untyped-def]
    # Boundary issue, acceptance 1: to t = 5 sqrt(H / g) = 1.6 s, the pressure at mid-depth and
    # near the bottom within 2 % of rho g (H - z) for this treatment, and no particle leaked.
    # Coarse (dx = 0.05, 20 across): measured +1.4 % (bottom) and +1.0 % (mid-depth); at dx = 0.025
    # +1.2 % and +0.7 %, with 3 wall layers (/tmp probe of the same bands).
    H, rho0, dx = 1.0, 1000.0, 0.05
    t_end = 5.0 * np.sqrt(H / G)
    cfg = sphfw.load_config(CONFIGS / "hydrostatic_tank_2d.yaml", [
        f"scene.dx={dx}", f"run.t_end={t_end}", f"output.every={t_end / 10}",
        "physics.boundary.name=adami_generalised_wall", "scene.walls.0.layers=4"])
    run = sphfw.open_run(sphfw.run(cfg, tmp_path / "run", progress=False).outdir)
    assert int(run.diagnostics["leaked_particles"].max()) == 0
    for index in range(-3, 0):  # the last 0.3 s: averages the residual sloshing
        snap = run.snapshot(index)
        fluid = snap["kind"].values == FLUID
        x, p = snap["x"].values[fluid], snap["p"].values[fluid]
        assert x[:, 0].min() > 0.0 and x[:, 0].max() < 1.0 and x[:, 1].min() > 0.0, "fluid inside or beyond a wall"
        for level in (dx, 0.5 * H):  # the bottom layer and mid-depth, bands one dx either side
            band = np.abs(x[:, 1] - level) < dx
            analytic = rho0 * G * (H - x[band, 1])
            assert abs(p[band].mean() / analytic.mean() - 1.0) < 0.02, (level, p[band].mean() / analytic.mean())


def slide(boundary: dict) -> float:
    """A water layer sliding at 0.5 m/s over a floor, periodic along x, with the laminar
    viscosity: the fraction of its x momentum left after 300 steps."""
    data = {
        "scene": {
            "dimension": 2, "dx": 0.02, "gravity": [0.0, -9.81],
            "fluid": [{"box": {"lower": [0.0, 0.0], "upper": [0.4, 0.2]}, "velocity": [0.5, 0.0]}],
            "walls": [{"inner": {"lower": [0.0, 0.0], "upper": [0.4, 0.4]}, "layers": 4, "open": ["left", "right", "top"]}],
            "domain": {"lower": [0.0, -0.1], "upper": [0.4, 0.6], "periodic": [True, False]},
        },
        "physics": {"kernel": {"name": "wendland_c2", "h_factor": 1.5}, "density": "continuity",
                    "eos": {"name": "tait", "c0": 15.0}, "viscosity": {"name": "morris_laminar", "nu": 1.0e-3},
                    "boundary": boundary},
        "run": {"t_end": 1.0, "progress": False},
        "output": {"every": 1.0},
    }
    sim = simulation(data)
    f = sim.state.fields

    def momentum() -> float:
        fluid = f["kind"] == FLUID
        return float((f["m"][fluid] * f["v"][fluid, 0]).sum())

    start = momentum()
    for _ in range(300):
        sim.advance()
    return momentum() / start


def test_free_slip_floor_keeps_the_tangential_momentum_and_no_slip_does_not() -> None:
    # boundary issue, acceptance 4: a frictionless slide. The wall velocity of the free-slip
    # floor equals the fluid's tangential velocity, so the wall adds no shear; the no-slip floor
    # (v_w = -v~) brakes the layer through the same viscosity. Measured: free slip 1.00016 of the
    # momentum (the wall pressure forces' residual), no slip 0.953; 1e-3 is six times the residual.
    free = slide({"name": "adami_generalised_wall", "slip": "free_slip"})
    no_slip = slide({"name": "adami_generalised_wall", "slip": "no_slip"})
    assert abs(free - 1.0) < 1e-3, free
    assert no_slip < 0.99, no_slip
