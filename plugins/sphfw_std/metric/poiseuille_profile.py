"""RMS error of the plane Poiseuille velocity profile at the last output, as a fraction of u_max.

A channel between no-slip lines y0 and y1 = y0 + W, driven from rest by the body force F along
x, has the velocity (Morris, Fox & Zhu 1997, section 5.1, the series solution of the start-up
flow)

    u(y, t) = F/(2 nu) s (W - s)
              - sum_n 4 F W^2 / (nu pi^3 (2n+1)^3) sin((2n+1) pi s / W) exp(-(2n+1)^2 pi^2 nu t / W^2),

s = y - y0: the steady parabola minus its Fourier sine series, each mode decaying at its own
viscous rate. The metric is sqrt(mean_i (u_i - u(y_i, t))^2) / u_max over the fluid particles,
u_max = F W^2 / (8 nu). The channel is the first walls entry with a box (``inner``); its no-slip
lines lie ``wall_offset`` dx outside the box's lower and upper y faces (0.5 for dynamic boundary
particles, whose first row sits dx/2 outside the fluid: tests/test_poiseuille.py). F is the
gravity's x component, nu the viscosity plugin's kinematic viscosity."""
from __future__ import annotations

import math
from typing import Any

import numpy as np
from pydantic import Field

from sphfw.sdk import FLUID, ConfigError, MetricPlugin, Parameters

SERIES_TERMS = 200
"""Modes summed: the n-th decays as exp(-(2n+1)^2 pi^2 nu t / W^2) and its amplitude as (2n+1)^-3,
so at any output after the first step the truncation is far below the SPH error."""


class PoiseuilleProfileParameters(Parameters):
    wall_offset: float = Field(0.5, ge=0.0, json_schema_extra={"unit": "1"},
                               description="no-slip lines this many dx outside the channel walls' box")


def start_up_velocity(s: np.ndarray, t: float, width: float, force: float, nu: float) -> np.ndarray:
    """u(s, t) of the series above, s measured from the lower no-slip line."""
    odd = 2 * np.arange(SERIES_TERMS)[:, None] + 1
    modes = (4.0 * force * width**2 / (nu * math.pi**3 * odd**3) * np.sin(odd * math.pi * s[None, :] / width)
             * np.exp(-(odd**2) * math.pi**2 * nu * t / width**2))
    return force / (2.0 * nu) * s * (width - s) - modes.sum(axis=0)


class PoiseuilleProfile(MetricPlugin):
    __doc__ = __doc__
    Parameters = PoiseuilleProfileParameters

    def measure(self, run: Any, cfg: Any) -> float:
        scene = cfg.scene
        nu = getattr(cfg.plugins["viscosity"].params, "nu", None)
        boxes = [wall.inner for wall in scene.walls if getattr(wall, "inner", None) is not None]
        if nu is None or not boxes or scene.gravity is None or scene.dimension < 2:
            raise ConfigError("metric poiseuille_profile: needs a channel (a walls entry with inner), "
                              "gravity along x and a viscosity with nu")
        offset = self.params.wall_offset * scene.dx  # type: ignore[attr-defined]
        y0, width = boxes[0].lower[1] - offset, boxes[0].upper[1] - boxes[0].lower[1] + 2.0 * offset
        force = scene.gravity[0]
        snap = run.snapshot(-1)
        fluid = snap["kind"].values == FLUID
        y, u = snap["x"].values[fluid, 1], snap["v"].values[fluid, 0]
        exact = start_up_velocity(y - y0, float(snap.attrs["time"]), width, force, float(nu))
        return float(np.sqrt(np.mean((u - exact) ** 2)) / (force * width**2 / (8.0 * nu)))
