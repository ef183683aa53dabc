"""sphfw against PySPH on the same work: particle-steps per second of the 2D dam break.

Not a test, and PySPH is never a dependency of sphfw: it runs from its own virtual environment
(``--pysph``, the python of a venv with ``pysph==1.0b2``; docs/performance.md says how it was
built). The scene is PySPH's own WCSPH dam break (``pysph.examples.dam_break_2d``, its default
scheme), and sphfw runs ``benchmarks/configs/pysph_dam_break_2d.yaml``, the same physics (that
file lists what is the same and what differs). At other sizes than PySPH's default dx = 0.03 m
the example's module constants h = 1.3 dx and m = rho0 dx^2 are set for the chosen dx before it
runs (its ``--dx`` option alone keeps the default's h and mass).

Both start at t = 0 and take the same number of steps, without output; only the stepping is
timed (PySPH's own "Run took", sphfw's ``RunResult.step_seconds``; compilation and set-up
excluded, both compile once before the timed runs). The runs alternate A B A B on 1 and on 2
threads (OMP_NUM_THREADS for PySPH, NUMBA_NUM_THREADS for sphfw), and the ratio of the medians
is printed for each size and thread count.

    python benchmarks/pysph_comparison.py --pysph ../pysph-venv/bin/python
    python benchmarks/pysph_comparison.py --pysph ../pysph-venv/bin/python --sizes 0.03 0.009 --repeats 3
"""
from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
CONFIG = HERE / "configs" / "pysph_dam_break_2d.yaml"

PYSPH_PROBE = r"""
import sys
from pysph.examples import dam_break_2d as example
dx = float(sys.argv[1])
example.dx, example.h, example.m = dx, example.hdx * dx, example.ro * dx**2
example.DamBreak2D().run(["--openmp", "--dx", str(dx), "--max-steps", sys.argv[2], "--disable-output",
                          "--pfreq", "100000000", "-d", sys.argv[3]])
"""

SPHFW_PROBE = r"""
import json, sys
import sphfw
cfg = sphfw.load_config(sys.argv[1], [f"scene.dx={sys.argv[2]}", f"run.max_steps={sys.argv[3]}",
                                      "run.progress=false"])
result = sphfw.run(cfg, sys.argv[4], progress=False)
print(json.dumps({"particles": result.particles, "steps": result.steps, "seconds": result.step_seconds,
                  "time": result.time}))
"""


def pysph_rate(python: str, dx: float, steps: int, threads: int) -> tuple[float, int]:
    """(particle-steps per second, particles) of one PySPH run."""
    with tempfile.TemporaryDirectory(prefix="pysph-run-") as out:
        env = dict(os.environ, OMP_NUM_THREADS=str(threads))
        proc = subprocess.run([python, "-c", PYSPH_PROBE, str(dx), str(steps), out], capture_output=True,
                              text=True, env=env, check=False, cwd=out)
    text = proc.stdout + proc.stderr
    took = re.search(r"Run took: ([\d.]+) secs", text)
    total = re.search(r"Total: (\d+)", text)
    if proc.returncode != 0 or not took or not total:
        raise SystemExit(f"PySPH run failed (dx = {dx}):\n{text[-2000:]}")
    return int(total.group(1)) * steps / float(took.group(1)), int(total.group(1))


def sphfw_rate(dx: float, steps: int, threads: int, cache: str) -> tuple[float, int]:
    """(particle-steps per second, particles) of one sphfw run."""
    with tempfile.TemporaryDirectory(prefix="sphfw-run-") as out:
        env = dict(os.environ, NUMBA_NUM_THREADS=str(threads), SPHFW_CACHE_DIR=cache)
        proc = subprocess.run([sys.executable, "-c", SPHFW_PROBE, str(CONFIG), str(dx), str(steps), out],
                              capture_output=True, text=True, env=env, check=False)
    if proc.returncode != 0:
        raise SystemExit(f"sphfw run failed (dx = {dx}):\n{proc.stderr[-2000:]}")
    r = json.loads(proc.stdout.strip().splitlines()[-1])
    if r["steps"] != steps:
        raise SystemExit(f"sphfw stopped after {r['steps']} of {steps} steps (dx = {dx})")
    return r["particles"] * r["steps"] / r["seconds"], r["particles"]


def steps_for(dx: float, work: float) -> int:
    """Steps that make about ``work`` particle-steps at spacing dx (about 10^7 at any size keeps
    each sample near ten seconds)."""
    particles = 2.0 / dx**2 * 1.2  # the fluid column, plus walls
    return max(50, int(work / particles))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--pysph", required=True, help="python of the virtual environment with PySPH installed")
    parser.add_argument("--sizes", type=float, nargs="+", default=[0.03, 0.009],
                        help="particle spacings dx (m): 0.03 is PySPH's default (3,938 particles); 0.009 about "
                             "30,000; 0.0048 about 100,000")
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--repeats", type=int, default=3, help="A B pairs per size and thread count")
    parser.add_argument("--work", type=float, default=1e7, help="particle-steps per sample")
    args = parser.parse_args()
    cache = tempfile.mkdtemp(prefix="sphfw-bench-cache-")
    pysph_rate(args.pysph, args.sizes[0], 5, 1)  # compile both once, untimed
    sphfw_rate(args.sizes[0], 5, 1, cache)
    print("| dx (m) | particles PySPH / sphfw | steps | threads | PySPH M particle-steps/s | "
          "sphfw M particle-steps/s | sphfw / PySPH |")
    print("|---|---|---|---|---|---|---|")
    for dx in args.sizes:
        steps = steps_for(dx, args.work)
        for threads in args.threads:
            rates: dict[str, list[float]] = {"pysph": [], "sphfw": []}
            counts = {}
            for _ in range(args.repeats):
                rate, counts["pysph"] = pysph_rate(args.pysph, dx, steps, threads)
                rates["pysph"].append(rate)
                rate, counts["sphfw"] = sphfw_rate(dx, steps, threads, cache)
                rates["sphfw"].append(rate)
            a, b = statistics.median(rates["pysph"]), statistics.median(rates["sphfw"])
            samples = {k: ", ".join(f"{v / 1e6:.3f}" for v in values) for k, values in rates.items()}
            print(f"| {dx:g} | {counts['pysph']:,} / {counts['sphfw']:,} | {steps} | {threads} | "
                  f"{a / 1e6:.3f} ({samples['pysph']}) | {b / 1e6:.3f} ({samples['sphfw']}) | {b / a:.2f} |",
                  flush=True)


if __name__ == "__main__":
    main()
