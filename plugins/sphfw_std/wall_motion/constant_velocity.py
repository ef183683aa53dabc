"""A wall translated at a constant velocity U from ``start`` until ``stop``: s(t) = U (t - start),
held at s(stop) afterwards; the start and stop are impulsive (a piston driving a shock, a plate
pulled through the fluid)."""
from __future__ import annotations

import numpy as np
from pydantic import Field

from sphfw.sdk import ConfigError, Parameters, RigidPose, WallMotionPlugin

from ._vectors import check_length


class ConstantVelocityParameters(Parameters):
    velocity: list[float] = Field(json_schema_extra={"unit": "m/s"}, description="the wall's velocity U (m/s)")
    start: float = Field(0.0, ge=0, json_schema_extra={"unit": "s"},
                         description="time the motion begins (s); the wall is at rest before")
    stop: float | None = Field(None, gt=0, json_schema_extra={"unit": "s"},
                               description="time the wall stops (s); default never")


class ConstantVelocity(WallMotionPlugin):
    __doc__ = __doc__
    Parameters = ConstantVelocityParameters

    def prepare(self, dimension: int, gravity: np.ndarray) -> None:
        super().prepare(dimension, gravity)
        p = self.params
        check_length("velocity", p.velocity, dimension)  # type: ignore[attr-defined]
        if p.stop is not None and p.stop <= p.start:  # type: ignore[attr-defined]
            raise ConfigError(f"stop: must come after start ({p.start} s)")  # type: ignore[attr-defined]

    def pose(self, t: float) -> RigidPose:
        p = self.params
        velocity = np.asarray(p.velocity, dtype=float)  # type: ignore[attr-defined]
        end = np.inf if p.stop is None else p.stop  # type: ignore[attr-defined]
        moving = p.start <= t < end  # type: ignore[attr-defined]
        shift = velocity * (min(max(t, p.start), end) - p.start)  # type: ignore[attr-defined]
        return RigidPose.translation(shift, velocity * float(moving), np.zeros(self.dimension))
