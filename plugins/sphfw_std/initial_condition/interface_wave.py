"""The velocity of one normal mode of a horizontal interface between two fluids at rest
(Chandrasekhar 1961, Hydrodynamic and Hydromagnetic Stability, section 91; Lamb 1932, section 231).

For the interface at height y_i, perturbed as eta = a(t) cos(k (x - x0)), k = 2 pi / lambda, the
inviscid potential flow that moves it has, below (y < y_i) and above (y > y_i) the interface,

u = -w0 sin(k (x - x0)) e^(k (y - y_i)),   v = w0 cos(k (x - x0)) e^(k (y - y_i))   (below),
u =  w0 sin(k (x - x0)) e^(-k (y - y_i)),  v = w0 cos(k (x - x0)) e^(-k (y - y_i))  (above),

divergence-free and irrotational on each side, with the interface's own speed d eta / dt = w0
cos(k (x - x0)) continuous across it. Heavy fluid over light (a Rayleigh-Taylor scene) makes the
mode grow as a(t) = (w0 / sigma) sinh(sigma t) with sigma^2 = A g k, A = (rho_h - rho_l) /
(rho_h + rho_l) the Atwood number (Chandrasekhar 1961, eq 91.33 without viscosity or surface
tension, fluids deep compared with 1 / k); the start has a = 0, so the mode is the only
disturbance. Side walls at x - x0 = 0 and at whole multiples of lambda / 2 are compatible (u = 0
there). The scene's gravity must point along -y (2D) or -z (3D); the density stays as the scene
built it.
"""
from __future__ import annotations

import math

import numpy as np
from pydantic import Field

from sphfw.sdk import EOSPlugin, Parameters, SceneContext
from sphfw_std.theory.hydrostatics import HydrostaticStart


class InterfaceWaveParameters(Parameters):
    height: float = Field(json_schema_extra={"unit": "m"}, description="height y_i of the interface at rest (m)")
    wavelength: float = Field(gt=0, json_schema_extra={"unit": "m"}, description="wavelength lambda of the mode (m)")
    velocity: float = Field(json_schema_extra={"unit": "m/s"},
                            description="w0: the interface's vertical speed at its crests (m/s)")
    origin: float = Field(0.0, json_schema_extra={"unit": "m"}, description="x0, where the interface rises fastest (m)")


class InterfaceWave(HydrostaticStart):
    __doc__ = __doc__
    Parameters = InterfaceWaveParameters

    def apply(self, fields: dict[str, np.ndarray], fluid: np.ndarray, ctx: SceneContext, eos: EOSPlugin) -> None:
        p = self.params
        k = 2.0 * math.pi / p.wavelength  # type: ignore[attr-defined]
        x = fields["x"][fluid]
        phase = k * (x[:, 0] - p.origin)  # type: ignore[attr-defined]
        above = x[:, -1] - p.height  # type: ignore[attr-defined]
        decay = p.velocity * np.exp(-k * np.abs(above))  # type: ignore[attr-defined]
        v = np.zeros_like(x)
        v[:, 0] = np.sign(above) * np.sin(phase) * decay
        v[:, -1] = np.cos(phase) * decay
        fields["v"][fluid] = v
