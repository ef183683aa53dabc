"""Predictor-corrector scheme (Monaghan 1989, as in SPHysics; Gomez-Gesteira et al. 2012 eq 27-29).

Predictor phi^(n+1/2) = phi^n + dt/2 F^n; corrector phi^(n+1/2) = phi^n + dt/2 F^(n+1/2);
final phi^(n+1) = 2 phi^(n+1/2) - phi^n, for every evolved field phi (x, v, rho, ...),
with F the rates the chosen plugins declare. Two evaluations of the rates per step.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Any

from sphfw.sdk import IntegratorPlugin


class PredictorCorrector(IntegratorPlugin):
    __doc__ = __doc__
    evaluations_per_step = 2

    def step(self, state: Any, dt: float, evaluate: Callable[[Any], None]) -> None:
        start = state.copy_evolved()
        rates = {name: state.rate_of(name).copy() for name in state.evolved}
        for name in state.evolved:
            state.fields[name][:] = start[name] + 0.5 * dt * rates[name]
        evaluate(state)
        rates = {name: state.rate_of(name).copy() for name in state.evolved}
        for name in state.evolved:
            half = start[name] + 0.5 * dt * rates[name]
            state.fields[name][:] = 2.0 * half - start[name]
