"""Forward Euler: phi^(n+1) = phi^n + dt F^n for every evolved field (Euler 1768).

First order and not symplectic: a reference for the integrators' order and energy tests, not
for production runs. One evaluation per step (the rates of the new state).
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Any

from sphfw.sdk import IntegratorPlugin

from ._stages import current_rates, set_stage


class Euler(IntegratorPlugin):
    __doc__ = __doc__
    evaluations_per_step = 1
    # 75 % of 0.1, its largest stable Courant number on the tank at rest with alpha = 0.1 (the
    # dam break allows 0.202; without viscosity no step is stable: docs/stability.md)
    default_cfl = 0.075

    def step(self, state: Any, dt: float, evaluate: Callable[[Any], None]) -> None:
        set_stage(state, state.fields, [(dt, current_rates(state))])  # in place
