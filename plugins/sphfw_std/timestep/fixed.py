"""A fixed time step, dt as given: for convergence studies in dt (the integrators' order) and for
runs to be repeated step for step. Nothing checks it against the acoustic, force or diffusive
limits of ``timestep: cfl``: too large a step makes the run blow up, and the health checks stop
it (exit code 3).
"""
from __future__ import annotations

from typing import Any

from pydantic import Field

from sphfw.sdk import Parameters, SceneContext, TimestepPlugin


class FixedParameters(Parameters):
    dt: float = Field(gt=0.0, json_schema_extra={"unit": "s"}, description="the time step (s)")


class Fixed(TimestepPlugin):
    __doc__ = __doc__
    Parameters = FixedParameters

    def time_step(self, state: Any, ctx: SceneContext, diffusivity: float) -> tuple[float, str]:
        return self.params.dt, "fixed"  # type: ignore[attr-defined]
