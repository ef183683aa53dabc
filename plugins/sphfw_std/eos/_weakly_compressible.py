"""What the weakly compressible equations of state share: c0 from the scene, background pressure
and a pressure floor (a helper module, not a plugin)."""
from __future__ import annotations

import math
from collections.abc import Callable

from pydantic import Field

from sphfw.sdk import ConfigError, EOSPlugin, Parameters, SceneContext, Term

C0_FACTOR = 10.0
"""Default c0 = 10 sqrt(2 g H): Mach number near 0.1, density variations near 1 % (Monaghan 1994)."""


class WeaklyCompressibleParameters(Parameters):
    c0: float | None = Field(None, gt=0, json_schema_extra={"unit": "m/s"},
                                description="reference sound speed (m/s); default 10 sqrt(2 g H)")
    background_pressure: float = Field(0.0, json_schema_extra={"unit": "Pa"},
                                       description="pressure added everywhere (Pa)")
    pressure_floor: float | None = Field(
        None, json_schema_extra={"unit": "Pa"},
        description="lowest pressure (Pa), e.g. 0 to remove tension at a free surface; default none"
    )


class WeaklyCompressibleEOS(EOSPlugin):
    wall_state: Callable[..., tuple[float, float, float]]
    """The module-level ``@njit`` inverse ``f(i, p, rho, params) -> (p, rho, c)`` of each law, set
    on the class with ``staticmethod``."""

    def wall_state_term(self) -> Term:
        """The inverse, run for the wall particles whose pressure a wall treatment sets."""
        return Term(stage="particle", func=self.wall_state, reads=("p", "rho"), writes=("p", "rho", "c"),
                    particles="wall", triggered_by=("p",))

    def sound_speed(self, ctx: SceneContext) -> float:
        """c0 as given, or 10 times the free-fall speed sqrt(2 g H) of the scene."""
        c0 = self.params.c0  # type: ignore[attr-defined]
        if c0 is not None:
            return float(c0)
        g = math.sqrt(sum(x * x for x in ctx.gravity))
        if g == 0.0:
            raise ConfigError("physics.eos.c0: c0 must be given for a scene without gravity")
        return C0_FACTOR * math.sqrt(2.0 * g * ctx.fluid_height)

    def shared_parameters(self) -> tuple[float, float]:
        """(background pressure, floor); no floor is minus infinity, so setting one never recompiles."""
        p = self.params
        floor = -math.inf if p.pressure_floor is None else p.pressure_floor  # type: ignore[attr-defined]
        return (p.background_pressure, floor)  # type: ignore[attr-defined]
