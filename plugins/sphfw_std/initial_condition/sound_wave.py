"""A sinusoidal velocity perturbation along x, u = A sin(2 pi (x - x0) / lambda), on the fluid's
state otherwise unchanged: the linear acoustic problem's initial condition (Landau & Lifshitz,
Fluid Mechanics, section 64). It splits into two waves running at +-c, and for an inviscid
fluid the total energy stays what it starts at, which makes it the time integrators' energy test.
"""
from __future__ import annotations

import math

import numpy as np
from pydantic import Field

from sphfw.sdk import EOSPlugin, Parameters, SceneContext
from sphfw_std.theory.hydrostatics import HydrostaticStart


class SoundWaveParameters(Parameters):
    amplitude: float = Field(0.01, gt=0, json_schema_extra={"unit": "m/s"}, description="velocity amplitude A (m/s)")
    wavelength: float = Field(1.0, gt=0, json_schema_extra={"unit": "m"}, description="wavelength lambda (m)")
    origin: float = Field(0.0, json_schema_extra={"unit": "m"}, description="x0 (m)")


class SoundWave(HydrostaticStart):
    __doc__ = __doc__
    Parameters = SoundWaveParameters

    def apply(self, fields: dict[str, np.ndarray], fluid: np.ndarray, ctx: SceneContext, eos: EOSPlugin) -> None:
        p = self.params
        phase = 2.0 * math.pi * (fields["x"][fluid, 0] - p.origin) / p.wavelength  # type: ignore[attr-defined]
        fields["v"][fluid, 0] = p.amplitude * np.sin(phase)  # type: ignore[attr-defined]
