"""Wall geometry: polylines (2D), their rows and corner wedges, planes (3D), obstacles (solid
boxes), mirror points and maps, a tank built from a polyline against the hydrostatic pressure,
fluid on a tilted plane, a dam break over an obstacle."""
from __future__ import annotations

import numpy as np
import pytest
from helpers import hydrostatic_tank_run, simulation
from scipy.spatial import cKDTree

import sphfw
from sphfw.config import resolve
from sphfw.errors import ConfigError
from sphfw.particles import BOUNDARY, FLUID
from sphfw.scene import geometry, solids

TANK = [[0.0, 1.5], [0.0, 0.0], [1.0, 0.0], [1.0, 1.5]]  # down the left wall, along the floor, up the right
DX = 0.05


def test_signed_distance_is_positive_on_the_wall_side_and_classes_corners_by_their_wedge() -> None:
    points = np.array([[0.5, -0.2], [0.5, 0.3], [-0.1, -0.1], [0.1, 0.05], [1.2, 0.7]])
    distance, closest = geometry.polyline_distance(points, TANK, "right")
    np.testing.assert_allclose(distance, [0.2, -0.3, np.sqrt(0.02), -0.05, 0.2])
    np.testing.assert_allclose(closest, [[0.5, 0.0], [0.5, 0.0], [0.0, 0.0], [0.1, 0.0], [1.0, 0.7]])
    flipped, _ = geometry.polyline_distance(points, TANK, "left")
    np.testing.assert_allclose(flipped, -distance)


@pytest.mark.parametrize("vertices", [TANK, [[0.0, 0.4], [1.0, 0.0], [2.0, 0.3]], [[0.0, 0.0], [1.0, 0.0], [1.4, 0.5]]])
@pytest.mark.parametrize("side", ["right", "left"])
def test_polyline_rows_lie_on_the_wall_side_at_the_row_depths_without_crowding(vertices: list, side: str) -> None:  # type: ignore[type-arg]
    layers = 3
    points = geometry.polyline_layers(vertices, DX, layers, side)
    distance, _ = geometry.polyline_distance(points, vertices, side)
    assert distance.min() > 0.0 and distance.max() < layers * DX
    rows = np.abs((distance / DX - 0.5) - np.round(distance / DX - 0.5)) < 1e-9
    assert rows.mean() > 0.9  # all but the corner wedges' arcs sit at a row depth (l + 1/2) dx
    spacing = cKDTree(points).query(points, 2)[0][:, 1]
    assert spacing.min() > 0.5 * DX and spacing.max() < 1.1 * DX
    length = np.sqrt((np.diff(np.asarray(vertices), axis=0) ** 2).sum(axis=1)).sum()
    assert abs(len(points) / (layers * length / DX) - 1.0) < 0.15


def test_polyline_mirror_reflects_across_segments_and_through_vertices() -> None:
    wall = geometry.PolylineWall(np.asarray([[0.0, 0.0], [1.0, 1.0]]), "right")
    images, maps = wall.mirror(np.array([[0.6, 0.4], [-0.1, -0.2]]))
    np.testing.assert_allclose(images, [[0.4, 0.6], [0.1, 0.2]], atol=1e-12)
    np.testing.assert_allclose(maps[0], [[0.0, 1.0], [1.0, 0.0]], atol=1e-12)  # I - 2 n n^T, n = (1, -1)/sqrt 2
    np.testing.assert_allclose(maps[1], -np.eye(2))


def test_box_mirror_maps_flip_the_reflected_axes() -> None:
    box = geometry.BoxWall(np.zeros(2), np.ones(2), ("top",))
    _, maps = box.mirror(np.array([[0.5, -0.1], [-0.1, -0.1], [-0.1, 0.5]]))
    np.testing.assert_array_equal(maps, [np.diag([1.0, -1.0]), np.diag([-1.0, -1.0]), np.diag([-1.0, 1.0])])


@pytest.mark.parametrize("boundary", ["dynamic_particles", "mirror_ghost"])
def test_a_tank_of_polyline_walls_holds_the_hydrostatic_pressure(tmp_path, boundary: str) -> None:  # type: ignore[no-untyped-def]
    # the box tank of the boundary tests with its walls given as a polyline: corner wedges of arcs
    # instead of lattice squares. Same bound as the box tanks (boundary issue, acceptance 1: 5 %);
    # measured: see the assertion message.
    leaked, ratios, _ = hydrostatic_tank_run(tmp_path / "run", [f"physics.boundary.name={boundary}",
                                                             f"scene.walls=[{{polyline: {TANK}, layers: 4}}]"])
    assert leaked == 0
    assert all(abs(ratio - 1.0) < 0.05 for _, ratio in ratios), ratios


