"""Stage helpers shared by the integrators: the rates of the current state and updates of every
evolved field (x, v and whatever the chosen plugins evolve: rho, e, h, ...) at once."""
from __future__ import annotations

from typing import Any

import numpy as np


def current_rates(state: Any) -> dict[str, np.ndarray]:
    """A copy of every evolved field's rate for the current fields (x's rate is the current velocity,
    a new array already)."""
    return {name: state.rate_of(name) if name == "x" else state.rate_of(name).copy() for name in state.evolved}


def set_stage(state: Any, start: dict[str, np.ndarray], steps: list[tuple[float, dict[str, np.ndarray]]],
              names: tuple[str, ...] | None = None) -> None:
    """fields = start + sum_k dt_k rates_k for each evolved field (or those in ``names``)."""
    for name in names or state.evolved:
        value = state.fields[name]
        np.copyto(value, start[name])  # rates are never the fields they advance, so in place is safe
        for dt, rates in steps:
            value += dt * rates[name]
