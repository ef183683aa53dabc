"""Symplectic position-Verlet scheme (Leimkuhler et al. 1996; Monaghan 2005; as in DualSPHysics).

Half step: x^(n+1/2) = x^n + dt/2 v^n, v^(n+1/2) = v^n + dt/2 a^n, phi^(n+1/2) = phi^n + dt/2 F^n;
full step from the rates at n+1/2: v^(n+1) = v^n + dt a^(n+1/2),
x^(n+1) = x^(n+1/2) + dt/2 v^(n+1), phi^(n+1) = phi^n + dt F^(n+1/2) for the other evolved
fields (rho, ...). Time-reversible for the position-velocity pair; two evaluations per step.
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Any

from sphfw.sdk import IntegratorPlugin

from ._stages import add_scaled


class Symplectic(IntegratorPlugin):
    __doc__ = __doc__
    evaluations_per_step = 2

    def step(self, state: Any, dt: float, evaluate: Callable[[Any], None]) -> None:
        f = state.fields
        start = state.copy_evolved(but=("x",))  # x's full step starts from its half step
        for name in state.evolved:  # x first, with v^n
            add_scaled(f[name], start.get(name, f[name]), 0.5 * dt, state.rate_of(name))
        evaluate(state)
        add_scaled(f["v"], start["v"], dt, state.rates["dv"])
        add_scaled(f["x"], f["x"], 0.5 * dt, state.rate_of("x"))
        for name in state.evolved:
            if name not in ("x", "v"):
                add_scaled(f[name], start[name], dt, state.rate_of(name))
