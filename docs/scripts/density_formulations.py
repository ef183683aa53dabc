"""Summation, normalised summation and continuity density on the 2D dam break.

Runs ``configs/dam_break_2d.yaml`` three times, with ``physics.density`` set to ``summation``,
``normalised_summation`` and ``continuity`` (everything else as in the config: dx = 0.02 m,
t_end = 0.8 s). Both summation variants also get ``physics.eos.pressure_floor=0``: their
truncated kernel sum at the free surface gives densities below rho0, which the EOS would turn into
tension (see the user guide). Each run goes to ``runs/density_formulations/<density>``.

It then plots

- ``docs/figures/density_formulations_pressure.png``: the particles of each run coloured by
  pressure at the snapshot nearest t = 0.3 s, one panel per formulation, same colour scale;
- ``docs/figures/density_formulations_front.png``: the surge front Z = x_front / L against
  T = t sqrt(2 g / L), with the Martin & Moyce and Koshizuka & Oka data (front, scales and data
  files from ``dam_break_front.py``),

and prints a markdown table: steps, wall time of the stepping (last ``wall_time`` of
diagnostics.nc), the relative front error against Martin & Moyce at their data points in
0 < T <= 2.5 (SPH front interpolated linearly at the data times; mean of |error| and, as
docs/validation.md reports it, the largest |error|), and the pressure noise near the floor at
t = 0.3 s: the fluid particles with centres in dx <= z < 2 dx (the second particle row above the
floor) and 0.1 <= x <= 1.0 m, as the standard deviation of p and of p minus a least-squares
quadratic in x (the smooth pressure gradient along the floor taken out).

    python docs/scripts/density_formulations.py            # run the three configs, then plot
    python docs/scripts/density_formulations.py --reuse    # read the three finished run folders

Needs matplotlib (``pip install -e ".[plot]"`` or ``".[dev]"``).
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np
import yaml
from dam_break_front import (
    KOSHIZUKA_OKA,
    MARTIN_MOYCE,
    front,
    read_csv,
    scales,
    style_front_axes,
)
from report_run import ROOT, run_or_reuse, save_figure

import sphfw
from sphfw.registry import get_registry

FLUID = 0
FLOOR = "physics.eos.pressure_floor=0"
FORMULATIONS = {  # density plugin: extra overrides; those not installed are skipped
    name: extra for name, extra in {"summation": [FLOOR], "normalised_summation": [FLOOR], "continuity": []}.items()
    if name in get_registry().names("density")
}
OUT = ROOT / "runs" / "density_formulations"
FIGURES = ROOT / "docs" / "figures"
T_SNAPSHOT = 0.3  # s
T_MAX_ERROR = 2.5  # Martin & Moyce points with 0 < T <= 2.5 enter the front error
LINE_X = (0.1, 1.0)  # m: x range of the near-floor line of particles


def run_all(reuse: bool) -> dict[str, Path]:
    """Run (or, with ``reuse``, read) each formulation through ``run_or_reuse``; returns the folders."""
    folders = {}
    argv = sys.argv
    try:
        for name, extra in FORMULATIONS.items():
            out = OUT / name
            if reuse:
                sys.argv = [argv[0], "--run", str(out)]
            else:
                sys.argv = [argv[0], "--out", str(out), "--set", f"physics.density={name}"]
                for item in extra:
                    sys.argv += ["--set", item]
            print(f"{name}: {' '.join(sys.argv[1:])}", flush=True)
            try:
                folders[name], _ = run_or_reuse(__doc__.splitlines()[0], "dam_break_2d.yaml", "density_formulations")
            except Exception as exc:  # report the failure and carry on with the others
                print(f"{name}: FAILED: {type(exc).__name__}: {exc}", flush=True)
    finally:
        sys.argv = argv
    return folders


def dx_of(run_dir: Path) -> float:
    cfg = yaml.safe_load((run_dir / "config.yaml").read_text(encoding="utf-8"))
    return float(cfg["scene"]["dx"])


def snapshot_near(run_dir: Path, t: float):  # type: ignore[no-untyped-def]
    run = sphfw.open_run(run_dir)
    k = int(np.argmin(np.abs(run.times - t)))
    return run.snapshot(k)


def front_error(T: np.ndarray, Z: np.ndarray, mm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Martin & Moyce points in 0 < T <= 2.5 (and within the run) and (Z_sph - Z_MM) / Z_MM at them."""
    use = (mm[:, 0] > 0.0) & (mm[:, 0] <= T_MAX_ERROR) & (mm[:, 0] <= T[-1])
    pts = mm[use]
    return pts, (np.interp(pts[:, 0], T, Z) - pts[:, 1]) / pts[:, 1]


