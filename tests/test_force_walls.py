"""Wall layouts and the force-particle walls: Monaghan & Kajtar (2009) boundary particles and
Liu & Liu's (2003) two types of virtual particles."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import small_tank
from helpers import simulation
from test_adami_walls import slide

from sphfw.particles import BOUNDARY, FLUID
from sphfw.scene import geometry
from sphfw.simulation import Simulation

DX = 0.05


def test_boundary_rows_lie_on_the_closed_sides_then_outside() -> None:
    points = geometry.boundary_rows([0.0, 0.0], [1.0, 0.5], 0.25, 2, open_sides=["top"])
    x, y = points[:, 0], points[:, 1]
    on_surface = (np.isclose(x, 0.0) | np.isclose(x, 1.0) | np.isclose(y, 0.0)) & (x >= 0) & (x <= 1) & (y >= 0)
    assert on_surface.sum() == 5 + 2  # floor x = 0, 0.25 ... 1; the sides at y = 0.25 (y = 0.5 is the open top)
    assert len(points) == 7 + 7 + 4  # and the second row: floor x = -0.25 ... 1.25, its sides at y = 0, 0.25
    assert not np.any(y >= 0.5 - 1e-12)
    spacing = np.sort(np.unique(np.round(x[np.isclose(y, 0.0)], 9)))
    assert np.allclose(np.diff(spacing), 0.25)


def test_monaghan_kajtar_lays_one_row_beta_times_finer() -> None:
    sim = simulation(small_tank(dx=DX, boundary={"name": "monaghan_kajtar", "spacing_ratio": 3.0}))
    f = sim.state.fields
    walls = f["x"][f["kind"] == BOUNDARY]
    floor = walls[np.isclose(walls[:, 1], 0.0)]
    assert np.allclose(np.diff(np.sort(floor[:, 0])), DX / 3.0)
    assert walls[:, 1].min() == pytest.approx(0.0) and walls[:, 0].min() == pytest.approx(0.0)


def test_a_box_that_does_not_hold_whole_wall_spacings_is_refused() -> None:
    data = small_tank(dx=DX, boundary="monaghan_kajtar")
    data["scene"]["walls"][0]["inner"]["upper"] = [0.61, 0.9]
    with pytest.raises(Exception, match="whole multiples of the wall spacing"):
        simulation(data)


def monaghan_kajtar_force(sim: Simulation, i: int) -> np.ndarray:
    """sum_k (K / beta) x_ik / r^2 Phi(r / h) over the wall particles, with numpy (equal masses)."""
    f = sim.state.fields
    walls = f["kind"] == BOUNDARY
    xik = f["x"][i] - f["x"][walls]
    r = np.linalg.norm(xik, axis=1)
    q = r / f["h"][i]
    phi = np.where(q < 2.0, 1.77 / 32.0 * (1 + 2.5 * q + 2 * q**2) * np.clip(2 - q, 0, None) ** 5, 0.0)
    strength_over_beta = sim.cfg.plugins["boundary"].runtime_parameters(sim.ctx).strength_over_beta
    return strength_over_beta * ((phi / r**2)[:, None] * xik).sum(axis=0)


def resting_tank(boundary: str) -> dict:
    """The small tank without gravity, at uniform density and rest: only wall forces act."""
    data = small_tank(dx=DX, boundary=boundary, viscosity="none", eos={"name": "tait", "c0": 20.0})
    data["scene"]["gravity"] = None
    data["scene"]["hydrostatic_start"] = False
    return data


def floor_particle(f: dict) -> int:  # type: ignore[type-arg]
    """The fluid particle in the middle of the bottom row."""
    fluid = np.flatnonzero(f["kind"] == FLUID)
    return int(fluid[np.argmin(np.abs(f["x"][fluid, 0] - 0.325) + f["x"][fluid, 1])])


def test_monaghan_kajtar_force_is_eq_3_1_and_pushes_out_of_the_wall() -> None:
    data = resting_tank("monaghan_kajtar")
    sim = simulation(data)
    f = sim.state.fields
    fluid = np.flatnonzero(f["kind"] == FLUID)
    corner = fluid[np.argmin(f["x"][fluid].sum(axis=1))]  # at (dx/2, dx/2): floor and left wall
    middle = floor_particle(f)
    sim.refresh()
    # the wall force alone: the rates minus those of the same fluid without walls (equal interior terms)
    free = dict(data, scene={**data["scene"], "walls": []})
    alone = simulation(free)
    alone.state.fields["rho"][:] = f["rho"][f["kind"] == FLUID]
    alone.refresh()
    wall_force = sim.state.rates["dv"][fluid] - alone.state.rates["dv"]
    for i in (corner, middle):
        expected = monaghan_kajtar_force(sim, i)
        assert expected[1] > 0.0
        assert np.allclose(wall_force[i], expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())
    assert wall_force[corner][0] > 0.0  # the corner particle is pushed off the side wall too
    # g D default: K / beta with D the fluid height; without gravity c0^2 / 200
    assert sim.cfg.plugins["boundary"].runtime_parameters(sim.ctx).strength_over_beta == pytest.approx(20.0**2 / 200.0 / 3.0)


def test_monaghan_kajtar_walls_let_fluid_slide_freely() -> None:
    # boundary issue, acceptance 4: the force acts along the line joining the particles and the
    # wall takes no part in the viscosity, so a layer sliding over the floor keeps its momentum up
    # to the ripple of the summed force along the wall, which the finer spacing smooths (Monaghan &
    # Kajtar's point). Measured after 300 steps: 0.99997 at beta = 3; 0.919 at beta = 1, and 0.799
    # for monaghan_repulsive's walls on the fluid lattice, whose ripple brakes the layer.
    assert abs(slide({"name": "monaghan_kajtar"}) - 1.0) < 1e-3
    assert slide({"name": "monaghan_kajtar", "spacing_ratio": 1.0}) < 0.99


def test_liu_virtual_has_no_force_in_the_rest_state_and_repels_a_particle_past_r0() -> None:
    sim = simulation(resting_tank("liu_virtual"))
    f = sim.state.fields
    i = floor_particle(f)
    dynamic = simulation(resting_tank("dynamic_particles"))
    # at rest (type I row dx below the fluid's bottom row, r0 = dx) the rates are the dynamic walls'
    assert np.allclose(sim.state.rates["dv"], dynamic.state.rates["dv"], rtol=0, atol=1e-9)
    f["x"][i, 1] = 0.0  # half a spacing towards the type I row at y = -dx/2
    sim.evaluate.neighbours = None
    sim.refresh()
    dynamic.state.fields["x"][:] = f["x"]
    dynamic.evaluate.neighbours = None
    dynamic.refresh()
    push = sim.state.rates["dv"][i][1] - dynamic.state.rates["dv"][i][1]
    strength = 20.0**2 / 40.0
    assert push == pytest.approx(strength * (2.0**12 - 2.0**4) / (0.5 * DX), rel=1e-9)  # PB at r = r0/2, from below
