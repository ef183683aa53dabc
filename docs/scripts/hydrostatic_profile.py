"""Pressure profile of a hydrostatic tank (2D or 3D) against rho0 g (H - z).

Runs ``configs/hydrostatic_tank_2d.yaml`` (or ``--config``; or reads a finished run folder given
with ``--run``) and, for the last five snapshots, averages the fluid pressure (kind == 0) over
bands of 2 dx in z, the last axis, from the bottom up to H - 2 dx (below the top layer of
particles), as ``tests/test_validation.py`` does (``sphfw_std.theory.measures.hydrostatic_bands``). Each
band's mean pressure is compared with rho0 g (H - z) averaged over the same particles. It also
prints the extent of the fluid (it must stay inside the surfaces of the tank's walls) and the
kinetic energy from the run's diagnostics, and plots the profile of the last snapshot and the
kinetic energy over time.

    python docs/scripts/hydrostatic_profile.py                 # run the config, then plot
    python docs/scripts/hydrostatic_profile.py --run OUT       # use an existing run folder
    python docs/scripts/hydrostatic_profile.py --config configs/hydrostatic_tank_3d.yaml \
        --out runs/hydrostatic_profile_3d --figure docs/figures/hydrostatic_profile_3d.png

Needs matplotlib (``pip install -e ".[plot]"`` or ``".[dev]"``).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import yaml
from report_run import run_or_reuse, save_figure
from sphfw_std.theory.measures import hydrostatic_bands

import sphfw

FLUID = 0
LAST = 5  # snapshots averaged over, as the test does


def scene(run_dir: Path) -> tuple[float, float, float, float, np.ndarray, np.ndarray]:
    """Fluid depth H (m), rho0 (kg/m^3), |g| (m/s^2), dx (m) and the tank's inner box (the
    walls' surfaces) from the run's resolved config."""
    cfg = yaml.safe_load((run_dir / "config.yaml").read_text(encoding="utf-8"))
    sc = cfg["scene"]
    box = sc["fluid"][0]["box"]
    depth = float(box["upper"][-1] - box["lower"][-1])
    g = math.sqrt(sum(float(c) ** 2 for c in sc["gravity"]))
    tank = sc["walls"][0]["inner"]
    return depth, float(sc["rho0"]), g, float(sc["dx"]), np.asarray(tank["lower"], float), np.asarray(tank["upper"], float)


def main() -> None:
    run_dir, args = run_or_reuse(__doc__.splitlines()[0], "hydrostatic_tank_2d.yaml", "hydrostatic_profile")

    depth, rho0, g, dx, tank_lower, tank_upper = scene(run_dir)
    run = sphfw.open_run(run_dir)
    files = run.snapshot_files
    if len(files) < LAST:
        raise SystemExit(f"{run_dir}: {len(files)} snapshots, need at least {LAST}")

    worst = (0.0, 0.0, 0.0)  # |relative error|, time, band centre
    x_min, x_max = np.full(len(tank_lower), math.inf), np.full(len(tank_lower), -math.inf)
    for index in range(-LAST, 0):
        snap = run.snapshot(index)
        fluid = snap["kind"].values == FLUID
        x = snap["x"].values[fluid]
        p = snap["p"].values[fluid]
        t = float(snap.attrs["time"])
        x_min, x_max = np.minimum(x_min, x.min(axis=0)), np.maximum(x_max, x.max(axis=0))
        rows = hydrostatic_bands(x[:, -1], p, depth, rho0, g, dx)
        for zc, _, p_mean, analytic in rows:
            err = abs(p_mean / analytic - 1.0)
            if err > worst[0]:
                worst = (err, t, zc)
    t_last, x_last, p_last = t, x, p

    diag = run.diagnostics
    time = diag["time"].values
    ke = diag["kinetic_energy"].values
    speed = diag["max_speed"].values

    print(f"H = {depth:g} m, rho0 = {rho0:g} kg/m^3, g = {g:g} m/s^2, dx = {dx:g} m; "
          f"{len(files)} snapshots to t = {t_last:.4g} s, {len(x_last)} fluid particles")
    print(f"layer-averaged pressure at t = {t_last:.4g} s, bands of 2 dx = {2 * dx:g} m below z = {depth - 2 * dx:g} m:")
    print(f"{'z (m)':>7} {'n':>4} {'p (Pa)':>9} {'rho0 g (H-z)':>13} {'rel. error':>11}")
    for zc, n, p_mean, analytic in hydrostatic_bands(x_last[:, -1], p_last, depth, rho0, g, dx):
        print(f"{zc:7.3f} {n:4d} {p_mean:9.1f} {analytic:13.1f} {100 * (p_mean / analytic - 1.0):+10.2f} %")
    print(f"max |relative error| over the last {LAST} snapshots: {100 * worst[0]:.2f} % "
          f"(t = {worst[1]:.4g} s, band at z = {worst[2]:.3f} m)")
    inside = np.all(x_min > tank_lower) and np.all(x_max[:-1] < tank_upper[:-1])
    print(f"fluid extent over the last {LAST} snapshots: from {np.round(x_min, 4).tolist()} to "
          f"{np.round(x_max, 4).tolist()} m ({'inside' if inside else 'NOT inside'} the walls' surfaces, "
          f"{tank_lower.tolist()} to {tank_upper[:-1].tolist()} and the open top)")
    print("kinetic energy of the fluid (J):")
    for t_ke in (0.0, 0.1, 0.5, 1.0, 1.5, 2.0):
        k = int(np.argmin(np.abs(time - t_ke)))
        print(f"  t = {time[k]:.4g} s: {ke[k]:.4g}")
    print(f"peak {ke.max():.4g} J at t = {time[int(np.argmax(ke))]:.4g} s; "
          f"max_speed at t = {time[-1]:.4g} s: {speed[-1]:.4g} m/s")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_p, ax_k) = plt.subplots(1, 2, figsize=(9.0, 4.0))
    z_line = np.array([0.0, depth])
    ax_p.plot(p_last / 1e3, x_last[:, -1], ".", ms=1.5, color="C0", label=f"fluid particles, t = {t_last:.3g} s")
    ax_p.plot(rho0 * g * (depth - z_line) / 1e3, z_line, "-", color="C3", lw=1.0, label=r"$\rho_0 g (H - z)$")
    ax_p.set_xlabel("p (kPa)")
    ax_p.set_ylabel("z (m)")
    ax_p.set_title("pressure")
    ax_p.grid(alpha=0.3)
    ax_p.legend(loc="upper right", fontsize=8)
    positive = ke > 0
    ax_k.semilogy(time[positive], ke[positive], "-", color="C0")
    ax_k.set_xlabel("t (s)")
    ax_k.set_ylabel("kinetic energy of the fluid (J)")
    ax_k.set_title("kinetic energy")
    ax_k.grid(alpha=0.3, which="both")
    fig.suptitle(f"{len(tank_lower)}D hydrostatic tank, dx = {dx:g} m ({run_dir.name})")
    save_figure(fig, args.figure)


if __name__ == "__main__":
    main()
