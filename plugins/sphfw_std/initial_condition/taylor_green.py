"""Taylor–Green vortices (Taylor & Green 1937) in a periodic box of side L, in the x-y plane:

u = -U cos(k x) sin(k y), v = U sin(k x) cos(k y), p = p_b - rho0 U^2 / 4 (cos 2kx + cos 2ky),
k = 2 pi / L, with x measured from the domain's lower corner. The flow decays as
U exp(-2 k^2 nu t) for a kinematic viscosity nu (review section 4; Morris, Fox & Zhu 1997 use it
to validate SPH viscosity). The density starts from the equation of state inverted at p, so
the initial pressure field is the analytic one. In 3D the velocity is the same in every x-y
layer (w = 0).
"""
from __future__ import annotations

import math

import numpy as np
from pydantic import Field

from sphfw.sdk import EOSPlugin, Parameters, SceneContext
from sphfw_std.theory.hydrostatics import HydrostaticStart


class TaylorGreenParameters(Parameters):
    velocity: float = Field(1.0, gt=0, json_schema_extra={"unit": "m/s"}, description="velocity amplitude U (m/s)")
    length: float = Field(1.0, gt=0, json_schema_extra={"unit": "m"},
                          description="box side L, one vortex pair per side (m)")
    origin: list[float] = Field(default_factory=lambda: [0.0, 0.0], min_length=2, max_length=2,
                                json_schema_extra={"unit": "m"}, description="x, y of the box's lower corner (m)")


class TaylorGreen(HydrostaticStart):
    __doc__ = __doc__
    Parameters = TaylorGreenParameters
    dimensions = (2, 3)

    def apply(self, fields: dict[str, np.ndarray], fluid: np.ndarray, ctx: SceneContext, eos: EOSPlugin) -> None:
        p = self.params
        k = 2.0 * math.pi / p.length  # type: ignore[attr-defined]
        x = fields["x"][fluid, 0] - p.origin[0]  # type: ignore[attr-defined]
        y = fields["x"][fluid, 1] - p.origin[1]  # type: ignore[attr-defined]
        u0 = p.velocity  # type: ignore[attr-defined]
        v = np.zeros((int(fluid.sum()), ctx.dimension))
        v[:, 0] = -u0 * np.cos(k * x) * np.sin(k * y)
        v[:, 1] = u0 * np.sin(k * x) * np.cos(k * y)
        fields["v"][fluid] = v
        dynamic = -0.25 * ctx.rho0 * u0 * u0 * (np.cos(2.0 * k * x) + np.cos(2.0 * k * y))
        fields["rho"][fluid] = eos.density_for_pressure(dynamic, ctx)
