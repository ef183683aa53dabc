"""Velocity Verlet (Swope, Andersen, Berens & Wilson 1982).

x^(n+1) = x^n + dt u^n + dt^2/2 a^n (u^n: the position rate, v^n plus any position correction);
the rates a*, F* at x^(n+1) with v and the other evolved fields predicted by Euler,
v^* = v^n + dt a^n, phi^* = phi^n + dt F^n; then v^(n+1) = v^n + dt/2 (a^n + a*),
phi^(n+1) = phi^n + dt/2 (F^n + F*). Second order; symplectic for forces of the positions alone
(then the prediction does not matter). Two evaluations per step.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Any

from sphfw.sdk import IntegratorPlugin

from ._stages import current_rates, set_stage


class VelocityVerlet(IntegratorPlugin):
    __doc__ = __doc__
    evaluations_per_step = 2

    def step(self, state: Any, dt: float, evaluate: Callable[[Any], None]) -> None:
        start = state.copy_evolved()
        first = current_rates(state)
        updated = tuple(name for name in state.evolved if name != "x")
        set_stage(state, start, [(dt, first)], updated)
        state.fields["x"][:] = start["x"] + dt * first["x"] + 0.5 * dt * dt * first["v"]  # walls: both rates 0
        evaluate(state)
        set_stage(state, start, [(0.5 * dt, first), (0.5 * dt, current_rates(state))], updated)
