"""In-process helpers for tests that step a scene without writing a run folder."""
from __future__ import annotations

from typing import Any

from sphfw.config import ResolvedConfig, resolve
from sphfw.simulation import Simulation


def simulation(data: dict[str, Any]) -> Simulation:
    cfg: ResolvedConfig = resolve(data, source="test")
    return Simulation.from_config(cfg)


def run_steps(sim: Simulation, steps: int) -> Simulation:
    for _ in range(steps):
        sim.advance()
    return sim
