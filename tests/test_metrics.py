"""The study metrics against data whose error is known: each metric is fed a stand-in run folder
holding the reference solution with a known defect, and must report that defect."""
from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
import xarray as xr
from conftest import CONFIGS
from sphfw_std.theory.riemann import solution

import sphfw
from sphfw.errors import ConfigError
from sphfw.particles import BOUNDARY, FLUID
from sphfw.registry import get_registry

DAM_BREAK_DATA = "martin_moyce_1952_a2.25in.csv"


class StandIn:
    """What a metric reads of a run folder (``sphfw.api.RunData``): diagnostics and snapshots."""

    def __init__(self, snapshots: list[xr.Dataset] | None = None, **columns: np.ndarray) -> None:
        self.snapshots = snapshots or []
        self.diagnostics = xr.Dataset({name: ("row", values) for name, values in columns.items()})
        self.snapshot_files = list(range(len(self.snapshots)))

    def snapshot(self, index: int) -> xr.Dataset:
        return self.snapshots[index]


def snapshot(time: float, x: np.ndarray, kind: np.ndarray | None = None, **fields: np.ndarray) -> xr.Dataset:
    x = x.reshape(len(x), -1)
    kind = np.full(len(x), FLUID) if kind is None else kind
    data = {"x": (("particle", "axis"), x), "kind": ("particle", kind)}
    data |= {name: (("particle", "axis") if values.ndim == 2 else "particle", values) for name, values in fields.items()}
    return xr.Dataset(data, attrs={"time": time})


def measure(name: str, run: StandIn, cfg: Any, **params: Any) -> float:
    metric = get_registry().get("metric", name).cls
    return metric(metric.Parameters(**params)).measure(run, cfg)


def test_taylor_green_decay_metric_is_the_rate_error_against_exp_minus_2_nu_k2_t() -> None:
    cfg = sphfw.load_config(CONFIGS / "taylor_green_2d.yaml", ["scene.dx=0.1", "physics.viscosity.nu=0.02",
                                                                "physics.initial_condition.length=1.0"])
    t = np.linspace(0.0, 1.0, 11)
    exact = -2.0 * 0.02 * (2.0 * np.pi) ** 2
    assert measure("taylor_green_decay", StandIn(time=t, max_speed=np.exp(1.03 * exact * t)), cfg) == pytest.approx(0.03, abs=1e-9)
    tank = sphfw.load_config(CONFIGS / "hydrostatic_tank_2d.yaml", ["scene.dx=0.1"])
    with pytest.raises(ConfigError, match="needs the taylor_green initial condition"):
        measure("taylor_green_decay", StandIn(time=t, max_speed=t), tank)


def test_taylor_green_velocity_metric_is_the_relative_l2_error_of_the_field() -> None:
    cfg = sphfw.load_config(CONFIGS / "taylor_green_2d.yaml", ["scene.dx=0.1", "physics.viscosity.nu=0.01"])
    rng = np.random.default_rng(1)
    x = rng.uniform(0.0, 1.0, (400, 2))  # the particles have moved off the lattice
    t = 0.7
    # Taylor & Green (1937): amplitude exp(-2 nu k^2 t), k = 2 pi for the unit box
    amplitude = math.exp(-2.0 * 0.01 * (2.0 * math.pi) ** 2 * t)
    u = amplitude * np.stack([-np.cos(2 * np.pi * x[:, 0]) * np.sin(2 * np.pi * x[:, 1]),
                              np.sin(2 * np.pi * x[:, 0]) * np.cos(2 * np.pi * x[:, 1])], axis=1)
    assert measure("taylor_green_velocity", StandIn([snapshot(t, x, v=u)]), cfg) == pytest.approx(0.0, abs=1e-12)
    # 3 % too fast everywhere: a relative L2 error of 3 %, whatever the particles' positions
    assert measure("taylor_green_velocity", StandIn([snapshot(t, x, v=0.97 * u)]), cfg) == pytest.approx(0.03, rel=1e-9)
    # the vortex a quarter wavelength off: as large as the field itself, sqrt(2) times
    shifted = np.roll(u, 1, axis=1) * [1.0, -1.0]
    assert measure("taylor_green_velocity", StandIn([snapshot(t, x, v=shifted)]), cfg) > 0.5


def test_the_poiseuille_series_solution_matches_a_finite_difference_one() -> None:
    """The start-up series against an explicit finite-difference solution of u_t = F + nu u_yy,
    u = 0 on both no-slip lines: a check independent of the series' coefficients."""
    from sphfw_std.metric.poiseuille_profile import start_up_velocity

    width, force, nu = 1e-3, 2e-4, 1e-6
    cells = 200
    s = np.linspace(0.0, width, cells + 1)
    dy = s[1] - s[0]
    dt = 0.2 * dy**2 / nu
    u = np.zeros_like(s)
    decay_time = width**2 / (math.pi**2 * nu)
    steps = round(0.5 * decay_time / dt)
    for _ in range(steps):
        u[1:-1] += dt * (force + nu * (u[2:] - 2.0 * u[1:-1] + u[:-2]) / dy**2)
    u_max = force * width**2 / (8.0 * nu)
    series = start_up_velocity(s, steps * dt, width, force, nu)
    # the finite-difference error is O(dy^2): (1/200)^2 of u_max, times a constant of order 1
    assert np.abs(series - u).max() < 1e-4 * u_max
    assert 0.3 * u_max < u.max() < 0.8 * u_max  # half a decay time: still far from the parabola
    assert np.abs(start_up_velocity(s, 0.0, width, force, nu)).max() < 1e-5 * u_max  # at rest at t = 0


