"""Helpers for tests: stepping a scene in process, and checking what a run left in its folder."""
from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
from click.testing import CliRunner
from conftest import CONFIGS, small_tank
from sphfw_std.theory.riemann import solution

import sphfw
from sphfw.config import ResolvedConfig, resolve
from sphfw.io import read_snapshot
from sphfw.neighbours import all_pairs
from sphfw.particles import FLUID
from sphfw.simulation import Simulation


def simulation(data: dict[str, Any]) -> Simulation:
    cfg: ResolvedConfig = resolve(data, source="test")
    return Simulation.from_config(cfg)


def free_block(dx: float, **physics: Any) -> Simulation:
    """conftest's small tank without its walls and gravity: a free block of fluid, its surface all
    round (the caller disorders it as its test needs)."""
    data = small_tank(dx=dx, **physics)
    data["scene"]["walls"] = []
    data["scene"]["gravity"] = None
    return simulation(data)


def block_in_tension(correction: str, dx: float = 0.05) -> dict[str, Any]:
    """A periodic unit block of fluid at rest under uniform tension: linear EOS, c0 = 10 m/s and
    background pressure -5000 Pa, i.e. p = -0.05 rho0 c0^2 (the tensile instability's scene,
    Monaghan 2000), with the tensile ``correction`` plugin."""
    return {
        "scene": {"dimension": 2, "dx": dx, "gravity": None,
                  "fluid": [{"box": {"lower": [0.0, 0.0], "upper": [1.0, 1.0]}}],
                  "domain": {"lower": [0.0, 0.0], "upper": [1.0, 1.0], "periodic": [True, True]}},
        "physics": {"density": "continuity", "eos": {"name": "linear", "c0": 10.0, "background_pressure": -5000.0},
                    "tensile_correction": correction},
        "run": {"t_end": 10.0, "progress": False},
        "output": {"every": 10.0},
    }


def shake(sim: Simulation, fraction: float, seed: int) -> None:
    """Move every fluid particle by a uniform random amount of up to ``fraction`` dx along each
    axis, and rebuild the neighbour list and rates for the new positions."""
    f = sim.state.fields
    fluid = f["kind"] == FLUID
    f["x"][fluid] += np.random.default_rng(seed).uniform(-fraction, fraction, f["x"][fluid].shape) * sim.ctx.dx
    sim.evaluate.neighbours = None
    sim.refresh()


def sound_wave(integrator: str, steps: int, amplitude: float = 0.05, outputs: int = 1) -> dict[str, Any]:
    """An inviscid periodic sound wave in a 1D ideal gas (gamma = 1.4, rho = p = 1, 100
    particles, velocity amplitude ``amplitude`` c, thermal energy equation) for ``steps`` steps,
    written ``outputs`` times along the way. Its semi-discrete equations conserve kinetic plus
    internal energy exactly, so what drifts is the time integration's."""
    c = np.sqrt(1.4)
    dt = 0.25 * 0.01 / c  # below the acoustic limit cfl h / c: every step is taken at the CFL dt
    return {
        "scene": {"dimension": 1, "dx": 0.01, "rho0": 1.0,
                  "fluid": [{"box": {"lower": [0.0], "upper": [1.0]}, "pressure": 1.0}],
                  "domain": {"lower": [0.0], "upper": [1.0], "periodic": [True]}},
        "physics": {"kernel": {"name": "quintic_spline", "h_factor": 1.0}, "density": "summation",
                    "eos": {"name": "ideal_gas", "gamma": 1.4}, "energy": "thermal", "viscosity": "none",
                    "initial_condition": {"name": "sound_wave", "amplitude": amplitude * c},
                    "integrator": integrator},
        "run": {"t_end": 2 * steps * dt, "max_steps": steps, "progress": False},
        "output": {"every": 1.0 if outputs == 1 else steps * dt / outputs},
    }


def run_steps(sim: Simulation, steps: int) -> Simulation:
    for _ in range(steps):
        sim.advance()
    return sim


def momentum_drift(sim: Simulation, steps: int = 40, seed: int = 3) -> tuple[np.ndarray, float]:
    """Give every particle a random velocity (normal, 0.5 m/s), run ``steps`` steps and return the
    change of the total momentum and the scale sum m |v| it is to be compared with."""
    f = sim.state.fields
    f["v"][:] = np.random.default_rng(seed).normal(scale=0.5, size=f["v"].shape)
    sim.refresh()
    start = (f["m"][:, None] * f["v"]).sum(axis=0)
    scale = float((f["m"][:, None] * np.abs(f["v"])).sum())
    run_steps(sim, steps)
    return (f["m"][:, None] * f["v"]).sum(axis=0) - start, scale  # the arrays are re-sorted in place


def kernel_matrix(sim) -> np.ndarray:  # type: ignore[no-untyped-def]
    """W_ij (self included) from dense numpy distances and the kernel's shape function."""
    f = sim.state.fields
    kernel = sim.cfg.plugins["kernel"]
    x, h = f["x"], float(f["h"][0])
    dim = x.shape[1]
    pairs = all_pairs(x, kernel.support * h)
    w = np.zeros((len(x), len(x)))
    q = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1) / h
    sigma = kernel.normalisation(dim) / h**dim
    w[pairs[:, 0], pairs[:, 1]] = sigma * np.array([kernel.shape(qq, dim) for qq in q])
    np.fill_diagonal(w, sigma * kernel.shape(0.0, dim))
    return w


