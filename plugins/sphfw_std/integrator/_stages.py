"""Stage helpers shared by the integrators: the rates of the current state and updates of every
evolved field (x, v and whatever the chosen plugins evolve: rho, e, h, ...) at once."""
from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit


@njit(cache=True)
def add_scaled(out, start, dt, rate):  # type: ignore[no-untyped-def]
    """out = start + dt * rate, element by element, in one pass (``out`` may be ``start``): the
    same numbers as numpy's ``start + dt * rate``, without its temporaries and its per-operation
    overhead, which at a few thousand particles cost more than the arithmetic. Serial: a parallel
    launch costs more than the work below about 10^5 particles, and numpy's is serial too."""
    flat_out, flat_start, flat_rate = out.reshape(-1), start.reshape(-1), rate.reshape(-1)
    for k in range(flat_out.shape[0]):
        flat_out[k] = flat_start[k] + dt * flat_rate[k]


def current_rates(state: Any) -> dict[str, np.ndarray]:
    """A copy of every evolved field's rate for the current fields (x's rate is the current velocity,
    a new array already)."""
    return {name: state.rate_of(name) if name == "x" else state.rate_of(name).copy() for name in state.evolved}


def set_stage(state: Any, start: dict[str, np.ndarray], steps: list[tuple[float, dict[str, np.ndarray]]],
              names: tuple[str, ...] | None = None) -> None:
    """fields = start + sum_k dt_k rates_k for each evolved field (or those in ``names``)."""
    for name in names or state.evolved:
        value = state.fields[name]
        # rates are never the fields they advance, so in place is safe
        for k, (dt, rates) in enumerate(steps):
            add_scaled(value, start[name] if k == 0 else value, dt, rates[name])
