"""A passive damping zone, as the absorbing beach of a numerical flume: after each step of dt
the velocity of every fluid particle beyond ``start`` along ``axis`` is reduced,

    v <- v max(0, 1 - dt beta xi^4),   xi = min(1, (x - start) / (end - start)),

so the reduction grows smoothly from nothing at ``start`` to its full rate beta (1/s) at ``end``
and stays full beyond it (the passive damping zone of DualSPHysics, quartic in the distance into
the zone, as Altomare et al. 2017, Coastal Eng. 127, 37-54, describe it). It is a relaxation
dv/dt = -beta xi^4 v, applied explicitly: a wave entering the zone loses its energy over the
zone's length instead of meeting the end wall, which would reflect it. The flume's validation
(docs/validation.md) measures the reflection left.
"""
from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import Field

from sphfw.sdk import AbsorptionPlugin, ConfigError, Parameters


class DampingZoneParameters(Parameters):
    start: float = Field(json_schema_extra={"unit": "m"}, description="where the damping begins, along axis (m)")
    end: float = Field(json_schema_extra={"unit": "m"},
                       description="where it reaches its full rate (m); beyond it, full; end < start damps "
                                   "towards lower coordinates")
    axis: int = Field(0, ge=0, le=2, json_schema_extra={"unit": "1"}, description="the axis the zone runs along")
    strength: float = Field(10.0, gt=0, json_schema_extra={"unit": "1/s"},
                            description="beta, the full relaxation rate of the velocity (1/s)")
    components: Literal["all", "along"] = Field(
        "all", json_schema_extra={"unit": "-"},
        description="all: damp the whole velocity; along: only its component along axis")


class DampingZone(AbsorptionPlugin):
    __doc__ = __doc__
    Parameters = DampingZoneParameters

    def prepare(self, dimension: int) -> None:
        p = self.params
        if p.axis >= dimension:  # type: ignore[attr-defined]
            raise ConfigError(f"axis: the scene has {dimension} axes (0 to {dimension - 1})")
        if p.end == p.start:  # type: ignore[attr-defined]
            raise ConfigError("end: must differ from start")

    def absorb(self, x: np.ndarray, v: np.ndarray, dt: float) -> None:
        p = self.params
        xi = np.clip((x[:, p.axis] - p.start) / (p.end - p.start), 0.0, 1.0)  # type: ignore[attr-defined]
        inside = np.flatnonzero(xi > 0.0)
        factor = np.maximum(0.0, 1.0 - dt * p.strength * xi[inside] ** 4)  # type: ignore[attr-defined]
        if p.components == "all":  # type: ignore[attr-defined]
            v[inside] *= factor[:, None]
        else:
            v[inside, p.axis] *= factor  # type: ignore[attr-defined]
