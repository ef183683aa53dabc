"""Overtopping of the sea wall (configs/seawall_overtopping_2d.yaml): the volume of water that
passes the crest per wave period and the mean discharge, against EurOtop (2018) for that geometry.

Runs the scene (or reads a finished run folder given with ``--run``; ``--set`` overrides as
``sphfw run``), then reads the volume gauge behind the crest: the volume each wave period adds
(per metre of crest; the last period cut short by the end of the run), and the mean discharge q
from the first overtopping to the end, against EurOtop's mean-value formula for a smooth slope (eqs 5.10-5.11) with Hm0 = H and
Tm-1,0 = T of the paddle (``sphfw_std.theory.waves.eurotop_discharge_slope``). Plots the collected volume.

    python docs/scripts/overtopping_report.py
    python docs/scripts/overtopping_report.py --run runs/seawall_overtopping
"""
from __future__ import annotations

import sys

import numpy as np
from report_run import run_or_reuse, save_figure
from sphfw_std.theory import waves

import sphfw


def sea_wall(cfg: sphfw.config.ResolvedConfig) -> tuple[float, float]:
    """(tan of the seaward slope, crest height) of the config's polygon wall: its first edge runs
    from the toe up to the crest's seaward edge."""
    polygon = np.asarray(next(w["polygon"] for w in cfg.data["scene"]["walls"] if w.get("polygon")), dtype=float)
    toe, crest = polygon[0], polygon[1]
    return float((crest[1] - toe[1]) / (crest[0] - toe[0])), float(crest[1])


def main() -> None:
    run_dir, args = run_or_reuse(__doc__.splitlines()[0], "seawall_overtopping_2d.yaml", "seawall_overtopping")
    run = sphfw.open_run(run_dir)
    cfg = sphfw.load_config(run_dir / "config.yaml")
    paddle = next(w["motion"] for w in cfg.data["scene"]["walls"] if w.get("motion"))
    height, period, depth = paddle["height"], paddle["period"], paddle["depth"]
    slope, crest = sea_wall(cfg)
    freeboard = crest - depth
    diag = run.diagnostics
    t, volume = diag["probe_time"].values, diag["probe_overtopped_volume"].values
    wall = float(diag["wall_time"].values[-1])
    print(f"{run_dir}: {int(run.snapshot(0)['kind'].size):,} particles, {int(diag['step'].values[-1])} steps to "
          f"t = {float(t[-1]):.3g} s in {wall / 60:.1f} minutes of stepping")
    print(f"H = {height} m, T = {period} s, h = {depth} m, slope 1:{1 / slope:.3g}, Rc = {freeboard:.3g} m "
          f"(Rc/H = {freeboard / height:.2f}), xi = {slope / np.sqrt(2 * np.pi * height / (9.81 * period**2)):.2f}")
    first = np.flatnonzero(volume > 0.0)
    if first.size == 0:
        print("no water passed the crest")
        return
    start = float(t[first[0] - 1]) if first[0] > 0 else float(t[0])  # the last sample before any water passed
    edges = np.append(start + period * np.arange(int((t[-1] - start) / period) + 1), t[-1])
    edges = np.unique(edges)
    collected = np.interp(edges, t, volume)
    per_wave = np.diff(collected)
    print("| period | from t (s) | to t (s) | overtopped volume (m^3 per m) | (l per m) |")
    print("|---|---|---|---|---|")
    for n, v in enumerate(per_wave):
        print(f"| {n + 1} | {edges[n]:.2f} | {edges[n + 1]:.2f} | {v:.3e} | {1000 * v:.2f} |")
    measured = (collected[-1] - collected[0]) / (edges[-1] - edges[0])
    eurotop = float(waves.eurotop_discharge_slope(height, period, slope, freeboard))
    print(f"mean discharge from t = {start:.2f} s (the first overtopping) to the end, {edges[-1] - start:.2f} s: "
          f"q = {measured:.3e} m^3/s per m ({1000 * measured:.3f} l/s per m); EurOtop 2018 eqs 5.10-5.11 (mean "
          f"value): {eurotop:.3e} ({1000 * eurotop:.3f} l/s per m); ratio {measured / eurotop:.2f}")
    mass = diag["mass"].values
    print(f"mass change: {(mass[-1] - mass[0]) / mass[0]:+.2e}")
    plot(t, volume, edges, args.figure)


def plot(t: np.ndarray, volume: np.ndarray, edges: np.ndarray, path) -> None:  # type: ignore[no-untyped-def]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.0, 3.5))
    ax.plot(t, 1000 * volume)
    for edge in edges:
        ax.axvline(edge, color="0.8", lw=0.5)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("overtopped volume (l per m)")
    ax.set_title("water collected behind the sea wall; grey: wave periods", fontsize=10)
    save_figure(fig, path)


if __name__ == "__main__":
    sys.exit(main())