def test_the_poiseuille_metric_measures_the_rms_profile_error_against_the_no_slip_lines() -> None:
    dx = 2.5e-5  # the shipped channel: 1 mm wide, 40 particles across
    cfg = sphfw.load_config(CONFIGS / "poiseuille_2d.yaml")
    from sphfw_std.metric.poiseuille_profile import start_up_velocity

    y = np.arange(0.5 * dx, 1e-3, dx)
    t, force, nu = 0.6, 2e-4, 1e-6
    width = 1e-3 + dx  # the no-slip lines dx/2 outside the walls
    exact = start_up_velocity(y + 0.5 * dx, t, width, force, nu)
    u_max = force * width**2 / (8.0 * nu)
    wall = np.array([[0.0, -0.5 * dx]])
    x = np.concatenate([np.stack([np.zeros_like(y), y], axis=1), wall])
    kind = np.array([FLUID] * len(y) + [BOUNDARY])

    def metric(u: np.ndarray, **params: Any) -> float:
        v = np.zeros((len(x), 2))
        v[: len(y), 0] = u
        v[-1, 0] = 99.0  # a wall particle's velocity never enters
        return measure("poiseuille_profile", StandIn([snapshot(t, x, kind, v=v)]), cfg, **params)

    assert metric(exact) == pytest.approx(0.0, abs=1e-9)
    assert metric(exact + 0.01 * u_max) == pytest.approx(0.01, rel=1e-9)
    # no-slip lines on the walls' faces instead: a channel narrower by dx = W/41, whose profile
    # is lower by about 2 dx / W = 5 % of u_max in the middle and less towards the walls
    assert 0.03 < metric(exact, wall_offset=0.0) < 0.05


def test_the_shock_tube_metric_is_the_mean_error_over_the_window_scaled_by_the_left_state() -> None:
    cfg = sphfw.load_config(CONFIGS / "sod_shock_tube_1d.yaml")
    x = np.linspace(-0.5, 1.5, 20_001)
    left, right, t = (1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 0.2
    rho, u, p = solution(x, t, 0.5, left, right, 1.4)

    def metric(shift: float, field: str) -> float:
        shifted = solution(x - shift, t, 0.5, left, right, 1.4)
        values = {"rho": shifted[0], "v": shifted[1][:, None], "p": shifted[2]}
        return measure("shock_tube_l1", StandIn([snapshot(t, x, **values)]), cfg, field=field)

    assert metric(0.0, "density") == 0.0
    # The whole pattern moved by d = 0.01: for a monotone profile the mean |error| over the
    # window is its total variation times d over the window's 0.8. The density falls from 1 to
    # 0.125 (fan, contact, shock); the velocity rises from 0 to u* and falls back, variation 2 u*,
    # and is scaled by u*. The tolerance is the sampling's: 1e-4 spacing against d = 0.01.
    assert metric(0.01, "density") == pytest.approx((1.0 - 0.125) * 0.01 / 0.8, rel=0.02)
    assert metric(0.01, "velocity") == pytest.approx(2.0 * 0.01 / 0.8, rel=0.02)
    assert metric(0.01, "pressure") == pytest.approx((1.0 - 0.1) * 0.01 / 0.8, rel=0.02)
    tank = sphfw.load_config(CONFIGS / "hydrostatic_tank_2d.yaml", ["scene.dx=0.1"])
    with pytest.raises(ConfigError, match="two adjacent fluid boxes"):
        measure("shock_tube_l1", StandIn([snapshot(t, x, rho=rho, v=u[:, None], p=p)]), tank)


def test_the_dam_break_metric_is_the_largest_relative_front_deviation_from_martin_and_moyce() -> None:
    from conftest import DATA

    cfg = sphfw.load_config(CONFIGS / "dam_break_2d.yaml", ["scene.dx=0.1"])
    T, Z = np.loadtxt(DATA / DAM_BREAK_DATA, delimiter=",", skiprows=3, unpack=True)
    scale = math.sqrt(2.0 * 9.81 / 1.0)  # T = t sqrt(2 g / a), column width a = 1 m

    def run(ahead: float, until: float = 3.5) -> StandIn:
        times = np.union1d(np.linspace(0.0, until, 200), T[T <= until])  # outputs at the measured T too
        front = np.interp(times, T, Z) * (1.0 + ahead)  # Z and the front in units of a = 1 m
        column = np.array([[0.5, 1.0]])
        return StandIn([snapshot(t / scale, np.concatenate([column, [[f, 0.01]], [[3.99, 0.0]]]),
                                 np.array([FLUID, FLUID, BOUNDARY])) for t, f in zip(times, front)])

    assert measure("dam_break_front", run(0.0), cfg) == pytest.approx(0.0, abs=1e-9)
    assert measure("dam_break_front", run(0.08), cfg) == pytest.approx(0.08, rel=1e-9)
    with pytest.raises(ConfigError, match="the run must reach T = 2"):
        measure("dam_break_front", run(0.0, until=1.5), cfg)


def test_the_energy_metric_uses_the_total_energy_when_there_is_one() -> None:
    cfg = sphfw.load_config(CONFIGS / "sod_shock_tube_1d.yaml")
    both = StandIn(total_energy=np.array([2.0, 2.002]), mechanical_energy=np.array([1.0, 0.5]))
    assert measure("energy_change", both, cfg) == pytest.approx(1e-3)
    assert measure("energy_change", StandIn(mechanical_energy=np.array([1.0, 0.9])), cfg) == pytest.approx(-0.1)