def test_free_slip_ghosts_of_an_oblique_wall_keep_the_tangential_velocity() -> None:
    # a uniform flow along a 30 degree wall: M = I - 2 n n^T keeps the tangential component and
    # reverses the normal one, whatever the angle
    angle = np.radians(30.0)
    tangent = np.array([np.cos(angle), np.sin(angle)])
    normal = np.array([-tangent[1], tangent[0]])  # towards the fluid, left of the walking direction
    data = {
        "scene": {"dimension": 2, "dx": DX, "hydrostatic_start": False,
                  "fluid": [{"box": {"lower": [0.3, 0.5], "upper": [0.7, 0.9]}}],
                  "walls": [{"polyline": [[0.0, 0.0], [2 * tangent[0], 2 * tangent[1]]], "layers": 4}]},
        "physics": {"kernel": {"name": "wendland_c2", "h_factor": 1.5}, "density": "continuity",
                    "eos": {"name": "tait", "c0": 10.0}, "boundary": {"name": "mirror_ghost", "slip": "free_slip"}},
        "run": {"t_end": 1.0, "progress": False}, "output": {"every": 1.0},
    }
    sim = simulation(data)
    f = sim.state.fields
    velocity = 0.3 * tangent + 0.1 * normal
    f["v"][f["kind"] == FLUID] = velocity
    sim.refresh()
    ghosts = (f["kind"] == BOUNDARY) & (f["mirror_weight"] > 0.0)
    assert ghosts.sum() >= 10
    np.testing.assert_allclose(f["v"][ghosts] @ tangent, 0.3, atol=1e-12)
    np.testing.assert_allclose(f["v"][ghosts] @ normal, -0.1, atol=1e-12)


@pytest.mark.parametrize(("wall", "message"), [
    ({"polyline": [[0.0, 0.0], [1.0, 0.0]], "inner": {"lower": [0, 0], "upper": [1, 1]}}, "a wall entry gives exactly one of inner"),
    ({"layers": 3}, "a wall entry gives exactly one of inner"),
    ({"polyline": [[0.0, 0.0]]}, r"scene.walls.0.polyline: needs at least two vertices"),
    ({"polyline": [[0.0, 0.0], [0.0, 0.0]]}, "two consecutive vertices coincide"),
    ({"polyline": [[0.0, 0.0], [1.0, 0.0]], "open": ["top"]}, r"scene.walls.0.open: unknown key 'open' \(allowed: layers, velocity, motion, polyline, side\)"),
])
def test_a_bad_polyline_wall_is_refused_with_its_key_path(wall: dict, message: str) -> None:  # type: ignore[type-arg]
    data = {"scene": {"dimension": 2, "dx": DX, "fluid": [{"box": {"lower": [0.3, 0.5], "upper": [0.7, 0.9]}}],
                      "walls": [wall]},
            "physics": {}, "run": {"t_end": 1.0}, "output": {"every": 1.0}}
    with pytest.raises(ConfigError, match=message):
        resolve(data)


def test_fluid_inside_a_polyline_wall_is_refused() -> None:
    data = {"scene": {"dimension": 2, "dx": DX, "gravity": [0.0, -9.81],
                      "fluid": [{"box": {"lower": [0.0, -0.1], "upper": [0.5, 0.3]}}],
                      "walls": [{"polyline": [[0.0, 0.0], [1.0, 0.0]], "side": "right"}]},
            "physics": {}, "run": {"t_end": 1.0, "progress": False}, "output": {"every": 1.0}}
    with pytest.raises(ConfigError, match=r"scene.walls.0: 20 fluid particles lie in the wall"):
        simulation(data)


TILT = np.radians(20.0)
SLOPE = {"corner": [-0.3, -0.3, 0.0], "edges": [[0.8 * np.cos(TILT), 0.0, 0.8 * np.sin(TILT)], [0.0, 0.6, 0.0]]}


