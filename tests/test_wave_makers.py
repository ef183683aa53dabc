"""Wall motions (issue 15): every registered ``wall_motion`` plugin moves its wall as a rigid
body whose velocities and accelerations are the rates of its positions, the wave makers' paddles
make the stroke of Biesel's transfer function, a flap turns about its hinge, and the gauges and
the damping zone do what their docstrings say."""
from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from conftest import small_tank
from helpers import simulation
from scipy.optimize import brentq

from sphfw.config import resolve
from sphfw.errors import ConfigError
from sphfw.particles import FLUID
from sphfw.plugin import WallMotionPlugin
from sphfw.probes import Probes
from sphfw.registry import get_registry

G = 9.81
FLUME = {"height": 0.05, "period": 1.2, "depth": 0.25}
EXAMPLES: dict[str, list[dict[str, Any]]] = {
    "constant_velocity": [{"velocity": [0.3, -0.1], "start": 0.1, "stop": 0.9}],
    "sinusoidal": [{"amplitude": [0.02, 0.01], "period": 0.7, "start": 0.05}],
    "regular_waves": [{**FLUME, "order": 1, "ramp": 1.0}, {**FLUME, "order": 2, "ramp": 1.0},
                      {**FLUME, "paddle": "flap", "hinge": [0.0, 0.0], "ramp": 1.0}],
    "jonswap_waves": [{"significant_height": 0.05, "peak_period": 1.2, "depth": 0.25, "components": 32, "ramp": 1.0},
                      {"significant_height": 0.05, "peak_period": 1.2, "depth": 0.25, "components": 32, "ramp": 1.0,
                       "paddle": "flap", "hinge": [0.0, 0.0]}],
}
"""Parameters of each registered motion, a flap where it has one."""
CASES = [(name, params) for name, examples in EXAMPLES.items() for params in examples]


def motion(name: str, params: dict[str, Any]) -> WallMotionPlugin:
    plugin = get_registry().get("wall_motion", name).cls(get_registry().get("wall_motion", name).cls.Parameters(**params))
    assert isinstance(plugin, WallMotionPlugin)
    plugin.prepare(2, np.array([0.0, -G]))
    return plugin


def test_every_registered_motion_has_an_example() -> None:
    assert set(get_registry().names("wall_motion")) <= set(EXAMPLES)


@pytest.mark.parametrize(("name", "params"), CASES)
def test_velocities_and_accelerations_are_the_rates_of_the_positions(name: str, params: dict[str, Any]) -> None:
    # Central differences over +-1e-4 s are exact to O(1e-8) of the motion's scale for these
    # periods (>= 0.35 s, the shortest JONSWAP component); 1e-6 of the scale leaves round-off room
    # and would catch a missing product-rule term of the ramp (0.06 of the scale) or a wrong spin.
    x0 = np.random.default_rng(1).uniform([-0.05, 0.0], [0.05, 0.4], (20, 2))
    wall = motion(name, params)
    step = 1e-4
    for t in (0.3, 0.77, 1.6, 2.35):  # inside and after the ramp, away from impulsive starts and stops
        x, v, a = wall.pose(t).place(x0)
        ahead, behind = wall.pose(t + step).place(x0), wall.pose(t - step).place(x0)
        scale = max(np.abs(v).max(), 1e-3)
        np.testing.assert_allclose(v, (ahead[0] - behind[0]) / (2 * step), atol=1e-6 * scale)
        scale = max(np.abs(a).max(), 1e-3)
        np.testing.assert_allclose(a, (ahead[1] - behind[1]) / (2 * step), atol=1e-5 * scale)
        np.testing.assert_allclose(wall.pose(t).to_start(x), x0, atol=1e-14)


@pytest.mark.parametrize(("name", "params"), CASES)
def test_a_wall_is_at_rest_where_it_started_before_its_start(name: str, params: dict[str, Any]) -> None:
    x0 = np.array([[0.0, 0.1], [0.0, 0.3]])
    x, v, a = motion(name, params).pose(0.0).place(x0)
    np.testing.assert_array_equal(x, x0)
    assert not v.any() and not a.any()


def biesel_piston(kh: float) -> float:
    """H/S of a piston, Dean & Dalrymple (1991) section 6.2, written out again."""
    return 2 * np.sinh(kh) ** 2 / (np.sinh(kh) * np.cosh(kh) + kh)


def biesel_flap(kh: float) -> float:
    """H/S of a flap hinged at the bed, Dean & Dalrymple (1991) section 6.2, written out again."""
    return 4 * np.sinh(kh) / kh * (kh * np.sinh(kh) - np.cosh(kh) + 1) / (np.sinh(2 * kh) + 2 * kh)


