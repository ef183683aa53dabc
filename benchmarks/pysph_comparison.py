"""sphfw against PySPH on the same work: particle-steps per second of the 2D dam break and of
the Taylor-Green vortices.

Not a test, and PySPH is never a dependency of sphfw: it runs from its own virtual environment
(``--pysph``, the python of a venv with ``pysph==1.0b2``; docs/performance.md says how it was
built). The scenes are PySPH's own examples with its WCSPH scheme: ``--case dam_break``
(``pysph.examples.dam_break_2d``, its default scheme; sizes are spacings dx) and ``--case
taylor_green`` (``pysph.examples.taylor_green --scheme wcsph``; sizes are particles along x).
sphfw runs ``benchmarks/configs/pysph_<case>_2d.yaml``, the same physics (each file lists what is
the same and what differs). At other sizes than PySPH's default dx = 0.03 m the dam-break
example's module constants h = 1.3 dx and m = rho0 dx^2 are set for the chosen dx before it runs
(its ``--dx`` option alone keeps the default's h and mass).

Both start at t = 0 and take the same number of steps, without output; only the stepping is
timed (PySPH's own "Run took", sphfw's ``RunResult.step_seconds``; compilation and set-up
excluded, both compile once before the timed runs). The runs alternate A B A B on 1 and on 2
threads (OMP_NUM_THREADS for PySPH, NUMBA_NUM_THREADS for sphfw), and the ratio of the medians
is printed for each size and thread count.

    python benchmarks/pysph_comparison.py --pysph ../pysph-venv/bin/python
    python benchmarks/pysph_comparison.py --pysph ../pysph-venv/bin/python --sizes 0.03 0.009 --repeats 3
    python benchmarks/pysph_comparison.py --pysph ../pysph-venv/bin/python --case taylor_green --sizes 50 170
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

PYSPH_PROBES = {
    "dam_break": r"""
import sys
from pysph.examples import dam_break_2d as example
dx = float(sys.argv[1])
example.dx, example.h, example.m = dx, example.hdx * dx, example.ro * dx**2
example.DamBreak2D().run(["--openmp", "--dx", str(dx), "--max-steps", sys.argv[2], "--disable-output",
                          "--pfreq", "100000000", "-d", sys.argv[3]])
""",
    "taylor_green": r"""
import sys
from pysph.examples import taylor_green as example
example.TaylorGreen().run(["--openmp", "--scheme", "wcsph", "--nx", str(int(float(sys.argv[1]))), "--max-steps",
                           sys.argv[2], "--disable-output", "--pfreq", "100000000", "-d", sys.argv[3]])
""",
}
"""Case -> a PySPH run of ``argv[2]`` steps at size ``argv[1]`` into folder ``argv[3]``."""

SPHFW_PROBE = r"""
import json, sys
import sphfw
cfg = sphfw.load_config(sys.argv[1], [f"scene.dx={sys.argv[2]}", f"run.max_steps={sys.argv[3]}",
                                      "run.progress=false"])
result = sphfw.run(cfg, sys.argv[4], progress=False)
print(json.dumps({"particles": result.particles, "steps": result.steps, "seconds": result.step_seconds,
                  "time": result.time}))
