"""Every installed integrator side by side: energy drift, largest stable Courant number, cost.

* ``energy``: an inviscid periodic sound wave (1D ideal gas, gamma = 1.4, rho = p = 1, 200
  particles, velocity amplitude 0.05 c, no viscosity, thermal energy equation, summation density)
  for 10^4 steps at each integrator's default Courant number (0.25; euler 0.075): the relative change of the total (kinetic plus internal) energy,
  which the semi-discrete SPH equations conserve exactly, so what drifts is the integrator's;
* ``cfl``: the dam break at dx = 0.04 m to t = 1 s, the Courant number bisected between 0.05 and
  2 (the ``cfl`` plugin's range) for the largest that runs without an instability stop (seven
  bisections: to 1/128 of the range);
* ``cost``: ``configs/taylor_green_2d.yaml`` (50 x 50) to t = 1 s at each integrator's default
  Courant number: particle-steps per second and the error of the decay rate of max|v|;
* ``energy_condition``: ``configs/noh_1d.yaml`` (a shock into cold gas) at Courant numbers 0.25,
  0.8 and 1.2, with and without the ``cfl`` plugin's energy condition: steps taken, how many the
  energy condition limited, and the L1 density error against Noh's solution.

Prints Markdown tables and draws the energy drift of each integrator. Runs go into
runs/integrator_report/. About 20 minutes on 2 cores; run nothing else meanwhile (the cost table
is a throughput comparison).

    python docs/scripts/integrator_report.py
    python docs/scripts/integrator_report.py --part energy
    python docs/scripts/integrator_report.py --part cfl --integrators leapfrog rk4
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
from report_run import ROOT, save_figure
from sphfw_std.theory.measures import noh_density_error

import sphfw
from sphfw.errors import InstabilityError
from sphfw.particles import FLUID
from sphfw.registry import get_registry

OUT = ROOT / "runs" / "integrator_report"
STEPS = 10_000


def sound_wave(integrator: str) -> dict:  # type: ignore[type-arg]
    c = math.sqrt(1.4)
    dt = 0.25 * 0.005 * 1.0 / c  # cfl h / c with h = dx (quintic spline)
    return {
        "scene": {"dimension": 1, "dx": 0.005, "rho0": 1.0,
                  "fluid": [{"box": {"lower": [0.0], "upper": [1.0]}, "pressure": 1.0}],
                  "domain": {"lower": [0.0], "upper": [1.0], "periodic": [True]}},
        "physics": {"kernel": {"name": "quintic_spline", "h_factor": 1.0}, "density": "summation",
                    "eos": {"name": "ideal_gas", "gamma": 1.4}, "energy": "thermal", "viscosity": "none",
                    "initial_condition": {"name": "sound_wave", "amplitude": 0.05 * c, "wavelength": 1.0},
                    "integrator": integrator},
        "run": {"t_end": STEPS * dt, "max_steps": STEPS, "progress": False},
        "output": {"every": STEPS * dt / 50},
    }


def energy_drift(integrator: str) -> tuple[np.ndarray, np.ndarray]:
    out = OUT / f"sound_{integrator}"
    sphfw.run(sphfw.config.resolve(sound_wave(integrator)), out, progress=False)
    diag = sphfw.open_run(out).diagnostics
    total = diag["total_energy"].values
    return diag["step"].values, total / total[0] - 1.0


def stable(integrator: str, cfl: float) -> bool:
    cfg = sphfw.load_config(ROOT / "configs" / "dam_break_2d.yaml", [
        "scene.dx=0.04", "run.t_end=1.0", "output.every=1.0", f"physics.integrator={integrator}",
        f"physics.timestep={{name: cfl, cfl: {cfl}}}"])
    try:
        sphfw.run(cfg, OUT / f"cfl_{integrator}_{cfl:.4f}", progress=False)
    except InstabilityError:
        return False
    return True


def largest_stable_cfl(integrator: str) -> tuple[float, float]:
    """(largest stable, smallest unstable) Courant number found by bisection."""
    lo, hi = 0.05, 2.0
    if stable(integrator, hi):
        return hi, math.inf
    if not stable(integrator, lo):
        return 0.0, lo
    for _ in range(7):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stable(integrator, mid) else (lo, mid)
    return lo, hi


def taylor_green(integrator: str) -> tuple[float, float]:
    """(particle-steps per second, relative error of the max|v| decay rate) at t = 1 s; the error
    is nan for a run that went unstable."""
    out = OUT / f"tg_{integrator}"
    cfg = sphfw.load_config(ROOT / "configs" / "taylor_green_2d.yaml", [
        "run.t_end=1.0", "output.every=0.05", f"physics.integrator={integrator}"])
    try:
        result = sphfw.run(cfg, out, progress=False)
    except InstabilityError as exc:
        print(f"{integrator}: {exc}", flush=True)
        return math.nan, math.nan
    diag = sphfw.open_run(out).diagnostics
    t, vmax = diag["time"].values, diag["max_speed"].values
    late = t > 0.2
    rate = np.polyfit(t[late], np.log(vmax[late]), 1)[0]
    return result.particles * result.steps / result.step_seconds, rate / (-8.0 * math.pi**2 / 100.0) - 1.0


def noh(cfl: float, energy_coefficient: float | None) -> tuple[int, float]:
    """(steps, L1 density error at t = 0.6)."""
    name = f"noh_{cfl}_{energy_coefficient}"
    condition = "null" if energy_coefficient is None else energy_coefficient
    cfg = sphfw.load_config(ROOT / "configs" / "noh_1d.yaml", [
        "output.every=0.6", f"physics.timestep={{name: cfl, cfl: {cfl}, energy_coefficient: {condition}}}"])
    result = sphfw.run(cfg, OUT / name, progress=False)
    data = sphfw.open_run(result.outdir)
    final = data.snapshot(-1)
    fluid = final["kind"].values == FLUID
    error = noh_density_error(final["x"].values[fluid, 0], final["rho"].values[fluid], 0.6, 5.0 / 3.0)
    return result.steps, error


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--part", choices=["energy", "cfl", "cost", "energy_condition", "all"], default="all")
    parser.add_argument("--figure", type=Path, default=ROOT / "docs" / "figures" / "integrator_energy.png")
    parser.add_argument("--integrators", nargs="*", help="only these (default: every installed one)")
    args = parser.parse_args()
    names = args.integrators or sorted(get_registry().names("integrator"))
    if args.part in ("energy", "all"):
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6.0, 4.0))
        print("| integrator | total energy change after 10^4 steps | largest over the run |")
        print("|---|---|---|")
        for name in names:
            steps, drift = energy_drift(name)
            print(f"| `{name}` | {100 * drift[-1]:+.4f} % | {100 * np.abs(drift).max():.4f} % |", flush=True)
            ax.plot(steps, 100 * drift, label=name)
        ax.set_xlabel("step")
        ax.set_ylabel("total energy change (%)")
        ax.set_yscale("symlog", linthresh=1e-4)
        ax.set_title("Inviscid periodic sound wave, 10^4 steps")
        ax.legend(fontsize=8)
        save_figure(fig, args.figure)
    if args.part in ("cfl", "all"):
        print("| integrator | largest stable CFL (dam break, dx = 0.04 m, t = 1 s) | first unstable |")
        print("|---|---|---|")
        for name in names:
            ok, bad = largest_stable_cfl(name)
            print(f"| `{name}` | {ok:.3f} | {bad:.3f} |", flush=True)
    if args.part in ("cost", "all"):
        print("| integrator | M particle-steps/s (Taylor–Green 50 x 50, t = 1 s) | decay-rate error |")
        print("|---|---|---|")
        for name in names:
            rate, error = taylor_green(name)
            print(f"| `{name}` | {rate / 1e6:.2f} | {100 * error:+.2f} % |", flush=True)
    if args.part in ("energy_condition", "all"):
        print("| CFL | energy condition | steps | L1 density error |")
        print("|---|---|---|---|")
        for cfl in (0.25, 0.8, 1.2):
            for coefficient in (None, 0.3):
                steps, error = noh(cfl, coefficient)
                print(f"| {cfl} | {coefficient or 'off'} | {steps} | {error:.4f} |", flush=True)


if __name__ == "__main__":
    main()
