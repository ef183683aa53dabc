"""Surge front of the 2D dam break against Martin & Moyce (1952) and Koshizuka & Oka (1996).

Runs ``configs/dam_break_2d.yaml`` (or reads a finished run folder given with ``--run``),
takes the surge front as the largest x of the fluid particles (kind == 0) in every snapshot,
nondimensionalises it as T = t sqrt(2 g / L), Z = x_front / L with L the width of the fluid
column (1 m in the config), plots it with both experiments and prints the relative deviation
from Martin & Moyce at their measured T in 0.8..2.5.

    python docs/scripts/dam_break_front.py                 # run the config, then plot
    python docs/scripts/dam_break_front.py --run OUT       # use an existing run folder

Needs matplotlib (``pip install -e ".[plot]"`` or ``".[dev]"``).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import yaml
from report_run import ROOT, run_or_reuse, save_figure

import sphfw

DATA = ROOT / "plugins" / "sphfw_std" / "data"
MARTIN_MOYCE = DATA / "martin_moyce_1952_a2.25in.csv"
KOSHIZUKA_OKA = DATA / "koshizuka_oka_1996_experiment.csv"
T_RANGE = (0.8, 2.5)


def read_csv(path: Path) -> np.ndarray:
    """Two-column CSV with '#' header lines and one row of column names: (n, 2) array."""
    return np.loadtxt(path, delimiter=",", comments="#", skiprows=_header_rows(path))


def _header_rows(path: Path) -> int:
    """Number of lines before the data: the '#' comments and the column-name row."""
    with path.open(encoding="utf-8") as fh:
        for k, line in enumerate(fh):
            if not line.startswith("#"):
                return k + 1  # the column-name row follows the comments
    raise ValueError(f"{path}: no data")


def scales(run_dir: Path) -> tuple[float, float]:
    """Column width L (m) and |g| (m/s^2) from the run's resolved config."""
    cfg = yaml.safe_load((run_dir / "config.yaml").read_text(encoding="utf-8"))
    box = cfg["scene"]["fluid"][0]["box"]
    width = float(box["upper"][0] - box["lower"][0])
    g = math.sqrt(sum(float(c) ** 2 for c in cfg["scene"]["gravity"]))
    return width, g


def front(run_dir: Path) -> tuple[np.ndarray, np.ndarray]:
    """Snapshot times (s) and surge-front position: the largest x of the fluid particles (m)."""
    run = sphfw.open_run(run_dir)
    times, x_front = [], []
    for k in range(len(run.snapshot_files)):
        snap = run.snapshot(k)
        fluid = snap["kind"].values == 0
        times.append(float(snap.attrs["time"]))
        x_front.append(float(snap["x"].values[fluid, 0].max()))
    return np.array(times), np.array(x_front)


def style_front_axes(ax, title: str, t_max: float = 3.6) -> None:  # type: ignore[no-untyped-def]
    """Axes, labels and legend of a front-position plot Z(T)."""
    ax.set_xlim(0.0, t_max)
    ax.set_ylim(0.8, 4.2)
    ax.set_xlabel(r"$T = t\,\sqrt{2g/L}$")
    ax.set_ylabel(r"$Z = x_\mathrm{front}/L$")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)


def main() -> None:
    run_dir, args = run_or_reuse(__doc__.splitlines()[0], "dam_break_2d.yaml", "dam_break_front")

    width, g = scales(run_dir)
    t, x_front = front(run_dir)
    T = t * math.sqrt(2.0 * g / width)
    Z = x_front / width
    mm = read_csv(MARTIN_MOYCE)
    ko = read_csv(KOSHIZUKA_OKA)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    ax.plot(T, Z, "-", color="C0", label=f"sphfw ({run_dir.name})")
    ax.plot(mm[:, 0], mm[:, 1], "o", color="C3", label="Martin & Moyce 1952 (a = 2.25 in)")
    ax.plot(ko[:, 0], ko[:, 1], "s", color="C2", mfc="none", label="Koshizuka & Oka 1996")
    ax.axvspan(*T_RANGE, color="0.9", zorder=0, label="compared range")
    style_front_axes(ax, "2D dam break: surge front", max(float(T.max()), 3.6))
    save_figure(fig, args.figure)

    print(f"L = {width:g} m, g = {g:g} m/s^2, {len(t)} snapshots to t = {t[-1]:.4g} s (T = {T[-1]:.3f})")
    print("relative deviation from Martin & Moyce, (Z_sphfw - Z_MM) / Z_MM:")
    print(f"{'T':>7} {'Z_MM':>7} {'Z_sphfw':>8} {'deviation':>10}")
    inside = (mm[:, 0] >= T_RANGE[0]) & (mm[:, 0] <= T_RANGE[1]) & (mm[:, 0] <= T[-1])
    worst = 0.0
    for T_mm, Z_mm in mm[inside]:
        Z_sim = float(np.interp(T_mm, T, Z))
        dev = (Z_sim - Z_mm) / Z_mm
        worst = max(worst, abs(dev))
        print(f"{T_mm:7.3f} {Z_mm:7.3f} {Z_sim:8.3f} {100 * dev:+9.1f} %")
    print(f"largest |deviation| for {T_RANGE[0]} <= T <= {T_RANGE[1]}: {100 * worst:.1f} %")
    print("for comparison, Koshizuka & Oka in the same range, (Z_sphfw - Z_KO) / Z_KO:")
    for T_ko, Z_ko in ko[(ko[:, 0] >= T_RANGE[0]) & (ko[:, 0] <= T_RANGE[1]) & (ko[:, 0] <= T[-1])]:
        Z_sim = float(np.interp(T_ko, T, Z))
        print(f"{T_ko:7.3f} {Z_ko:7.3f} {Z_sim:8.3f} {100 * (Z_sim - Z_ko) / Z_ko:+9.1f} %")


if __name__ == "__main__":
    main()
