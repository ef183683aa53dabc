"""Irregular waves in the wave flume (configs/wave_flume_2d.yaml with its piston driven by
``jonswap_waves``): the gauges against the first-order surface the paddle means to make.

Runs the flume for 20 peak periods with a JONSWAP sea of Hs = 0.05 m, Tp = 1.2 s, gamma = 3.3
(or reads a finished run folder given with ``--run``; ``--set`` overrides as ``sphfw run``), then
compares each gauge's record from ``START`` to the end with the paddle's target surface there
(``JonswapWaves.target_elevation``: the sum of its linear components, each through the
dispersion relation): the spectral significant height Hm0 = 4 sqrt(m0) of both over the same
window (so the window's own sampling of the wave groups cancels), the spectral period Tm-1,0
(EurOtop's), and the correlation of the two records; then G1 and G2 separated into incident and
reflected waves (Goda & Suzuki 1976), the target's records through the same separation for the
incident height of the bins it resolves. Plots G1 against its target.

    python docs/scripts/irregular_waves_report.py
    python docs/scripts/irregular_waves_report.py --run runs/irregular_waves
"""
from __future__ import annotations

import sys

import numpy as np
from report_run import run_or_reuse, save_figure
from sphfw_std.theory import waves

import sphfw

SEA = ("scene.walls.1.motion={name: jonswap_waves, paddle: piston, significant_height: 0.05, peak_period: 1.2, "
       "depth: 0.25, ramp: 2.4, seed: 0}")
START = 9.6
"""s: the ramp (2.4 s) is over and the slowest component that carries energy (3 f_p, group
velocity 0.31 m/s) has reached G2 at 1.85 m; the damping zone's reflection is 1.6 % of a
regular wave's (docs/validation.md)."""


def spectral_period(eta: np.ndarray, dt: float) -> float:
    """Tm-1,0 = m_-1 / m_0 of a record's periodogram (EurOtop 2018, section 1.4.2)."""
    power = np.abs(np.fft.rfft(eta - eta.mean())) ** 2
    f = np.fft.rfftfreq(eta.size, dt)
    return float(np.sum(power[1:] / f[1:]) / np.sum(power[1:]))


def main() -> None:
    run_dir, args = run_or_reuse(__doc__.splitlines()[0], "wave_flume_2d.yaml", "irregular_waves",
                                 (SEA, "run.t_end=24.0", "output.every=2.0"))
    run = sphfw.open_run(run_dir)
    cfg = sphfw.load_config(run_dir / "config.yaml")
    paddle = next(iter(cfg.wall_motions.values()))
    depth = paddle.params.depth
    diag = run.diagnostics
    t = diag["probe_time"].values
    keep = t >= START - 1e-9
    dt = float(np.median(np.diff(t)))
    wall = float(diag["wall_time"].values[-1])
    print(f"{run_dir}: {int(run.snapshot(0)['kind'].size):,} particles, {int(diag['step'].values[-1])} steps to "
          f"t = {float(t[-1]):.3g} s in {wall / 60:.1f} minutes of stepping; window {START}-{float(t[-1]):.3g} s "
          f"({(float(t[-1]) - START) / paddle.params.peak_period:.0f} peak periods); target Hs = "
          f"{paddle.params.significant_height} m over the whole spectrum, Tp = {paddle.params.peak_period} s")
    print("| gauge | x (m) | Hm0 (m) | target's over the window (m) | ratio | Tm-1,0 (s) | target's (s) | correlation |")
    print("|---|---|---|---|---|---|---|---|")
    records, targets, x = {}, {}, {}
    for name in ("G0", "G1", "G2"):
        x[name] = float(diag[f"probe_{name}_position"].values[0])
        eta = diag[f"probe_{name}_elevation"].values[keep]
        records[name] = eta - eta.mean()
        targets[name] = paddle.target_elevation(x[name], t[keep])
        hm0, target_hm0 = 4 * records[name].std(), 4 * targets[name].std()
        correlation = float(np.corrcoef(records[name], targets[name])[0, 1])
        print(f"| {name} | {x[name]:.2f} | {hm0:.4f} | {target_hm0:.4f} | {hm0 / target_hm0:.3f} | "
              f"{spectral_period(records[name], dt):.3f} | {spectral_period(targets[name], dt):.3f} | {correlation:.3f} |")
    spacing = x["G2"] - x["G1"]
    split = waves.separate_incident_reflected(records["G1"], records["G2"], dt, spacing, depth, window="hann")
    ideal = waves.separate_incident_reflected(targets["G1"], targets["G2"], dt, spacing, depth, window="hann")
    print(f"G1-G2 separation over the bins with 0.05 < spacing/L < 0.45: incident Hm0 {split.incident_hm0:.4f} m, "
          f"the target's {ideal.incident_hm0:.4f} m (ratio {split.incident_hm0 / ideal.incident_hm0:.3f}); "
          f"reflection coefficient {split.reflection_coefficient:.3f} (the target's own, from the window: "
          f"{ideal.reflection_coefficient:.3f})")
    mass = diag["mass"].values
    print(f"mass change: {(mass[-1] - mass[0]) / mass[0]:+.2e}")
    plot(t[keep], records["G1"], targets["G1"], args.figure)


def plot(t: np.ndarray, eta: np.ndarray, target: np.ndarray, path) -> None:  # type: ignore[no-untyped-def]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8.0, 3.2))
    ax.plot(t, target, color="0.6", lw=1.2, label="paddle's first-order target")
    ax.plot(t, eta, lw=0.8, label="gauge G1 (x = 1.5 m)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("eta (m)")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_title("irregular waves (JONSWAP, Hs 0.05 m, Tp 1.2 s) at G1", fontsize=10)
    save_figure(fig, path)


if __name__ == "__main__":
    sys.exit(main())
