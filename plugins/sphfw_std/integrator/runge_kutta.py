"""Explicit Runge-Kutta schemes over every evolved field.

``tvd_rk3``: the three-stage, third-order strong-stability-preserving scheme of Shu & Osher
(1988, eq 2.18): u1 = u + dt F(u), u2 = 3/4 u + 1/4 (u1 + dt F(u1)),
u^(n+1) = 1/3 u + 2/3 (u2 + dt F(u2)). Three evaluations per step.

``rk4``: the classical fourth-order scheme (Kutta 1901): k1 = F(u), k2 = F(u + dt/2 k1),
k3 = F(u + dt/2 k2), k4 = F(u + dt k3), u^(n+1) = u + dt/6 (k1 + 2 k2 + 2 k3 + k4). Four
evaluations per step.

Moving walls are placed at mid-step for every stage (``Simulation.advance``), so the stages at
t + dt see them half a step behind.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Any

from sphfw.sdk import IntegratorPlugin

from ._stages import current_rates, set_stage


class TVDRungeKutta3(IntegratorPlugin):
    __doc__ = __doc__
    evaluations_per_step = 3

    def step(self, state: Any, dt: float, evaluate: Callable[[Any], None]) -> None:
        start = state.copy_evolved()
        set_stage(state, start, [(dt, current_rates(state))])
        evaluate(state)
        first = state.fields  # read into the new arrays of the next stage before it is written
        second = {name: 0.75 * start[name] + 0.25 * first[name] for name in state.evolved}
        set_stage(state, second, [(0.25 * dt, current_rates(state))])
        evaluate(state)
        last = state.fields
        third = {name: start[name] / 3.0 + 2.0 / 3.0 * last[name] for name in state.evolved}
        set_stage(state, third, [(2.0 / 3.0 * dt, current_rates(state))])


class RungeKutta4(IntegratorPlugin):
    __doc__ = __doc__
    evaluations_per_step = 4

    def step(self, state: Any, dt: float, evaluate: Callable[[Any], None]) -> None:
        start = state.copy_evolved()
        k1 = current_rates(state)
        set_stage(state, start, [(0.5 * dt, k1)])
        evaluate(state)
        k2 = current_rates(state)
        set_stage(state, start, [(0.5 * dt, k2)])
        evaluate(state)
        k3 = current_rates(state)
        set_stage(state, start, [(dt, k3)])
        evaluate(state)
        k4 = current_rates(state)
        set_stage(state, start, [(dt / 6.0, k1), (dt / 3.0, k2), (dt / 3.0, k3), (dt / 6.0, k4)])
