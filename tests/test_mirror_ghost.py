"""Mirror ghost walls (Libersky et al. 1993, values of Randles & Libersky 1996): the mirror points,
the mirrored state of each ghost, the hydrostatic tank and the frictionless slide."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import small_tank
from helpers import hydrostatic_tank_run, simulation
from test_adami_walls import slide

from sphfw.particles import BOUNDARY, FLUID
from sphfw.scene import geometry

DX = 0.05
WIDTH = 0.6
RHO_FLUID = 1010.0


def test_mirror_points_reflect_across_the_closed_sides_and_through_corners() -> None:
    points = np.array([[0.5, -0.1], [-0.2, 0.4], [-0.1, -0.3], [1.2, 0.5], [-0.1, 1.3], [0.5, 0.5]])
    images = geometry.mirror_points(points, [0.0, 0.0], [1.0, 1.0], open_sides=["top"])
    expected = [[0.5, 0.1], [0.2, 0.4], [0.1, 0.3], [0.8, 0.5], [0.1, 1.3], [0.5, 0.5]]
    np.testing.assert_allclose(images, expected, atol=1e-15)


def _uniform_tank(slip: str, fluid_velocity: tuple[float, float], wall_velocity: tuple[float, float] = (0.0, 0.0),
                  pressure: str = "mirrored", gravity: tuple[float, float] = (0.0, 0.0)):  # type: ignore[no-untyped-def]
    """A tank of fluid in a uniform state (density RHO_FLUID, the given velocity), evaluated once."""
    data = small_tank(dx=DX, kernel={"name": "wendland_c2", "h_factor": 1.5}, density="continuity",
                      eos={"name": "tait", "c0": 10.0},
                      boundary={"name": "mirror_ghost", "slip": slip, "pressure": pressure})
    data["scene"].update(gravity=list(gravity), hydrostatic_start=False)
    data["scene"]["walls"][0].update(layers=4, velocity=list(wall_velocity))
    sim = simulation(data)
    f = sim.state.fields
    fluid = f["kind"] == FLUID
    f["rho"][fluid] = RHO_FLUID
    f["v"][fluid] = fluid_velocity
    sim.refresh()
    return sim


def _ghosts(sim, where: str) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Ghosts with fluid near their mirror point (the Shepard interpolation of a uniform state is
    then exact): behind the floor, behind the left wall, or behind the bottom-left corner."""
    f = sim.state.fields
    x = f["x"]
    side = {"floor": (x[:, 0] > 0) & (x[:, 0] < WIDTH) & (x[:, 1] < 0), "left": (x[:, 0] < 0) & (x[:, 1] > 0),
            "corner": (x[:, 0] < 0) & (x[:, 1] < 0)}[where]
    chosen = (f["kind"] == BOUNDARY) & (f["mirror_weight"] > 0.0) & side
    assert chosen.sum() >= 4
    return chosen


def test_ghost_pressure_and_density_are_the_fluid_state_at_the_mirror_point() -> None:
    # a uniform fluid: the Shepard interpolation at every mirror point is exact
    sim = _uniform_tank("no_slip", (0.0, 0.0))
    f = sim.state.fields
    fluid_pressure = f["p"][f["kind"] == FLUID][0]
    assert fluid_pressure > 0.0
    for where in ("floor", "left", "corner"):
        ghosts = _ghosts(sim, where)
        np.testing.assert_allclose(f["p"][ghosts], fluid_pressure, rtol=1e-12)
        np.testing.assert_allclose(f["rho"][ghosts], RHO_FLUID, rtol=1e-12)


@pytest.mark.parametrize(("slip", "where", "expected"), [
    ("free_slip", "floor", [0.3, -0.2]),  # the normal component reflected, the tangential kept
    ("free_slip", "left", [-0.3, 0.2]),
    ("free_slip", "corner", [-0.3, -0.2]),  # mirrored across both walls
    ("no_slip", "floor", [-0.3, -0.2]),  # reversed
    ("no_slip", "corner", [-0.3, -0.2]),
])
def test_ghost_velocity_is_reflected_or_reversed(slip: str, where: str, expected: list[float]) -> None:
    sim = _uniform_tank(slip, (0.3, 0.2))
    f = sim.state.fields
    np.testing.assert_allclose(f["v"][_ghosts(sim, where)], np.broadcast_to(expected, (int(_ghosts(sim, where).sum()), 2)),
                               atol=1e-12)


def test_a_moving_wall_mirrors_the_velocity_relative_to_its_own() -> None:
    # no slip: v_g = 2 v_a - v(x_m), so the mean of fluid and ghost velocity is the wall's
    sim = _uniform_tank("no_slip", (0.3, 0.0), wall_velocity=(0.5, 0.0))
    floor = _ghosts(sim, "floor")
    np.testing.assert_allclose(sim.state.fields["v"][floor], np.broadcast_to([0.7, 0.0], (int(floor.sum()), 2)), atol=1e-12)


def test_the_hydrostatic_option_adds_the_body_force_across_the_wall() -> None:
    # p_g = p(x_m) + rho(x_m) g . (x_g - x_m): under g = -9.81 y, a floor ghost a distance d
    # below the floor is 2 d below its mirror point, so its pressure is higher by rho g 2 d
    g = 9.81
    mirrored = _uniform_tank("no_slip", (0.0, 0.0), gravity=(0.0, -g))
    hydrostatic = _uniform_tank("no_slip", (0.0, 0.0), pressure="hydrostatic", gravity=(0.0, -g))
    floor = _ghosts(mirrored, "floor")
    f = mirrored.state.fields
    depth_below_image = f["mirror_x"][floor, 1] - f["x"][floor, 1]
    np.testing.assert_allclose(hydrostatic.state.fields["p"][floor] - f["p"][floor], RHO_FLUID * g * depth_below_image,
                               rtol=1e-10)


def test_hydrostatic_tank_pressure_within_five_percent(tmp_path) -> None:  # type: ignore[no-untyped-def]
    # Boundary issue, acceptance 1 (5 % for this treatment), coarse: dx = 0.05, 20 across, to
    # t = 5 sqrt(H / g). Measured at dx = 0.05: see the assertion message; at dx = 0.025 with 4
    # layers +1.35 % (bottom) and +0.73 % (mid-depth), no leak (docs/scripts/boundary_comparison.py).
    leaked, ratios, _ = hydrostatic_tank_run(tmp_path / "run", ["physics.boundary.name=mirror_ghost", "scene.walls.0.layers=4"])
    assert leaked == 0
    assert all(abs(ratio - 1.0) < 0.05 for _, ratio in ratios), ratios


def test_free_slip_ghosts_keep_the_tangential_momentum_and_no_slip_ghosts_do_not() -> None:
    # Boundary issue, acceptance 4, the frictionless slide of the Adami walls' test.
    free = slide({"name": "mirror_ghost", "slip": "free_slip"})
    no_slip = slide({"name": "mirror_ghost", "slip": "no_slip"})
    assert abs(free - 1.0) < 1e-3, free
    assert no_slip < 0.99, no_slip