"""


def pysph_rate(python: str, case: str, size: float, steps: int, threads: int) -> tuple[float, int]:
    """(particle-steps per second, particles) of one PySPH run."""
    with tempfile.TemporaryDirectory(prefix="pysph-run-") as out:
        env = dict(os.environ, OMP_NUM_THREADS=str(threads))
        proc = subprocess.run([python, "-c", PYSPH_PROBES[case], str(size), str(steps), out], capture_output=True,
                              text=True, env=env, check=False, cwd=out)
    text = proc.stdout + proc.stderr
    took = re.search(r"Run took: ([\d.]+) secs", text)
    # the dam break prints its arrays' total; Taylor-Green its real particles (its array also
    # holds the periodic ghost copies, which are not stepped)
    total = re.search(r"Total: (\d+)", text) or re.search(r"nfluid = (\d+)", text)
    if proc.returncode != 0 or not took or not total:
        raise SystemExit(f"PySPH run failed ({case}, size {size}):\n{text[-2000:]}")
    return int(total.group(1)) * steps / float(took.group(1)), int(total.group(1))


def sphfw_rate(case: str, size: float, steps: int, threads: int, cache: str) -> tuple[float, int]:
    """(particle-steps per second, particles) of one sphfw run."""
    with tempfile.TemporaryDirectory(prefix="sphfw-run-") as out:
        env = dict(os.environ, NUMBA_NUM_THREADS=str(threads), SPHFW_CACHE_DIR=cache)
        config = HERE / "configs" / f"pysph_{case}_2d.yaml"
        proc = subprocess.run([sys.executable, "-c", SPHFW_PROBE, str(config), str(spacing(case, size)), str(steps), out],
                              capture_output=True, text=True, env=env, check=False)
    if proc.returncode != 0:
        raise SystemExit(f"sphfw run failed ({case}, size {size}):\n{proc.stderr[-2000:]}")
    r = json.loads(proc.stdout.strip().splitlines()[-1])
    if r["steps"] != steps:
        raise SystemExit(f"sphfw stopped after {r['steps']} of {steps} steps ({case}, size {size})")
    return r["particles"] * r["steps"] / r["seconds"], r["particles"]


def spacing(case: str, size: float) -> float:
    """dx of a size: the size itself for the dam break, the unit box over the particles along x
    for Taylor-Green."""
    return size if case == "dam_break" else 1.0 / size


def particles_about(case: str, size: float) -> float:
    """Roughly the particles of a size (the dam break's column plus walls; the vortices' box)."""
    return 2.0 / size**2 * 1.2 if case == "dam_break" else size**2


def steps_for(case: str, size: float, work: float) -> int:
    """Steps that make about ``work`` particle-steps at a size (about 10^7 at any size keeps each
    sample near ten seconds)."""
    return max(50, int(work / particles_about(case, size)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--pysph", required=True, help="python of the virtual environment with PySPH installed")
    parser.add_argument("--case", choices=sorted(PYSPH_PROBES), default="dam_break")
    parser.add_argument("--sizes", type=float, nargs="+",
                        help="dam break: spacings dx (m), default 0.03 (PySPH's default, 3,938 particles) and 0.009 "
                             "(about 30,000); taylor_green: particles along x, default 50 (PySPH's) and 170")
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--repeats", type=int, default=3, help="A B pairs per size and thread count")
    parser.add_argument("--work", type=float, default=1e7, help="particle-steps per sample")
    args = parser.parse_args()
    sizes = args.sizes or ([0.03, 0.009] if args.case == "dam_break" else [50, 170])
    cache = tempfile.mkdtemp(prefix="sphfw-bench-cache-")
    pysph_rate(args.pysph, args.case, sizes[0], 5, 1)  # compile both once, untimed
    sphfw_rate(args.case, sizes[0], 5, 1, cache)
    print(f"{args.case}:")
    print("| size | particles PySPH / sphfw | steps | threads | PySPH M particle-steps/s | "
          "sphfw M particle-steps/s | sphfw / PySPH |")
    print("|---|---|---|---|---|---|---|")
    for size in sizes:
        steps = steps_for(args.case, size, args.work)
        for threads in args.threads:
            rates: dict[str, list[float]] = {"pysph": [], "sphfw": []}
            counts = {}
            for _ in range(args.repeats):
                rate, counts["pysph"] = pysph_rate(args.pysph, args.case, size, steps, threads)
                rates["pysph"].append(rate)
                rate, counts["sphfw"] = sphfw_rate(args.case, size, steps, threads, cache)
                rates["sphfw"].append(rate)
            a, b = statistics.median(rates["pysph"]), statistics.median(rates["sphfw"])
            samples = {k: ", ".join(f"{v / 1e6:.3f}" for v in values) for k, values in rates.items()}
            print(f"| {size:g} | {counts['pysph']:,} / {counts['sphfw']:,} | {steps} | {threads} | "
                  f"{a / 1e6:.3f} ({samples['pysph']}) | {b / 1e6:.3f} ({samples['sphfw']}) | {b / a:.2f} |",
                  flush=True)


if __name__ == "__main__":
    main()
