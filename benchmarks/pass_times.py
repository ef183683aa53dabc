"""Median time of each compiled pass of one right-hand-side evaluation, for a config.

Not a test. Runs the scene some steps into the flow, then calls every pass of the scheme's
evaluation (sum, particle and force passes, as the generated module lists them) on the same
state ``--repeats`` times and prints the median of each, in milliseconds: where an evaluation's
time goes, and what a plugin's extra pass costs.

    python benchmarks/pass_times.py [--config configs/dam_break_2d.yaml] [--set KEY=VALUE ...]
"""
from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

import sphfw
from sphfw.errors import ConfigError
from sphfw.simulation import Simulation

ROOT = Path(__file__).resolve().parents[1]


def median_ms(call: Callable[[], object], repeats: int) -> float:
    call()  # compiled already; this warms the caches
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        samples.append(time.perf_counter() - start)
    return float(np.median(samples)) * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, default=ROOT / "configs" / "dam_break_2d.yaml")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--warmup", type=int, default=300, help="steps before timing")
    parser.add_argument("--repeats", type=int, default=50)
    args = parser.parse_args()
    try:
        sim = Simulation.from_config(sphfw.load_config(args.config, ["run.progress=false", *args.overrides]))
    except ConfigError as exc:
        raise SystemExit(f"error: {exc}") from None
    for _ in range(args.warmup):
        sim.advance()
    ev, fields, rates = sim.evaluate, sim.state.fields, sim.state.rates
    arguments = ev.pass_arguments(fields)
    *passes, force = ev.scheme.source.passes
    print(f"{args.config.name} {' '.join(args.overrides)}: {sim.state.n} particles, step {sim.state.step}")
    total = 0.0
    for plan in passes:
        compiled = getattr(ev.scheme.module, plan.name)
        outputs = [ev.scratch[t] for t in plan.targets]
        ms = median_ms(lambda: compiled(*ev.inputs(plan, arguments), *outputs), args.repeats)
        total += ms
        print(f"  {plan.name:<24} {ms:7.3f} ms  {', '.join(plan.targets)}")
    compiled = getattr(ev.scheme.module, force.name)
    force_args = [rates["dv"], *(rates[t] for t in force.targets), rates["nn"], rates["rmin"]]
    ms = median_ms(lambda: compiled(*ev.inputs(force, arguments), *force_args), args.repeats)
    print(f"  {force.name:<24} {ms:7.3f} ms  dv, {', '.join(force.targets)}")
    print(f"  {'all passes':<24} {total + ms:7.3f} ms")


if __name__ == "__main__":
    main()