def floor_line(snap, dx: float) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    """x and p of the fluid particles with dx <= z < 2 dx and x in LINE_X, sorted by x."""
    x = snap["x"].values
    sel = ((snap["kind"].values == FLUID) & (x[:, 1] >= dx) & (x[:, 1] < 2 * dx)
           & (x[:, 0] >= LINE_X[0]) & (x[:, 0] <= LINE_X[1]))
    order = np.argsort(x[sel, 0])
    return x[sel, 0][order], snap["p"].values[sel][order]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reuse", action="store_true", help="read runs/density_formulations/* instead of running")
    args = parser.parse_args()
    folders = run_all(args.reuse)
    if not folders:
        raise SystemExit("no run finished")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    mm = read_csv(MARTIN_MOYCE)
    ko = read_csv(KOSHIZUKA_OKA)
    snaps = {name: snapshot_near(d, T_SNAPSHOT) for name, d in folders.items()}
    fluid_p = np.concatenate([s["p"].values[s["kind"].values == FLUID] for s in snaps.values()])
    vmin = 1000.0 * math.floor(min(0.0, float(np.percentile(fluid_p, 0.5))) / 1000.0)
    vmax = 1000.0 * math.ceil(float(np.percentile(fluid_p, 99.5)) / 1000.0)

    # pressure field at t ~ 0.3 s
    n = len(snaps)
    fig, axes = plt.subplots(1, n, figsize=(5.0 * n + 1.2, 4.4), sharex=True, sharey=True, squeeze=False,
                             layout="constrained")
    sc = None
    for ax, (name, snap) in zip(axes[0], snaps.items()):
        x, kind, p = snap["x"].values, snap["kind"].values, snap["p"].values
        dx = dx_of(folders[name])
        ax.set_xlim(-0.1, 4.1)
        ax.set_ylim(-0.1, 3.05)
        ax.set_aspect("equal")
        # marker area so that a particle covers about dx on the page
        width_pt = 72.0 * fig.get_figwidth() / (n + 0.25)
        size = (0.9 * dx * width_pt / 4.2) ** 2
        wall = kind != FLUID
        ax.scatter(x[wall, 0], x[wall, 1], s=size, c="0.6", marker="s", linewidths=0)
        f = ~wall
        sc = ax.scatter(x[f, 0], x[f, 1], s=size, c=p[f], cmap="viridis", vmin=vmin, vmax=vmax, linewidths=0)
        floor = " (pressure_floor 0)" if FLOOR in FORMULATIONS[name] else ""
        ax.set_title(f"{name}{floor}, t = {float(snap.attrs['time']):.2f} s", fontsize=10)
        ax.set_xlabel("x (m)")
    axes[0][0].set_ylabel("z (m)")
    cb = fig.colorbar(sc, ax=axes[0].tolist(), shrink=0.8, extend="both")
    cb.set_label("pressure p (Pa)")
    save_figure(fig, FIGURES / "density_formulations_pressure.png", dpi=150, tight=False)
    plt.close(fig)
    print(f"colour scale {vmin:g} to {vmax:g} Pa")

    # surge front
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    rows = []
    for k, (name, d) in enumerate(folders.items()):
        width, g = scales(d)
        t, x_front = front(d)
        T = t * math.sqrt(2.0 * g / width)
        Z = x_front / width
        ax.plot(T, Z, "-", color=f"C{k}", label=name)
        pts, err = front_error(T, Z, mm)
        diag = sphfw.open_run(d).diagnostics
        snap = snaps[name]
        xs, ps = floor_line(snap, dx_of(d))
        resid = ps - np.polyval(np.polyfit(xs, ps, 2), xs)
        rho_f = snap["rho"].values[snap["kind"].values == FLUID]
        rows.append(dict(name=name, steps=int(diag["step"].values[-1]), t_end=float(diag["time"].values[-1]),
                         wall=float(diag["wall_time"].values[-1]), mean_err=float(np.mean(np.abs(err))),
                         max_err=float(np.max(np.abs(err))), err=err, pts=pts, n_line=len(xs),
                         p_std=float(ps.std()), p_resid=float(resid.std()), p_mean=float(ps.mean()),
                         rho_min=float(rho_f.min()), rho_mean=float(rho_f.mean()),
                         outside=int(diag["particles_outside"].values[-1]),
                         mass=(float(diag["mass"].values[0]), float(diag["mass"].values[-1])),
                         t_snap=float(snap.attrs["time"]), end_front=(float(T[-1]), float(Z[-1]))))
    ax.plot(mm[:, 0], mm[:, 1], "o", color="k", label="Martin & Moyce 1952 (a = 2.25 in)")
    ax.plot(ko[:, 0], ko[:, 1], "s", color="0.4", mfc="none", label="Koshizuka & Oka 1996")
    ax.axvspan(0.0, T_MAX_ERROR, color="0.92", zorder=0, label=f"error taken at M&M points, T ≤ {T_MAX_ERROR}")
    style_front_axes(ax, "2D dam break: surge front by density formulation")
    save_figure(fig, FIGURES / "density_formulations_front.png")
    plt.close(fig)

    pts = rows[0]["pts"]
    print(f"\nMartin & Moyce points used for the front error: T = {', '.join(f'{v:.3f}' for v in pts[:, 0])}")
    print(f"near-floor line at t = {rows[0]['t_snap']:.2f} s: fluid with dx <= z < 2 dx, "
          f"{LINE_X[0]} <= x <= {LINE_X[1]} m\n")
    print("| density | pressure floor | steps | wall time (s) | mean \\|front error\\| vs M&M, T ≤ 2.5 "
          "| largest \\|front error\\| | particles on the line | std p on the line (Pa) "
          "| std of p − quadratic fit (Pa) |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        floor = "0" if FLOOR in FORMULATIONS[r["name"]] else "none"
        print(f"| `{r['name']}` | {floor} | {r['steps']:,} | {r['wall']:.1f} | {100 * r['mean_err']:.1f} % "
              f"| {100 * r['max_err']:.1f} % | {r['n_line']} | {r['p_std']:.0f} | {r['p_resid']:.0f} |")
    print()
    for r in rows:
        errs = ", ".join(f"{100 * e:+.1f} %" for e in r["err"])
        print(f"{r['name']}: run to t = {r['t_end']:.4g} s; front errors {errs}; front at the end T = "
              f"{r['end_front'][0]:.2f}, Z = {r['end_front'][1]:.2f}; mean p on the line {r['p_mean']:.0f} Pa; "
              f"fluid rho at t = {r['t_snap']:.2f} s: min {r['rho_min']:.1f}, mean {r['rho_mean']:.2f} kg/m^3; "
              f"mass {r['mass'][0]:.6g} -> {r['mass'][1]:.6g} kg; particles outside at the end {r['outside']}")


if __name__ == "__main__":
    main()
