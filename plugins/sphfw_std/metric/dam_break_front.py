"""Largest relative deviation of a dam break's surge front from Martin & Moyce's (1952) measurement.

The column of width a (the first fluid block's extent along x, against the wall at its lower x)
collapses under gravity g; Martin & Moyce's front position for the n^2 = 2 column (height 2a;
a = 2.25 in, their Fig. 3, digitised: ``sphfw_std/data/martin_moyce_1952_a2.25in.csv``) is
given in the dimensionless Z = front / a against T = t sqrt(2 g / a). The front is the fluid
particle farthest from that wall at each output (as in tests/test_validation.py), interpolated
to the measured T in ``window``; the metric is max |Z_sph / Z_measured - 1| there. Weakly
compressible SPH runs ahead of the experiment, which had a gate to open and wall friction:
PySPH's dam break is +11 % at T = 2.44."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import Field

from sphfw.sdk import FLUID, ConfigError, MetricPlugin, Parameters

MEASURED = Path(__file__).resolve().parents[1] / "data" / "martin_moyce_1952_a2.25in.csv"


class DamBreakFrontParameters(Parameters):
    window: list[float] = Field(default_factory=lambda: [0.8, 2.5], min_length=2, max_length=2,
                                json_schema_extra={"unit": "1"},
                                description="[T_min, T_max] of the measurements compared (T = t sqrt(2 g / a))")


class DamBreakFront(MetricPlugin):
    __doc__ = __doc__
    Parameters = DamBreakFrontParameters

    def measure(self, run: Any, cfg: Any) -> float:
        scene = cfg.scene
        box = getattr(scene.fluid[0], "box", None)
        if scene.gravity is None or scene.dimension < 2 or box is None:
            raise ConfigError("metric dam_break_front: needs a 2D or 3D scene with gravity and a box of fluid first "
                              "in scene.fluid (the column)")
        width, g = box.upper[0] - box.lower[0], float(np.linalg.norm(scene.gravity))
        times, fronts = [], []
        for index in range(len(run.snapshot_files)):
            snap = run.snapshot(index)
            times.append(float(snap.attrs["time"]))
            fronts.append(float(snap["x"].values[snap["kind"].values == FLUID, 0].max()) - box.lower[0])
        T_run, Z_run = np.array(times) * math.sqrt(2.0 * g / width), np.array(fronts) / width
        T, Z = np.loadtxt(MEASURED, delimiter=",", skiprows=3, unpack=True)
        lo, hi = self.params.window  # type: ignore[attr-defined]
        compared = (T >= lo) & (T <= hi)
        if not compared.any() or T_run[-1] < T[compared].max():
            raise ConfigError(f"metric dam_break_front: the run must reach T = {T[compared].max():.2f} "
                              f"(t = {T[compared].max() / math.sqrt(2.0 * g / width):.3f} s)")
        return float(np.abs(np.interp(T[compared], T_run, Z_run) / Z[compared] - 1.0).max())
