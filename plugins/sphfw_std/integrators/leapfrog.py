"""Leapfrog with half-step velocities (Liu & Liu 2003, section 4.4.2 and their figure 4.3).

v and every other evolved field phi live at half steps, x at whole steps:
phi^(n+1/2) = phi^(n-1/2) + dt F^n (the first step: phi^(1/2) = phi^0 + dt/2 F^0),
x^(n+1) = x^n + dt u^(n+1/2) (u: v plus any position correction). The rates F^(n+1) are taken at
x^(n+1) with the fields predicted to the whole step, phi^(n+1) = phi^(n+1/2) + dt/2 F^n, which is
what the state holds between steps (for the output and the time step); the half-step fields are
kept in ``state.memory``. Second order; for forces of the positions alone the x-v recurrence is
the symplectic kick-drift-kick leapfrog. One evaluation per step.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Any

from sphfw.plugin import IntegratorPlugin

from ._stages import current_rates, set_stage

MEMORY = "leapfrog_half_"


class Leapfrog(IntegratorPlugin):
    __doc__ = __doc__
    evaluations_per_step = 1

    def step(self, state: Any, dt: float, evaluate: Callable[[Any], None]) -> None:
        rates = current_rates(state)
        kicked = tuple(name for name in state.evolved if name != "x")
        if all(MEMORY + name in state.memory for name in kicked):
            set_stage(state, {name: state.memory[MEMORY + name] for name in kicked}, [(dt, rates)], kicked)
        else:  # the first step: phi^(1/2) = phi^0 + dt/2 F^0, in place
            set_stage(state, state.fields, [(0.5 * dt, rates)], kicked)
        state.fields["x"] += dt * state.rate_of("x")  # drift with v^(n+1/2)
        for name in kicked:
            state.memory[MEMORY + name] = state.fields[name].copy()
        set_stage(state, state.fields, [(0.5 * dt, rates)], kicked)  # predicted to t^(n+1), in place