def test_plane_rows_lie_behind_the_rectangle_and_mirror_across_it() -> None:
    plane = geometry.PlaneWall(np.asarray(SLOPE["corner"]), np.asarray(SLOPE["edges"]))
    np.testing.assert_allclose(plane.normal, [-np.sin(TILT), 0.0, np.cos(TILT)])  # u x v, into the fluid
    layers = 3
    points = plane.particles(DX, layers, "half_spacing")
    distance = (points - plane.corner) @ plane.normal
    np.testing.assert_allclose(np.sort(np.unique(np.round(distance / DX, 9))), [-2.5, -1.5, -0.5])
    assert len(points) == layers * 16 * 12  # 0.8 m and 0.6 m at 0.05 m
    spacing = cKDTree(points).query(points, 2)[0][:, 1]
    np.testing.assert_allclose(spacing, DX, rtol=1e-9)
    assert plane.behind(points, layers * DX).all()
    images, maps = plane.mirror(points)
    np.testing.assert_allclose((images - plane.corner) @ plane.normal, -distance, atol=1e-12)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", maps, points - plane.corner), images - plane.corner, atol=1e-12)
    beside = points + np.array([1.0, 0.0, 0.0])  # behind the plane's extension, not under the rectangle
    assert not plane.behind(beside, layers * DX).any()