def relative_depth(omega: float, h: float = FLUME["depth"]) -> float:
    """kh of the linear dispersion relation omega^2 = g k tanh(kh), by root bracketing."""
    return float(brentq(lambda y: y * np.tanh(y) - omega**2 * h / G, 1e-6, 50.0))


def test_a_regular_piston_makes_the_stroke_of_biesels_transfer_function() -> None:
    kh = relative_depth(2 * np.pi / FLUME["period"])
    wall = motion("regular_waves", {**FLUME, "ramp": 1.0})
    t = np.linspace(1.0, 1.0 + FLUME["period"], 2001)
    stroke = np.array([wall.pose(s).shift[0] for s in t])
    assert stroke.max() == pytest.approx(0.5 * FLUME["height"] / biesel_piston(kh), rel=1e-5)
    assert stroke.min() == pytest.approx(-stroke.max(), rel=1e-5)




@pytest.mark.parametrize("paddle", ["piston", "flap"])
def test_the_jonswap_target_surface_is_each_strokes_velocity_through_biesels_transfer(paddle: str) -> None:
    # Over the repeat period 2/df every component sits on its own FFT bin. The target surface at
    # the paddle must carry Hs^2/16 and, bin by bin, be the stroke's velocity times (H/S)(kh)/omega
    # with no phase shift (a stroke (S/2) sin(w t) makes (H/2) cos(kx - w t), Dean & Dalrymple
    # 1991, section 6.2); a quarter of a component's wavelength along, it is a quarter turn behind.
    params = {"significant_height": 0.05, "peak_period": 1.2, "depth": FLUME["depth"], "components": 20,
              "ramp": 1.0, "paddle": paddle, **({"hinge": [0.0, 0.0]} if paddle == "flap" else {})}
    wall = motion("jonswap_waves", params)
    repeat = 2.0 / (2.5 / 1.2 / 20)  # the default band 0.5-3 f_p in 20 equal widths df
    t = np.arange(4096) * repeat / 4096
    eta = wall.target_elevation(0.0, t)
    assert 16 * np.mean(eta**2) == pytest.approx(0.05**2, rel=1e-9)
    velocity = np.array([wall.stroke(tau)[1] for tau in t])  # the stroke before the ramp
    bins = 2 * np.arange(4, 24) + 1  # from 0.5 f_p = 4 df: the components are odd multiples of df/2
    omega = 2 * np.pi * bins / repeat
    kh = np.array([relative_depth(w) for w in omega])
    transfer = biesel_piston(kh) if paddle == "piston" else biesel_flap(kh)
    ratio = np.fft.rfft(eta)[bins] / np.fft.rfft(velocity)[bins]
    np.testing.assert_allclose(ratio * omega, transfer, rtol=1e-9)
    quarter = wall.target_elevation(0.25 * 2 * np.pi * FLUME["depth"] / kh[5], t)
    assert np.fft.rfft(quarter)[bins[5]] / np.fft.rfft(eta)[bins[5]] == pytest.approx(-1j, abs=1e-9)

def test_a_flap_turns_about_its_hinge_and_moves_its_face_by_the_stroke_at_the_still_water_level() -> None:
    hinge = np.array([0.1, -0.02])
    flap = motion("regular_waves", {**FLUME, "paddle": "flap", "hinge": hinge.tolist(), "ramp": 1.0})
    piston = motion("regular_waves", {**FLUME, "paddle": "piston", "ramp": 1.0})
    for t in (0.4, 1.3, 1.9):
        pose = flap.pose(t)
        x, v, _ = pose.place(hinge[None])
        np.testing.assert_allclose(x[0], hinge, atol=1e-15)
        np.testing.assert_allclose(v[0], 0.0, atol=1e-15)
        face = pose.rotation @ np.array([0.0, 1.0])  # the face's direction, upright at the start
        at_still_water = hinge + face * FLUME["depth"] / face[1]
        # the flap's stroke is its own (a flap's H/S differs), but its face crosses the still-water
        # level where the stroke puts it: S_flap / S_piston = (H/S)_piston / (H/S)_flap
        ratio = float(piston.transfer(piston.kh)) / float(flap.transfer(flap.kh))
        assert at_still_water[0] - hinge[0] == pytest.approx(ratio * piston.pose(t).shift[0], rel=1e-12)


@pytest.mark.parametrize(("params", "message"), [
    ({**FLUME, "paddle": "flap"}, r"scene.walls.0.motion.hinge: a flap needs its hinge point"),
    ({**FLUME, "hinge": [0.0, 0.0]}, r"scene.walls.0.motion.hinge: applies to a flap"),
    ({**FLUME, "paddle": "flap", "hinge": [0.0, 0.0], "order": 2}, r"scene.walls.0.motion.order: .* a piston's"),
])
def test_a_bad_wave_maker_is_refused_with_its_key_path(params: dict[str, Any], message: str) -> None:
    data = small_tank()
    data["scene"]["walls"][0]["motion"] = {"name": "regular_waves", **params}
    with pytest.raises(ConfigError, match=message):
        resolve(data)


