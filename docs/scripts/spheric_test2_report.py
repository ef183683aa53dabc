"""SPHERIC Test 2 (Kleefsman et al. 2005): the pressure at probes P1 and P3 on the obstacle's
face against the experiment.

Runs ``configs/dam_break_3d_obstacle.yaml`` (or reads a finished run folder given with ``--run``;
``--set`` overrides as ``sphfw run``), then prints for each probe the time of first impact (the
first time the pressure exceeds 0.2 rho g H, ``tests/spheric.py``), the peak pressure within
0.1 s after it and the time of the peak, for the run and the experiment, and plots both probes
against the measurements. At the shipped dx = 0.025 m (104,326 particles) to t = 1.2 s it took
23.6 minutes of stepping on 2 cores.

    python docs/scripts/spheric_test2_report.py
    python docs/scripts/spheric_test2_report.py --run runs/spheric_test2
"""
from __future__ import annotations

import sys

import numpy as np
import yaml
from report_run import ROOT, run_or_reuse, save_figure

import sphfw

sys.path.insert(0, str(ROOT / "tests"))
from spheric import DEPTH, GRAVITY, RHO0, first_impact, kleefsman

PROBES = ("P1", "P3")
PEAK_WINDOW = 0.1
"""s after the first impact in which the impact peak is taken."""


def impact(t: np.ndarray, p: np.ndarray) -> tuple[float, float, float]:
    """(first impact time, peak pressure within PEAK_WINDOW after it, time of that peak)."""
    start = first_impact(t, p)
    window = (t >= start) & (t <= start + PEAK_WINDOW)
    if not window.any():
        return start, float("nan"), float("nan")
    k = int(np.argmax(np.where(window, p, -np.inf)))
    return start, float(p[k]), float(t[k])


def main() -> None:
    run_dir, args = run_or_reuse(__doc__.splitlines()[0], "dam_break_3d_obstacle.yaml", "spheric_test2")
    run = sphfw.open_run(run_dir)
    diag = run.diagnostics
    t = diag["probe_time"].values
    wall = float(diag["wall_time"].values[-1])
    particles = int(run.snapshot(0)["kind"].size)
    print(f"{run_dir}: {particles:,} particles, {int(diag['step'].values[-1])} steps to t = {float(diag['time'].values[-1]):.3g} s "
          f"in {wall / 60:.1f} minutes of stepping")
    print("| probe | first impact (s): run | experiment | difference (s) | peak (kPa): run | experiment | "
          "peak at (s): run | experiment |")
    print("|---|---|---|---|---|---|---|---|")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(PROBES), 1, figsize=(7.0, 6.0), sharex=True)
    for ax, probe in zip(axes, PROBES):
        p = diag[f"probe_{probe}_p"].values
        t_exp, p_exp = kleefsman(probe)
        sim, exp = impact(t, p), impact(t_exp, p_exp)
        print(f"| {probe} | {sim[0]:.3f} | {exp[0]:.3f} | {sim[0] - exp[0]:+.3f} | {sim[1] / 1e3:.2f} | "
              f"{exp[1] / 1e3:.2f} | {sim[2]:.3f} | {exp[2]:.3f} |")
        scale = RHO0 * GRAVITY * DEPTH
        ax.plot(t, p / scale, "-", lw=0.8, label="sphfw")
        ax.plot(t_exp, p_exp / scale, "o-", ms=3, color="k", lw=0.6, label="Kleefsman et al. 2005 (digitised)")
        ax.set_ylabel(rf"{probe}: $p / \rho g H$")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("t (s)")
    axes[-1].set_xlim(0.0, float(t[-1]))
    dx = yaml.safe_load((run_dir / "config.yaml").read_text(encoding="utf-8"))["scene"]["dx"]
    fig.suptitle(f"SPHERIC Test 2: pressure on the obstacle, dx = {dx:g} m")
    save_figure(fig, args.figure)


if __name__ == "__main__":
    main()
