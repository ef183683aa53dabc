"""Relative error of the Taylor–Green vortices' decay rate against the exact one.

The velocity of the Taylor–Green vortex of wavelength L (the ``taylor_green`` initial condition's
``length``) decays as exp(-2 nu k^2 t), k = 2 pi / L (Taylor & Green 1937): for L = 1 and
nu = 1/Re, -8 pi^2 / Re. The measured rate is the least-squares slope of log max|v| over the
outputs after ``after`` (s); the metric is rate / exact - 1. It needs the taylor_green initial
condition and a viscosity plugin with a kinematic viscosity ``nu``."""
from __future__ import annotations

import math
from typing import Any

import numpy as np
from pydantic import Field

from sphfw.sdk import ConfigError, MetricPlugin, Parameters

from ._taylor_green import vortex_and_viscosity


class TaylorGreenDecayParameters(Parameters):
    after: float = Field(0.0, ge=0.0, json_schema_extra={"unit": "s"},
                         description="fit the outputs after this time (s): skip the start-up transient")


class TaylorGreenDecay(MetricPlugin):
    __doc__ = __doc__
    Parameters = TaylorGreenDecayParameters

    def measure(self, run: Any, cfg: Any) -> float:
        vortex, nu = vortex_and_viscosity(cfg, "taylor_green_decay")
        diag = run.diagnostics
        t, speed = diag["time"].values, diag["max_speed"].values
        late = t > self.params.after  # type: ignore[attr-defined]
        if late.sum() < 2:
            raise ConfigError("metric taylor_green_decay: fewer than two outputs to fit")
        rate = np.polyfit(t[late], np.log(speed[late]), 1)[0]
        exact = -2.0 * nu * (2.0 * math.pi / vortex.length) ** 2
        return float(rate / exact - 1.0)
