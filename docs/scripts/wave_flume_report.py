"""The wave flume (configs/wave_flume_2d.yaml): wave height, period and mean level at the gauges,
and the incident and reflected waves from the gauges G1 and G2 (Goda & Suzuki 1976).

Runs the flume (or reads a finished run folder given with ``--run``; ``--set`` overrides as
``sphfw run``), then analyses the whole periods from ``START`` (6 s) to the end: each gauge's
mean zero-down-crossing height and period against the paddle's, its crest against second-order
Stokes theory, its mean level against the still water's; G1 and G2 separated into the incident
and reflected first harmonic; the fluid's mass change. Plots the gauge records.

    python docs/scripts/wave_flume_report.py
    python docs/scripts/wave_flume_report.py --run runs/wave_flume
    python docs/scripts/wave_flume_report.py --set scene.dx=0.00625
"""
from __future__ import annotations

import sys

import numpy as np
from report_run import run_or_reuse, save_figure
from sphfw_std.theory import waves

import sphfw

START = 6.0
"""s: the waves have reached the gauges at full height and the reflection from the damping zone
has come back past them (the ramp ends at 2.4 s; the group velocity is 1.10 m/s)."""


def main() -> None:
    run_dir, args = run_or_reuse(__doc__.splitlines()[0], "wave_flume_2d.yaml", "wave_flume")
    run = sphfw.open_run(run_dir)
    cfg = sphfw.load_config(run_dir / "config.yaml")
    paddle = cfg.data["scene"]["walls"][1]["motion"]
    target, period, depth = paddle["height"], paddle["period"], paddle["depth"]
    diag = run.diagnostics
    t = diag["probe_time"].values
    gauges = {name: diag[f"probe_{name}_elevation"].values for name in ("G0", "G1", "G2")}
    x = {name: float(diag[f"probe_{name}_position"].values[0]) for name in gauges}  # the line's start
    end = float(t[-1])
    records = {name: waves.whole_periods(t, eta, period, START, end) for name, eta in gauges.items()}
    dt = period / 64
    wall = float(diag["wall_time"].values[-1])
    print(f"{run_dir}: {int(run.snapshot(0)['kind'].size):,} particles, {int(diag['step'].values[-1])} steps to "
          f"t = {end:.3g} s in {wall / 60:.1f} minutes of stepping; analysed {len(records['G1']) // 64} periods "
          f"from t = {START} s; target H = {target} m, T = {period} s, h = {depth} m")
    stokes = waves.stokes_second_order_elevation(0.0, 0.0, target, period, depth) / target
    print(f"crest / H of a second-order Stokes wave: {stokes:.3f}")
    print("| gauge | x (m) | H (m) | H / target | crest / H | T (s) | T / paddle's | mean level - h (m) | / h |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, eta in records.items():
        height, mean_t = waves.wave_height(eta), waves.mean_period(eta, dt)
        crest = float(waves.crest_elevations(eta).mean()) / height
        drift = float(eta.mean()) - depth
        print(f"| {name} | {x[name]:.2f} | {height:.4f} | {height / target:.3f} | {crest:.3f} | {mean_t:.4f} "
              f"| {mean_t / period:.4f} | {drift:+.5f} | {drift / depth:+.2%} |")
    split = waves.separate_incident_reflected(records["G1"], records["G2"], dt, x["G2"] - x["G1"], depth,
                                              band=(0.5 / period, 1.5 / period))
    print(f"G1-G2 separation: incident H = {2 * split.incident_amplitude:.4f} m "
          f"({2 * split.incident_amplitude / target:.3f} of the target), reflected H = "
          f"{2 * split.reflected_amplitude:.4f} m, reflection coefficient {split.reflection_coefficient:.3f}")
    mass = diag["mass"].values
    print(f"mass change: {(mass[-1] - mass[0]) / mass[0]:+.2e}; particles left the domain: "
          f"{int(diag['particles_outside'].values[-1]) if 'particles_outside' in diag else 0}")
    plot(t, gauges, depth, target, args.figure)


def plot(t: np.ndarray, gauges: dict[str, np.ndarray], depth: float, target: float, path) -> None:  # type: ignore[no-untyped-def]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(gauges), 1, figsize=(8.0, 6.0), sharex=True)
    for ax, (name, eta) in zip(axes, gauges.items(), strict=True):
        ax.plot(t, eta - depth, lw=0.8)
        for level in (-0.5 * target, 0.5 * target):
            ax.axhline(level, color="0.6", lw=0.6, ls="--")
        ax.set_ylabel(f"{name}: eta (m)")
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title("free-surface elevation at the gauges; dashed: +-H/2 of the target")
    save_figure(fig, path)


if __name__ == "__main__":
    sys.exit(main())