def test_a_wave_maker_needs_gravity_along_the_vertical() -> None:
    data = small_tank()
    data["scene"]["gravity"] = [-9.81, 0.0]
    data["scene"]["walls"][0]["motion"] = {"name": "regular_waves", **FLUME}
    with pytest.raises(ConfigError, match=r"scene.walls.0.motion.name: a wave maker needs scene.gravity"):
        resolve(data)


GAUGES = {
    "level": {"measure": "elevation", "line": {"start": [0.31, 0.05], "end": [0.31, 0.5], "points": 226}},
    "dry": {"measure": "elevation", "line": {"start": [0.31, 0.4], "end": [0.31, 0.5], "points": 51}},
    "beyond": {"measure": "volume", "point": [0.4, 0.0], "normal": [1.0, 0.0]},
}


@pytest.fixture(scope="module")
def still_tank() -> tuple[Any, Probes]:
    """Water 0.3 m deep at rest in a 0.6 m tank, dx = 0.02 m, Wendland C2 at h = 1.5 dx, with the gauges."""
    data = small_tank(dx=0.02, depth=0.3, width=0.6, kernel={"name": "wendland_c2", "h_factor": 1.5})
    data["output"]["probes"] = GAUGES
    sim = simulation(data)
    return sim, Probes.of(sim.cfg.output, sim.boundary, sim.state.fields, sim.cfg.source)


def test_an_elevation_gauge_reads_the_still_water_level(still_tank: tuple[Any, Probes]) -> None:
    # The fluid's top row lies dx/2 below the block's surface y = 0.3 m; the kernel sum crosses 1/2
    # on that surface: measured 0.29998 m. A gauge off by a row would read 0.28 or 0.32, one that
    # took the top particle's height 0.29: 0.25 dx bounds it.
    sim, probes = still_tank
    level = probes.sample(sim)["probe_level_elevation"][0]
    assert abs(level - 0.3) < 0.25 * 0.02, level


def test_an_elevation_gauge_ignores_spray_above_a_gap_and_reads_nan_when_dry(still_tank: tuple[Any, Probes]) -> None:
    sim, probes = still_tank
    row = probes.sample(sim)
    assert np.isnan(row["probe_dry_elevation"][0])
    f = sim.state.fields
    start = f["x"].copy()
    spray = np.flatnonzero(f["kind"] == FLUID)[:3]
    f["x"][spray] = [[0.30, 0.42], [0.32, 0.42], [0.31, 0.44]]  # a drop 0.12 m above the surface
    sim.evaluate.neighbours = None
    try:
        wet = probes.sample(sim)
    finally:
        f["x"][:] = start
        sim.evaluate.neighbours = None
    assert wet["probe_level_elevation"][0] == pytest.approx(row["probe_level_elevation"][0], abs=1e-3)
    assert 0.4 < wet["probe_dry_elevation"][0] < 0.46  # the drop itself, seen by a gauge that starts in it


def test_a_volume_gauge_sums_the_fluid_beyond_its_plane(still_tank: tuple[Any, Probes]) -> None:
    # at rest every fluid particle holds m / rho of volume: the particles beyond x = 0.4 m, 10 of
    # the 30 columns, hold a third of the block's 0.18 m^2 to the density's hydrostatic compression
    sim, probes = still_tank
    f = sim.state.fields
    fluid = f["kind"] == FLUID
    expected = float((f["m"][fluid] / f["rho"][fluid])[f["x"][fluid, 0] > 0.4].sum())
    assert probes.sample(sim)["probe_beyond_volume"][0] == pytest.approx(expected, rel=1e-12)
    assert expected == pytest.approx(0.2 * 0.3, rel=0.01)


def test_the_damping_zone_relaxes_the_velocity_by_the_quartic_profile() -> None:
    zone = get_registry().get("absorption", "damping_zone").cls
    plugin = zone(zone.Parameters(start=1.0, end=2.0, strength=10.0))
    x = np.array([[0.5, 0.0], [1.5, 0.0], [2.0, 0.1], [3.0, 0.0]])
    v = np.ones((4, 2))
    plugin.absorb(x, v, 0.01)
    np.testing.assert_allclose(v[:, 0], [1.0, 1.0 - 0.01 * 10.0 * 0.5**4, 0.9, 0.9], rtol=1e-14)
    np.testing.assert_array_equal(v[:, 0], v[:, 1])
