"""The start the standard initial conditions share under gravity (a helper module, not a plugin):
the hydrostatic density of ``sphfw_std.theory.hydrostatics``, where ``scene.hydrostatic_start``
asks for it; each condition's ``apply`` then sets its own velocity (and pressure) on top."""
from __future__ import annotations

import numpy as np

from sphfw.sdk import EOSPlugin, InitialConditionPlugin, SceneContext
from sphfw_std.theory.hydrostatics import hydrostatic_density


class HydrostaticStart(InitialConditionPlugin):
    """An initial condition that starts every particle from the hydrostatic density."""

    def start_density(self, x: np.ndarray, material: np.ndarray, ctx: SceneContext, eos: EOSPlugin) -> np.ndarray:
        return hydrostatic_density(ctx, eos, x, material)
