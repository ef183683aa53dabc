"""A constant body force per unit mass: dv_i/dt += a, a second gravity (a pressure gradient that
drives a channel, a tilted frame's component of g)."""
from __future__ import annotations

from typing import NamedTuple

from numba import njit
from pydantic import Field

from sphfw.sdk import ConfigError, Parameters, SceneContext, Term

from .family import ExtraForcePlugin


@njit
def acceleration(i, params):  # type: ignore[no-untyped-def]
    """a, padded to three entries."""
    return (params.ax, params.ay, params.az)


class ConstantForceRuntime(NamedTuple):
    ax: float
    ay: float
    az: float


class ConstantForceParameters(Parameters):
    acceleration: list[float] = Field(json_schema_extra={"unit": "m/s^2"},
                                      description="the acceleration, one entry per axis (m/s^2)")


class ConstantForce(ExtraForcePlugin):
    __doc__ = __doc__
    Parameters = ConstantForceParameters

    def terms(self) -> list[Term]:
        return [Term(stage="body", func=acceleration, target="dv")]

    def runtime_parameters(self, ctx: SceneContext) -> ConstantForceRuntime:
        a = list(self.params.acceleration)  # type: ignore[attr-defined]
        if len(a) != ctx.dimension:
            raise ConfigError(f"physics.extra_forces: constant_force.acceleration has {len(a)} entries, the scene "
                              f"{ctx.dimension} axes")
        return ConstantForceRuntime(*(a + [0.0, 0.0])[:3])
