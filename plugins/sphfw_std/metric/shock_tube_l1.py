"""L1 error of a 1D shock tube at the last output against the exact Riemann solution.

The scene's two fluid blocks, side by side along x, are the left and right states (density,
velocity, pressure) of a Riemann problem for an ideal gas (the ``ideal_gas`` EOS's gamma) with
the diaphragm where they meet; the exact solution at the output time is Toro's (1999, ch. 4;
``sphfw_std.theory.riemann``). The metric is the mean absolute error of ``field`` over the particles in
``window`` (as PySPH's shock-tube examples report it), scaled as the Sod test of
tests/test_sod_shock_tube.py: density by the left state's density, pressure by its pressure,
velocity by the contact speed u*."""
from __future__ import annotations

from typing import Any, Literal

import numpy as np
from pydantic import Field

from sphfw.sdk import FLUID, ConfigError, MetricPlugin, Parameters
from sphfw_std.theory.riemann import solution, star_state

SNAPSHOT_FIELDS = {"density": "rho", "velocity": "v", "pressure": "p"}


class ShockTubeL1Parameters(Parameters):
    field: Literal["density", "velocity", "pressure"] = Field("density", json_schema_extra={"unit": "-"},
                                                              description="the field compared")
    window: list[float] = Field(default_factory=lambda: [0.1, 0.9], min_length=2, max_length=2,
                                json_schema_extra={"unit": "m"},
                                description="[x_min, x_max] of the particles compared (m): away from the free ends")


class ShockTubeL1(MetricPlugin):
    __doc__ = __doc__
    Parameters = ShockTubeL1Parameters

    def measure(self, run: Any, cfg: Any) -> float:
        left, right, x0 = _states(cfg)
        gamma = getattr(cfg.plugins["eos"].params, "gamma", None)
        if gamma is None:
            raise ConfigError("metric shock_tube_l1: needs an equation of state with gamma (ideal_gas)")
        snap = run.snapshot(-1)
        fluid = snap["kind"].values == FLUID
        x = snap["x"].values[fluid, 0]
        lo, hi = self.params.window  # type: ignore[attr-defined]
        inside = (x >= lo) & (x <= hi)
        exact = dict(zip(SNAPSHOT_FIELDS, solution(x[inside], float(snap.attrs["time"]), x0, left, right, gamma)))
        name = self.params.field  # type: ignore[attr-defined]
        values = snap[SNAPSHOT_FIELDS[name]].values[fluid][inside]
        values = values[:, 0] if values.ndim == 2 else values
        scale = {"density": left[0], "pressure": left[2], "velocity": star_state(left, right, gamma)[1]}[name]
        return float(np.abs(values - exact[name]).mean() / abs(scale))


def _states(cfg: Any) -> tuple[tuple[float, float, float], tuple[float, float, float], float]:
    """(rho, u, p) left and right, and the diaphragm's x, from the scene's two fluid blocks."""
    scene = cfg.scene
    refused = ConfigError("metric shock_tube_l1: needs a 1D scene of two adjacent fluid boxes, each with its pressure")
    if scene.dimension != 1 or len(scene.fluid) != 2 or any(getattr(b, "box", None) is None or b.pressure is None for b in scene.fluid):
        raise refused
    blocks = sorted(scene.fluid, key=lambda block: block.box.lower[0])
    if not np.isclose(blocks[0].box.upper[0], blocks[1].box.lower[0]):
        raise refused

    def state(block: Any) -> tuple[float, float, float]:
        density = block.density if block.density is not None else scene.rho0
        return float(density), float(block.velocity[0]) if block.velocity else 0.0, float(block.pressure)

    return state(blocks[0]), state(blocks[1]), float(blocks[0].box.upper[0])
