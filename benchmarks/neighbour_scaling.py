"""Cost of the neighbour search and of one force pass against N, in 2D and 3D.

Not a test. For each N a fully periodic unit box holds N particles on a lattice jittered by
0.1 dx (no surfaces, so every N has the same neighbourhoods), stored in cell order as during a
run. Timed, as the median of several calls in this one process: the Verlet-list build through
the cell list (radius = support + skin) and one force pass of the default scheme (cubic spline,
continuity density, Tait, artificial viscosity). The all-pairs search is timed for N <= 2e4
for contrast. The log-log slope of time against N is a least-squares fit over the cell-list
sizes; linear cost gives 1.

    python benchmarks/neighbour_scaling.py [--sizes-2d 1e4 2e4 1e5 1e6] [--sizes-3d 1e4 2e4 1e5 1e6]
"""
from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import numpy as np

from sphfw.config import resolve
from sphfw.neighbours import (
    build_neighbour_list,
    cell_list_neighbours,
    direct_neighbours,
)
from sphfw.simulation import Simulation


def periodic_box(dim: int, n: float) -> Simulation:
    side = max(int(round(n ** (1.0 / dim))), 8)
    data = {
        "scene": {
            "dimension": dim,
            "dx": 1.0 / side,
            "fluid": [{"box": {"lower": [0.0] * dim, "upper": [1.0] * dim}}],
            "domain": {"lower": [0.0] * dim, "upper": [1.0] * dim, "periodic": [True] * dim},
            "max_particles": 10**8,
        },
        "physics": {"eos": {"name": "tait", "c0": 10.0}},
        "run": {"t_end": 1.0, "progress": False},
        "output": {"every": 1.0},
    }
    sim = Simulation.from_config(resolve(data, "benchmark"))
    f = sim.state.fields
    f["x"] += np.random.default_rng(0).uniform(-0.1, 0.1, f["x"].shape) / side
    f["x"] %= 1.0
    sim.sort_by_cell()
    sim.refresh()
    return sim


def median_time(call: Callable[[], object], repeats: int) -> float:
    call()  # compiled and warm
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        call()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def measure(dim: int, n: float, repeats: int) -> dict[str, float]:
    sim = periodic_box(dim, n)
    ev = sim.evaluate
    f = sim.state.fields
    radius = ev.support_radius(f["h"])
    active = np.ones(sim.state.n, dtype=bool)

    def search(find: Callable) -> Callable[[], object]:
        return lambda: build_neighbour_list(find, f["x"], radius, ev.skin, ev.lower, ev.period, active)

    nl = ev.neighbour_list(f)
    r = sim.state.rates
    force_plan = ev.scheme.source.passes[-1]
    args = ev.inputs(force_plan, ev.pass_arguments(f))
    outputs = [r["dv"], *(r[t] for t in ev.scheme.source.force_targets), r["nn"], r["rmin"]]

    def force() -> None:
        ev.scheme.module.force_pass(*args, *outputs)

    row = {"n": sim.state.n, "neighbours": float(np.diff(nl.start).mean()),
           "search": median_time(search(cell_list_neighbours), repeats),
           "force": median_time(force, repeats)}
    if sim.state.n <= 20_000:
        row["all_pairs"] = median_time(search(direct_neighbours), max(1, repeats // 2))
    return row


def slope(rows: list[dict[str, float]], key: str) -> float:
    return float(np.polyfit(np.log([r["n"] for r in rows]), np.log([r[key] for r in rows]), 1)[0])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes-2d", type=float, nargs="*", default=[1e4, 2e4, 1e5, 1e6])
    parser.add_argument("--sizes-3d", type=float, nargs="*", default=[1e4, 2e4, 1e5, 1e6])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print("| D | N | listed per particle | cell-list search (s) | force pass (s) | all-pairs search (s) |")
    print("|---|---|---|---|---|---|")
    for dim, sizes in ((2, args.sizes_2d), (3, args.sizes_3d)):
        rows = []
        for n in sizes:
            row = measure(dim, n, args.repeats if n < 5e5 else max(2, args.repeats // 2))
            rows.append(row)
            pairs = f"{row['all_pairs']:.4f}" if "all_pairs" in row else "-"
            print(f"| {dim} | {row['n']:,} | {row['neighbours']:.1f} | {row['search']:.4f} | {row['force']:.4f} | {pairs} |",
                  flush=True)
        if len(rows) > 1:
            print(f"| {dim} | log-log slope | | {slope(rows, 'search'):.3f} | {slope(rows, 'force'):.3f} | |", flush=True)


if __name__ == "__main__":
    main()
