"""Verlet scheme as in SPHysics (Verlet 1967; Gomez-Gesteira et al. 2012, eqs 24-26).

x^(n+1) = x^n + dt u^n + dt^2/2 a^n (u: the position rate), and for v and every other evolved
field phi^(n+1) = phi^(n-1) + 2 dt F^n, a leapfrog over two steps; every ``euler_every`` steps
(and at the first) phi^(n+1) = phi^n + dt F^n instead, which couples the two interleaved
solutions of the two-step recurrence before they drift apart. One evaluation per step. The
previous step's fields are kept in ``state.memory``.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Any

from pydantic import Field

from sphfw.sdk import IntegratorPlugin, Parameters

from ._stages import current_rates, set_stage

MEMORY = "verlet_previous_"


class VerletParameters(Parameters):
    euler_every: int = Field(40, ge=1, json_schema_extra={"unit": "1"},
                             description="steps between two Euler steps (SPHysics and DualSPHysics: 40)")


class Verlet(IntegratorPlugin):
    __doc__ = __doc__
    Parameters = VerletParameters
    evaluations_per_step = 1

    def step(self, state: Any, dt: float, evaluate: Callable[[Any], None]) -> None:
        rates = current_rates(state)
        start = state.copy_evolved()
        fields = tuple(name for name in state.evolved if name != "x")
        euler = state.step % self.params.euler_every == 0 or any(MEMORY + n not in state.memory for n in fields)  # type: ignore[attr-defined]
        if euler:
            set_stage(state, start, [(dt, rates)], fields)
        else:
            previous = {name: state.memory[MEMORY + name] for name in fields}
            set_stage(state, previous, [(2.0 * dt, rates)], fields)
        state.fields["x"][:] = start["x"] + dt * rates["x"] + 0.5 * dt * dt * rates["v"]
        for name in fields:
            state.memory[MEMORY + name] = start[name]
