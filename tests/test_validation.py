"""Coarse versions of the shipped scenes against analytic and published results.

The full-resolution versions are run by docs/scripts (see docs/validation.md).
"""
from __future__ import annotations

import numpy as np
import pytest
from conftest import CONFIGS, DATA
from sphfw_std.theory.measures import hydrostatic_bands

import sphfw
from sphfw.particles import FLUID


def read_front(run: sphfw.RunData) -> tuple[np.ndarray, np.ndarray]:
    times, fronts = [], []
    for path in run.snapshot_files:
        snap = sphfw.io.read_snapshot(path)
        fluid = snap["kind"].values == FLUID
        times.append(float(snap.attrs["time"]))
        fronts.append(float(snap["x"].values[fluid, 0].max()))
    return np.array(times), np.array(fronts)


@pytest.mark.slow
def test_dam_break_front_follows_martin_and_moyce(tmp_path) -> None:  # type: ignore[no-untyped-def]
    L, g = 1.0, 9.81
    cfg = sphfw.load_config(CONFIGS / "dam_break_2d.yaml", ["scene.dx=0.05", "run.t_end=0.6", "output.every=0.01"])
    run = sphfw.open_run(sphfw.run(cfg, tmp_path / "run", progress=False).outdir)
    t, front = read_front(run)
    T_sph, Z_sph = t * np.sqrt(2 * g / L), front / L
    T_mm, Z_mm = np.loadtxt(DATA / "martin_moyce_1952_a2.25in.csv", delimiter=",", skiprows=3, unpack=True)
    window = (T_mm >= 0.8) & (T_mm <= 2.5)
    assert window.sum() >= 3
    deviation = np.interp(T_mm[window], T_sph, Z_sph) / Z_mm[window] - 1.0
    # Acceptance bound of the foundation issue: within 15 % of the measured front (measured at
    # this resolution: +4 % to +8 %; at dx = 0.02 m +9 % to +13 %). WCSPH runs
    # ahead of the experiment (no gate-opening time, no wall friction): PySPH +11 % at T = 2.44.
    assert np.abs(deviation).max() < 0.15, deviation
    # A scheme that does not let the column fall (e.g. a sign error in the pressure force)
    # leaves Z near 1; one without pressure would run away ahead; both fail the bound above.


@pytest.mark.slow
@pytest.mark.parametrize("config", ["hydrostatic_tank_2d.yaml", "hydrostatic_tank_3d.yaml"])
def test_hydrostatic_tank_pressure_profile(tmp_path, config: str) -> None:  # type: ignore[no-untyped-def]
    # Foundation issue (2D) and 3D issue, acceptance 3 (3D: the 2D issue's accuracy). At dx = 0.05
    # m to t = 1 s (2D: H = 1 m, 3.1 sqrt(H/g); 3D: H = 0.5 m, 4.4 sqrt(H/g)).
    rho0, g, dx = 1000.0, 9.81, 0.05
    cfg = sphfw.load_config(CONFIGS / config, [f"scene.dx={dx}", "run.t_end=1.0", "output.every=0.05"])
    fluid_box, tank = cfg.scene.fluid[0].box, cfg.scene.walls[0].inner
    H = fluid_box.upper[-1] - fluid_box.lower[-1]
    run = sphfw.open_run(sphfw.run(cfg, tmp_path / "run", progress=False).outdir)
    errors = []
    for index in range(-5, 0):  # the last quarter second: averages out the residual sloshing
        snap = run.snapshot(index)
        fluid = snap["kind"].values == FLUID
        x = snap["x"].values[fluid]
        p = snap["p"].values[fluid]
        inside = np.all(x > tank.lower, axis=1) & np.all(x[:, :-1] < tank.upper[:-1], axis=1)
        assert inside.all(), "fluid inside or beyond a wall"
        errors += [abs(p_mean / analytic - 1.0) for _, _, p_mean, analytic in hydrostatic_bands(x[:, -1], p, H, rho0, g, dx)]
    # Acceptance bound: layer-averaged pressure within 5 % of rho g (H - z). Measured: 3D 1.11 %
    # (the band under the top layer, t = 0.8 s; 4 bands of 250 particles, none leaked).
    assert max(errors) < 0.05, max(errors)
