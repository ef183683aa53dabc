"""Relative L2 error of the Taylor–Green velocity field at the last output against the exact one.

The exact field is the initial one (the ``taylor_green`` initial condition: u = -U cos kx sin ky,
v = U sin kx cos ky, k = 2 pi / L) times exp(-2 nu k^2 t) (Taylor & Green 1937), taken at each
fluid particle's position at the output time t. The metric is

    sqrt(sum_i |v_i - v_exact(x_i, t)|^2 / sum_i |v_exact(x_i, t)|^2),

a field error: unlike the decay rate of max|v| (``taylor_green_decay``) it also sees the shape of
the vortices and the noise of the particle velocities, and errors of opposite sign do not cancel.
It needs the taylor_green initial condition and a viscosity plugin with a kinematic viscosity
``nu``."""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from sphfw.sdk import FLUID, MetricPlugin

from ._taylor_green import vortex_and_viscosity


class TaylorGreenVelocity(MetricPlugin):
    __doc__ = __doc__

    def measure(self, run: Any, cfg: Any) -> float:
        tg, nu = vortex_and_viscosity(cfg, "taylor_green_velocity")
        snap = run.snapshot(-1)
        t = float(snap.attrs["time"])
        fluid = snap["kind"].values == FLUID
        x, v = snap["x"].values[fluid], snap["v"].values[fluid]
        k = 2.0 * math.pi / tg.length
        amplitude = tg.velocity * math.exp(-2.0 * nu * k * k * t)
        kx, ky = k * (x[:, 0] - tg.origin[0]), k * (x[:, 1] - tg.origin[1])
        exact = np.zeros_like(v)
        exact[:, 0] = -amplitude * np.cos(kx) * np.sin(ky)
        exact[:, 1] = amplitude * np.sin(kx) * np.cos(ky)
        return float(np.sqrt(((v - exact) ** 2).sum() / (exact**2).sum()))