@pytest.mark.parametrize(("plane", "dimension", "message"), [
    (SLOPE, 2, r"scene.walls.0.plane: planes are 3D walls"),
    ({"corner": [0.0, 0.0, 0.0], "edges": [[1.0, 0.0, 0.0]]}, 3, r"scene.walls.0.plane: needs a corner"),
    ({"corner": [0.0, 0.0, 0.0], "edges": [[1.0, 0.0, 0.0], [1.0, 1.0, 0.0]]}, 3, r"plane.edges: u and v must be perpendicular"),
    ({"corner": [0.0, 0.0, 0.0], "edges": [[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]}, 3, r"plane.edges: an edge has zero length"),
])
def test_a_bad_plane_is_refused_with_its_key_path(plane: dict, dimension: int, message: str) -> None:  # type: ignore[type-arg]
    data = {"scene": {"dimension": dimension, "dx": DX,
                      "fluid": [{"box": {"lower": [0.0] * dimension, "upper": [0.2] * dimension}}],
                      "walls": [{"plane": plane}]},
            "physics": {}, "run": {"t_end": 1.0}, "output": {"every": 1.0}}
    with pytest.raises(ConfigError, match=message):
        resolve(data)


def test_fluid_dropped_on_a_tilted_plane_stays_on_it_and_runs_down_it() -> None:
    # A 4 x 4 x 4 block falls 0.03 m onto a 20 degree slope of dynamic particles and slides down
    # it (along -x) in 0.3 s (measured: its centre moved -0.114 m in x, -0.103 m in z). No particle may get behind the plane, and the block must move
    # down the slope: a plane laid on the wrong side, or a wrong normal, fails one of them.
    # (The physics of tests/test_dimensions.py's 3D column, to share its compiled scheme.)
    data = {"scene": {"dimension": 3, "dx": DX, "gravity": [0.0, 0.0, -9.81],
                      "fluid": [{"box": {"lower": [-0.1, -0.1, 0.15], "upper": [0.1, 0.1, 0.35]}}],
                      "walls": [{"plane": SLOPE}]},
            "physics": {"boundary": "dynamic_particles", "eos": {"name": "tait", "pressure_floor": 0.0},
                        "viscosity": "monaghan_artificial"},
            # the default c0 is for a column at rest; the slide reaches Mach 0.5 at t = 0.26 s,
            # beyond the weakly compressible limit but not the test's concern (geometry)
            "run": {"t_end": 1.0, "progress": False, "health": {"mach": {"action": "off"}}}, "output": {"every": 1.0}}
    sim = simulation(data)
    plane = geometry.PlaneWall(np.asarray(SLOPE["corner"]), np.asarray(SLOPE["edges"]))
    start = sim.state.fields["x"][sim.state.fields["kind"] == FLUID].mean(axis=0)
    while sim.state.time < 0.3:
        sim.advance()
        if sim.state.step % 20 == 0:
            assert sim.diagnostics(0.0)["leaked_particles"] == 0, sim.state.time
    f = sim.state.fields
    fluid = f["kind"] == FLUID
    assert ((f["x"][fluid] - plane.corner) @ plane.normal).min() > 0.0
    moved = f["x"][fluid].mean(axis=0) - start
    assert moved[0] < -0.01 and moved[2] < 0.0


OBSTACLE = solids.ObstacleWall(np.array([0.4, 0.0]), np.array([0.6, 0.3]), ("bottom",))


@pytest.mark.parametrize(("first_row", "depths"), [("half_spacing", [0.5, 1.5]), ("on_boundary", [0.0, 1.0])])
def test_obstacle_rows_fill_the_solid_box_from_its_closed_faces(first_row: str, depths: list) -> None:  # type: ignore[type-arg]
    points = OBSTACLE.particles(DX, 2, first_row)
    lower, upper = OBSTACLE.lower, OBSTACLE.upper
    assert np.all((points >= lower - 1e-12) & (points <= upper + 1e-12))
    # depth below the nearest closed face (left, right, top; the bottom stands on a floor)
    depth = np.min([points[:, 0] - lower[0], upper[0] - points[:, 0], upper[1] - points[:, 1]], axis=0) / DX
    np.testing.assert_allclose(np.unique(np.round(depth, 9)), depths)
    assert len(points) == len(np.unique(np.round(points / DX, 6), axis=0))


def test_obstacle_mirror_reflects_across_the_nearest_closed_face_out_into_the_fluid() -> None:
    points = np.array([[0.425, 0.15], [0.575, 0.025], [0.5, 0.275], [0.475, 0.025]])
    images, maps = OBSTACLE.mirror(points)
    np.testing.assert_allclose(images, [[0.375, 0.15], [0.625, 0.025], [0.5, 0.325], [0.325, 0.025]], atol=1e-12)
    np.testing.assert_array_equal(maps, [np.diag([-1.0, 1.0]), np.diag([-1.0, 1.0]), np.diag([1.0, -1.0]),
                                         np.diag([-1.0, 1.0])])  # the open bottom is never the nearest face
    assert not OBSTACLE.behind(images, 0.1).any() and OBSTACLE.behind(points, 0.1).all()


def dam_break_on_an_obstacle(boundary: str | dict) -> dict:  # type: ignore[type-arg]
    return {"scene": {"dimension": 2, "dx": DX, "gravity": [0.0, -9.81],
                      "fluid": [{"box": {"lower": [0.0, 0.0], "upper": [0.4, 0.6]}}],
                      "walls": [{"inner": {"lower": [0.0, 0.0], "upper": [1.6, 1.0]}, "layers": 4},
                                {"obstacle": {"lower": [0.8, 0.0], "upper": [1.0, 0.2]}, "layers": 4}]},
            # no pressure floor: without tension the surge's tip hitting the face broke into
            # particles thrown up at half the sound speed (measured, every wall treatment)
            "physics": {"kernel": {"name": "wendland_c2", "h_factor": 1.5}, "density": "continuity", "eos": "tait",
                        "viscosity": {"name": "monaghan_artificial", "alpha": 0.1}, "boundary": boundary},
            "run": {"t_end": 1.0, "progress": False}, "output": {"every": 0.1}}


@pytest.mark.parametrize("boundary", [
    "dynamic_particles", "modified_dynamic",
    # the free-surface settings of the dam break (docs/validation.md: with their closed-flow
    # defaults both let the film a surface leaves on a wall in; here the mirror ghosts' 7)
    {"name": "adami_generalised_wall", "no_suction": True},
    {"name": "mirror_ghost", "no_suction": True, "slip": "free_slip"},
], ids=["dynamic_particles", "modified_dynamic", "adami_generalised_wall", "mirror_ghost"])
def test_a_dam_break_flows_over_an_obstacle_without_entering_it(tmp_path, boundary: str | dict) -> None:  # type: ignore[no-untyped-def, type-arg]
    # A column 0.6 m high released at an obstacle 0.2 m square on the floor: the surge hits its
    # face and runs over it; no fluid centre may enter the solid box.
    cfg = resolve(dam_break_on_an_obstacle(boundary))
    run = sphfw.open_run(sphfw.run(cfg, tmp_path / "run", progress=False).outdir)
    assert int(run.diagnostics["leaked_particles"].max()) == 0
    last = run.snapshot(-1)
    x = last["x"].values[last["kind"].values == FLUID]
    assert x[:, 0].max() > 1.0  # the fluid got past the obstacle


def test_an_obstacle_in_the_column_displaces_its_fluid() -> None:
    # the obstacle moved under the column: the column's sites inside it are left out
    data = dam_break_on_an_obstacle("dynamic_particles")
    column = simulation(data).state.fields
    data["scene"]["walls"][1]["obstacle"] = {"lower": [0.3, 0.0], "upper": [0.5, 0.2]}
    f = simulation(data).state.fields
    fluid = f["x"][f["kind"] == FLUID]
    assert (column["kind"] == FLUID).sum() - len(fluid) == 8  # their 0.1 x 0.2 m overlap: 2 x 4 sites at dx
    assert not np.any(np.all((fluid > [0.3, 0.0]) & (fluid < [0.5, 0.2]), axis=1))
