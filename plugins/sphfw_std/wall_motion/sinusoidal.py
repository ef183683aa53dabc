"""A wall oscillating along a fixed direction from ``start``: s(t) = A sin(2 pi (t - start) / T),
s' = A w cos, s'' = -A w^2 sin with w = 2 pi / T (a shaken tank, an oscillating piston; the start
is impulsive in velocity)."""
from __future__ import annotations

import numpy as np
from pydantic import Field

from sphfw.sdk import Parameters, RigidPose, WallMotionPlugin

from ._vectors import check_length


class SinusoidalParameters(Parameters):
    amplitude: list[float] = Field(json_schema_extra={"unit": "m"}, description="displacement amplitude A per axis (m)")
    period: float = Field(gt=0, json_schema_extra={"unit": "s"}, description="period T (s)")
    start: float = Field(0.0, ge=0, json_schema_extra={"unit": "s"},
                         description="time the motion begins (s); the wall is at rest before")


class Sinusoidal(WallMotionPlugin):
    __doc__ = __doc__
    Parameters = SinusoidalParameters

    def prepare(self, dimension: int, gravity: np.ndarray) -> None:
        super().prepare(dimension, gravity)
        check_length("amplitude", self.params.amplitude, dimension)  # type: ignore[attr-defined]

    def pose(self, t: float) -> RigidPose:
        p = self.params
        amplitude = np.asarray(p.amplitude, dtype=float)  # type: ignore[attr-defined]
        if t < p.start:  # type: ignore[attr-defined]
            return RigidPose.translation(np.zeros(self.dimension), np.zeros(self.dimension), np.zeros(self.dimension))
        omega = 2.0 * np.pi / p.period  # type: ignore[attr-defined]
        phase = omega * (t - p.start)  # type: ignore[attr-defined]
        return RigidPose.translation(amplitude * np.sin(phase), amplitude * omega * np.cos(phase),
                                     -amplitude * omega**2 * np.sin(phase))
