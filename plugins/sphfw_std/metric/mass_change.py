"""Relative change of the fluid mass over a run, m(t_end)/m(0) - 1 (from the diagnostics).

Every sphfw scheme conserves the fluid mass exactly (fixed particle masses); the metric is not
zero only where fluid particles left the domain (``particles_outside``)."""
from __future__ import annotations

from typing import Any

from sphfw.sdk import MetricPlugin


class MassChange(MetricPlugin):
    __doc__ = __doc__

    def measure(self, run: Any, cfg: Any) -> float:
        mass = run.diagnostics["mass"].values
        return float(mass[-1] / mass[0] - 1.0)
