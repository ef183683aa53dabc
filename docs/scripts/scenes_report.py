"""The review's free-surface scenes against theory, at the shipped resolutions.

* ``configs/drop_impact_2d.yaml``: the wetted half-width of the drop on the floor against Wagner's
  c = 2 sqrt(R U t) and the geometric sqrt(2 R U t);
* ``configs/discharge_into_basin_2d.yaml``: the bore front against Stoker's x = x0 + S t.

Prints both as Markdown tables and plots them side by side. Runs go into runs/scenes_report/
(``--reuse`` reads them). About 5 minutes on 2 cores.

    python docs/scripts/scenes_report.py
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from report_run import ROOT, save_figure
from sphfw_std.theory.measures import stoker_bore, surface_front, wetted_half_width

import sphfw

OUT = ROOT / "runs" / "scenes_report"
FLUID = 0
DROP_RADIUS, DROP_SPEED = 0.1, 2.0
RESERVOIR, BASIN, DAM = 0.25, 0.05, 0.5


def run(config: str, reuse: bool) -> tuple[sphfw.api.RunData, float]:  # type: ignore[name-defined]
    out = OUT / Path(config).stem
    if not reuse:
        result = sphfw.run(sphfw.load_config(ROOT / "configs" / config), out, progress=False)
        print(f"{config}: {result.steps} steps, {result.particles} particles, {result.step_seconds:.0f} s", flush=True)
    data = sphfw.open_run(out)
    return data, float(sphfw.load_config(out / "config.yaml").scene.dx)


def fluid_positions(data, n: int) -> np.ndarray:  # type: ignore[no-untyped-def]
    snap = data.snapshot(n)
    return snap["x"].values[snap["kind"].values == FLUID]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reuse", action="store_true")
    parser.add_argument("--figure", type=Path, default=ROOT / "docs" / "figures" / "free_surface_scenes.png")
    args = parser.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    drop, dx = run("drop_impact_2d.yaml", args.reuse)
    t_drop = drop.times[drop.times > 0]
    widths = np.array([wetted_half_width(fluid_positions(drop, n), dx) for n, t in enumerate(drop.times) if t > 0])
    wagner = 2.0 * np.sqrt(DROP_RADIUS * DROP_SPEED * t_drop)
    print(f"\ndrop, dx = {dx} m: | t (ms) | c (m) | c / Wagner | c / geometric |\n|---|---|---|---|")
    for t, c, w in zip(t_drop, widths, wagner):
        if t <= 0.05 + 1e-9:
            print(f"| {1000 * t:.0f} | {c:.4f} | {c / w:.3f} | {c / (w / np.sqrt(2.0)):.3f} |")

    basin, dx_b = run("discharge_into_basin_2d.yaml", args.reuse)
    hm, speed = stoker_bore(RESERVOIR, BASIN)
    level = 0.5 * (BASIN + hm)
    fronts = np.array([surface_front(fluid_positions(basin, n), dx_b, level, 3.0) for n in range(len(basin.times))])
    leaked = int(basin.diagnostics["leaked_particles"].max())
    print(f"\nbasin, dx = {dx_b} m, Stoker S = {speed:.3f} m/s, h_m = {hm:.4f} m, leaked {leaked}:")
    print("| t (s) | front (m) | Stoker (m) | difference (m) |\n|---|---|---|---|")
    for t, x in zip(basin.times, fronts):
        if t > 0 and abs(10 * t - round(10 * t)) < 1e-6:
            print(f"| {t:.1f} | {x:.3f} | {DAM + speed * t:.3f} | {x - DAM - speed * t:+.3f} |")
    late = basin.times >= 0.6 - 1e-9
    print(f"fitted front speed over t >= 0.6 s: {np.polyfit(basin.times[late], fronts[late], 1)[0]:.3f} m/s")

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    t_fine = np.linspace(0, t_drop.max(), 200)
    a.plot(1000 * t_drop, widths, "o", label=f"sphfw, dx = {dx} m")
    a.plot(1000 * t_fine, 2 * np.sqrt(DROP_RADIUS * DROP_SPEED * t_fine), label="Wagner 2 sqrt(R U t)")
    a.plot(1000 * t_fine, np.sqrt(2 * DROP_RADIUS * DROP_SPEED * t_fine), "--", label="geometric sqrt(2 R U t)")
    a.set(xlabel="t (ms)", ylabel="wetted half-width (m)", title="drop impact, R = 0.1 m, U = 2 m/s")
    a.legend()
    b.plot(basin.times, fronts, "o", label=f"sphfw, dx = {dx_b} m")
    b.plot(basin.times, DAM + speed * basin.times, label=f"Stoker bore, S = {speed:.2f} m/s")
    b.plot(basin.times, DAM + 2 * np.sqrt(9.81 * RESERVOIR) * basin.times, ":", label="dry bed (Ritter)")
    b.set(xlabel="t (s)", ylabel="bore front (m)", title="discharge into a basin, h1/h0 = 0.2", ylim=(0, 3.2))
    b.legend()
    save_figure(fig, args.figure)


if __name__ == "__main__":
    main()
