"""The lock exchange (configs/gravity_current_2d.yaml) against Benjamin's (1968) front speed
U = 0.5 sqrt(g' H), the energy-conserving full-depth value that Shin, Dalziel & Linden (2004)
confirm: the heavy front (the foremost salt-water particle in the lower half of the depth, the
third from the front so that one stray particle does not set it) and the light front (the
foremost fresh-water particle in the upper half) at each snapshot, their speeds from straight-line
fits over 0.5 s <= t <= 2 s (after the release's acceleration, before the fronts near the end
walls), and the interface drawn at three times. About 7 minutes on 2 cores.

    python docs/scripts/lock_exchange_report.py                 # runs the config into runs/lock_exchange_report
    python docs/scripts/lock_exchange_report.py --run OUTDIR    # or reads a finished run folder
"""
from __future__ import annotations

import numpy as np
from report_run import run_or_reuse, save_figure
from sphfw_std.theory.measures import (
    STANDARD_GRAVITY,
    benjamin_front_speed,
    lock_exchange_fronts,
)

import sphfw

FIT_WINDOW = (0.5, 2.0)
SALT = 1
"""Material index of the salt water (the first of scene.materials)."""


def fronts(snap, lock: float, depth: float) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    """How far the heavy front (right of the lock, low) and the light front (left, high) have run."""
    fluid = snap["kind"].values == 0
    return lock_exchange_fronts(snap["x"].values[fluid], snap["material"].values[fluid], lock, depth, SALT)


def main() -> None:
    outdir, args = run_or_reuse(__doc__.splitlines()[0], "gravity_current_2d.yaml", "lock_exchange_report")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = sphfw.open_run(outdir)
    cfg = sphfw.load_config(outdir / "config.yaml")
    scene = cfg.scene
    lock = scene.fluid[0].box.upper[0]
    depth = scene.fluid[0].box.upper[1]
    reduced_gravity = STANDARD_GRAVITY * (scene.materials["salt"].rho0 - scene.rho0) / scene.rho0
    speed = benjamin_front_speed(reduced_gravity, depth)
    times = np.asarray(data.times, dtype=float)
    runs = np.array([fronts(data.snapshot(n), lock, depth) for n in range(len(times))])
    window = (times >= FIT_WINDOW[0] - 1e-9) & (times <= FIT_WINDOW[1] + 1e-9)
    heavy_speed = np.polyfit(times[window], runs[window, 0], 1)[0]
    light_speed = np.polyfit(times[window], runs[window, 1], 1)[0]
    print(f"dx = {scene.dx} m ({depth / scene.dx:.0f} particles over the depth), U = 0.5 sqrt(g' H) = {speed:.4f} m/s")
    print("| front | speed (m/s) | speed / U − 1 |")
    print("|---|---:|---:|")
    for name, value in (("heavy (floor)", heavy_speed), ("light (lid)", light_speed)):
        print(f"| {name} | {value:.4f} | {value / speed - 1:+.1%} |")
    fig, axes = plt.subplots(4, 1, figsize=(9, 8), gridspec_kw={"height_ratios": [2, 1, 1, 1]})
    axes[0].plot(times, runs[:, 0], "o-", label="heavy front")
    axes[0].plot(times, runs[:, 1], "s-", label="light front")
    axes[0].plot(times, speed * times, "k--", label="U t, U = 0.5 sqrt(g' H)")
    axes[0].axvspan(*FIT_WINDOW, color="0.9", label="fit window")
    axes[0].set(xlabel="t (s)", ylabel="distance from the lock (m)")
    axes[0].legend(fontsize="small")
    for ax, t in zip(axes[1:], (0.5, 1.0, 2.0)):
        snap = data.snapshot(int(np.argmin(np.abs(times - t))))
        fluid = snap["kind"].values == 0
        x = snap["x"].values[fluid]
        ax.scatter(x[:, 0], x[:, 1], c=snap["material"].values[fluid], s=0.5, cmap="coolwarm")
        ax.set(aspect="equal", title=f"t = {t:g} s", xticks=[], yticks=[])
    save_figure(fig, args.figure)


if __name__ == "__main__":
    main()