def kernel_gradients(sim, i: int) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    """(mask of i's neighbours, grad_i W_ij for each) from dense numpy distances and the kernel's
    shape derivative, in 2D, with i's own smoothing length (no periodic images)."""
    f = sim.state.fields
    kernel = sim.cfg.plugins["kernel"]
    h = float(f["h"][i])
    xij = f["x"][i] - f["x"]
    r = np.linalg.norm(xij, axis=1)
    near = (r > 0) & (r < kernel.support * h)
    factor = np.array([kernel.dshape(q, 2) for q in r[near] / h]) * kernel.normalisation(2) / h**3 / r[near]
    return near, factor[:, None] * xij[near]


def hydrostatic_tank_run(outdir: Any, overrides: list[str], dx: float = 0.05) -> tuple[int, list[tuple[float, float]], float]:
    """The shipped hydrostatic tank at ``dx`` to t = 5 sqrt(H/g) with ``overrides``: the largest
    leaked count of any output; (height, p / rho0 g (H - z)) for the mean pressure in bands one dx
    either side of the bottom row and of mid-depth, in each of the last three snapshots; and the
    lowest fluid particle's height in them."""
    height, rho0, g = 1.0, 1000.0, 9.81
    t_end = 5.0 * np.sqrt(height / g)
    cfg = sphfw.load_config(CONFIGS / "hydrostatic_tank_2d.yaml", [
        f"scene.dx={dx}", f"run.t_end={t_end}", f"output.every={t_end / 10}", *overrides])
    run = sphfw.open_run(sphfw.run(cfg, outdir, progress=False).outdir)
    ratios, lowest = [], np.inf
    for index in range(-3, 0):
        snap = run.snapshot(index)
        fluid = snap["kind"].values == 0
        x, p = snap["x"].values[fluid], snap["p"].values[fluid]
        lowest = min(lowest, float(x[:, 1].min()))
        for level in (dx, 0.5 * height):
            band = np.abs(x[:, 1] - level) < dx
            ratios.append((level, float(p[band].mean() / (rho0 * g * (height - x[band, 1])).mean())))
    return int(run.diagnostics["leaked_particles"].max()), ratios, lowest


def assert_kept(outdir: Path) -> None:
    """After an instability stop: the snapshots before it are readable and finite, and the
    failing state is dumped."""
    snapshots = sorted((outdir / "snapshots").glob("snap_*.h5"))
    assert snapshots, "no snapshot kept"
    last = read_snapshot(snapshots[-1])
    assert np.isfinite(last["x"].values).all() and np.isfinite(last["v"].values).all()
    assert (outdir / "failure_state.h5").exists()


def assert_finite_output(outdir: Path) -> None:
    """Every value of every snapshot a finished run wrote is finite."""
    snapshots = sorted((outdir / "snapshots").glob("snap_*.h5"))
    assert snapshots, "no snapshot written"
    for path in snapshots:
        snap = read_snapshot(path)
        for name, values in snap.data_vars.items():
            if values.dtype.kind == "f":
                assert np.isfinite(values.values).all(), (path.name, name)


def cli_runner() -> CliRunner:
    """click's test runner with stderr kept apart from stdout (click < 8.2 mixes them unless told)."""
    try:
        return CliRunner(mix_stderr=False)  # type: ignore[call-arg]
    except TypeError:  # click >= 8.2 always keeps them apart and has no such argument
        return CliRunner()


class FailingWrites:
    """``open`` for sphfw.io whose writes fail with ``error`` (errno.ENOSPC: a full disk) from the
    ``fail_at``-th file whose name contains ``part`` on, after writing half of the bytes, as a
    disk that fills up mid-write."""

    def __init__(self, error: int, part: str, fail_at: int) -> None:
        self.error, self.part, self.fail_at, self.count = error, part, fail_at, 0

    def __call__(self, path: Any, mode: str = "r", *args: Any, **kwargs: Any) -> Any:
        handle = open(path, mode, *args, **kwargs)  # noqa: SIM115 - the caller closes it
        if "w" in mode and self.part in str(path):
            self.count += 1
            if self.count >= self.fail_at:
                real_write = handle.write

                def write(data: Any) -> int:
                    real_write(bytes(data[: len(data) // 2]))
                    raise OSError(self.error, os.strerror(self.error))

                handle.write = write
        return handle


def shock_tube_l1(sim: Simulation, t: float, x0: float, left: tuple[float, float, float],
                  right: tuple[float, float, float], gamma: float, u_star: float,
                  window: tuple[float, float] = (0.1, 0.9)) -> dict[str, float]:
    """Mean absolute errors of a 1D shock tube against the exact Riemann solution (Toro 1999,
    ch. 4) over the particles in ``window`` (as PySPH's shock-tube examples report them):
    density and pressure relative to the left state's, velocity to the contact speed u*."""
    f = sim.state.fields
    x = f["x"][:, 0]
    inside = (x >= window[0]) & (x <= window[1])
    rho, u, p = solution(x[inside], t, x0, left, right, gamma)
    return {
        "density": float(np.abs(f["rho"][inside] - rho).mean() / left[0]),
        "velocity": float(np.abs(f["v"][inside, 0] - u).mean() / u_star),
        "pressure": float(np.abs(f["p"][inside] - p).mean() / left[2]),
    }
