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

from sphfw.sdk import IntegratorPlugin

from ._stages import add_scaled

MEMORY = "leapfrog_half_"


class Leapfrog(IntegratorPlugin):
    __doc__ = __doc__
    evaluations_per_step = 1

    def step(self, state: Any, dt: float, evaluate: Callable[[Any], None]) -> None:
        fields = state.fields
        kicked = [name for name in state.evolved if name != "x"]
        for name in kicked:
            half = state.memory.get(MEMORY + name)
            if half is None:  # the first step: phi^(1/2) = phi^0 + dt/2 F^0
                half = state.memory[MEMORY + name] = fields[name].copy()
                add_scaled(half, half, 0.5 * dt, state.rate_of(name))
            else:
                add_scaled(half, half, dt, state.rate_of(name))
        # drift with v^(n+1/2), then predict phi^(n+1) = phi^(n+1/2) + dt/2 F^n: the rates are those
        # at t^n until the evaluation after the step, so the order of the two does not matter
        add_scaled(fields["x"], fields["x"], dt, state.position_rate(state.memory[MEMORY + "v"]))
        for name in kicked:
            add_scaled(fields[name], state.memory[MEMORY + name], 0.5 * dt, state.rate_of(name))
