"""Particle-steps per second of the 2D dam break with 1 and 2 numba threads.

Not a test. Each thread count runs in its own process (numba fixes its thread pool at start)
and all share a fresh compiled-code cache,
alternating several times so that both see the same machine load; compile time is measured
apart from stepping (the first process of a scheme compiles, later ones load the cache).

    python benchmarks/dam_break_throughput.py [--steps 500] [--warmup 1500] [--repeats 3] [--config ...]
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

PROBE = r"""
import json, sys, time
t0 = time.perf_counter()
import sphfw
from sphfw.simulation import Simulation
cfg = sphfw.load_config(sys.argv[1], ["run.progress=false"])
sim = Simulation.from_config(cfg)
setup = time.perf_counter() - t0
for _ in range(int(sys.argv[3])):  # into the developed flow: the collapsing column
    sim.advance()
steps = int(sys.argv[2])
t1 = time.perf_counter()
for _ in range(steps):
    sim.advance()
elapsed = time.perf_counter() - t1
print(json.dumps({"particles": sim.state.n, "steps": steps, "seconds": elapsed, "setup": setup,
                  "evaluations_per_step": cfg.plugins["integrator"].evaluations_per_step}))
"""


def measure(config: str, steps: int, threads: int, cache: str, warmup: int = 0) -> dict:
    env = dict(os.environ, NUMBA_NUM_THREADS=str(threads), SPHFW_CACHE_DIR=cache)
    proc = subprocess.run([sys.executable, "-c", PROBE, config, str(steps), str(warmup)], capture_output=True, text=True, env=env, check=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", default="configs/dam_break_2d.yaml")
    parser.add_argument("--steps", type=int, default=500, help="timed steps per sample")
    parser.add_argument("--warmup", type=int, default=1500, help="untimed steps first (t = 0.15 s for the dam break)")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()

    cache = tempfile.mkdtemp(prefix="sphfw-bench-cache-")  # empty: the first process compiles
    first = measure(args.config, 1, 1, cache)
    print(f"first process, empty cache: set-up including compilation {first['setup']:.2f} s")
    rates: dict[int, list[float]] = {1: [], 2: []}
    setups: list[float] = []
    for _ in range(args.repeats):
        for threads in (1, 2):
            r = measure(args.config, args.steps, threads, cache, args.warmup)
            rates[threads].append(r["particles"] * r["steps"] / r["seconds"])
            setups.append(r["setup"])
    n = first["particles"]
    print(f"{args.config}: {n} particles, {args.steps} steps per sample after {args.warmup} untimed, "
          f"{args.repeats} samples per thread count, "
          f"{first['evaluations_per_step']} rate evaluations per step")
    for threads, values in rates.items():
        print(f"  {threads} thread(s): {statistics.median(values) / 1e6:.3f} M particle-steps/s "
              f"(median; samples {', '.join(f'{v / 1e6:.3f}' for v in values)})")
    print(f"  speed-up 2 vs 1 threads: {statistics.median(rates[2]) / statistics.median(rates[1]):.2f}x")
    print(f"  set-up with cached compiled code: median {statistics.median(setups):.2f} s")


if __name__ == "__main__":
    main()
