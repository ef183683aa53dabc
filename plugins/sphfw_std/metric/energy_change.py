"""Relative change of the total energy over a run, E(t_end)/E(0) - 1 (from the diagnostics).

E is ``total_energy`` (kinetic + internal) when the scheme evolves the internal energy, else
``mechanical_energy`` (kinetic + potential). A scheme with an energy equation and artificial
viscosity heating conserves E up to the time-integration error (Monaghan 1992, section 3.2;
tests/test_sod_shock_tube.py); without one, viscosity only removes mechanical energy, so the
metric measures the dissipation."""
from __future__ import annotations

from typing import Any

from sphfw.sdk import MetricPlugin


class EnergyChange(MetricPlugin):
    __doc__ = __doc__

    def measure(self, run: Any, cfg: Any) -> float:
        diag = run.diagnostics
        energy = diag["total_energy" if "total_energy" in diag else "mechanical_energy"].values
        return float(energy[-1] / energy[0] - 1.0)
