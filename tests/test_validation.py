"""Coarse versions of the shipped scenes against analytic and published results.

The full-resolution versions are run by docs/scripts (see docs/validation.md).
"""
from __future__ import annotations

import numpy as np
import pytest
from conftest import CONFIGS, DATA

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
def test_hydrostatic_tank_pressure_profile(tmp_path) -> None:  # type: ignore[no-untyped-def]
    H, rho0, g, dx = 1.0, 1000.0, 9.81, 0.05
    cfg = sphfw.load_config(CONFIGS / "hydrostatic_tank_2d.yaml", [f"scene.dx={dx}", "run.t_end=1.0", "output.every=0.05"])
    run = sphfw.open_run(sphfw.run(cfg, tmp_path / "run", progress=False).outdir)
    errors = []
    for index in range(-5, 0):  # the last quarter second: averages out the residual sloshing
        snap = run.snapshot(index)
        fluid = snap["kind"].values == FLUID
        x = snap["x"].values[fluid]
        p = snap["p"].values[fluid]
        assert x[:, 0].min() > 0.0 and x[:, 0].max() < 1.0 and x[:, 1].min() > 0.0, "fluid inside or beyond a wall"
        bands = np.arange(0.0, H - 2 * dx, 2 * dx)  # below the top layer of particles
        for lo in bands:
            sel = (x[:, 1] >= lo) & (x[:, 1] < lo + 2 * dx)
            analytic = rho0 * g * (H - x[sel, 1])
            errors.append(abs(p[sel].mean() / analytic.mean() - 1.0))
    # Acceptance bound: layer-averaged pressure within 5 % of rho g (H - z).
    assert max(errors) < 0.05, max(errors)
