"""The run-time parameters of a scheme: each chosen plugin's named tuple of floats, as the
compiled passes take them (``params_<slot>``, or ``params_<slot>_m<k>`` for material k's member
of a slot filled per material), and the step size and time filled into them at each evaluation.
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .planner import argument_name
from .plugin import Plugin, SceneContext

STEP_SIZE_FIELD = "dt"
"""A run-time tuple's field that receives the size of the step being taken."""
TIME_FIELD = "time"
"""A run-time tuple's field that receives the simulated time of the evaluation."""
EMPTY = (0.0,)
"""What the passes get for a plugin without run-time parameters (one numba type for all of them)."""


def float_tuple(values: tuple[Any, ...], owner: str) -> tuple[float, ...]:
    """A plugin's run-time tuple with every field a float, of the class the plugin gave (a number
    typed int in one config and float in another would otherwise compile twice)."""
    if not values:
        return EMPTY
    fields = getattr(type(values), "_fields", None)
    if fields is None:
        raise TypeError(f"{owner}: runtime_parameters must return a typing.NamedTuple of floats (its terms read "
                        f"params.<name>), not {values!r}")
    try:
        return type(values)(*(float(v) for v in values))  # type: ignore[no-any-return]
    except (TypeError, ValueError):
        raise TypeError(f"{owner}: every field of its run-time parameters must be a number: {values!r}") from None


def runtime_arguments(plugins: Mapping[str, Plugin], slots: list[str], ctx: SceneContext) -> dict[str, tuple[float, ...]]:
    """Argument name -> run-time tuple, for the slots whose plugins bring terms (each member's for
    a slot filled per material, whose ``runtime_parameters`` gives one tuple per member)."""
    arguments: dict[str, tuple[float, ...]] = {}
    for slot in slots:
        plugin = plugins[slot]
        values = plugin.runtime_parameters(ctx)
        owner = f"{type(plugin).__module__}.{type(plugin).__name__}"
        if len(plugin.members) == 1:
            arguments[argument_name(slot)] = float_tuple(values, owner)
            continue
        for k, member_values in enumerate(values):
            arguments[argument_name(slot, k)] = float_tuple(member_values, owner)
    return arguments


def clocked(arguments: Mapping[str, tuple[float, ...]]) -> dict[str, tuple[bool, bool]]:
    """Argument name -> (takes the step size, takes the time), for the tuples that take either."""
    flags = {name: (STEP_SIZE_FIELD in getattr(values, "_fields", ()), TIME_FIELD in getattr(values, "_fields", ()))
             for name, values in arguments.items()}
    return {name: flag for name, flag in flags.items() if any(flag)}


def with_clock(values: Any, takes: tuple[bool, bool], dt: float, time: float) -> Any:
    """``values`` with the step size and the time filled in where its class has those fields."""
    takes_dt, takes_time = takes
    return values._replace(**({STEP_SIZE_FIELD: dt} if takes_dt else {}), **({TIME_FIELD: time} if takes_time else {}))
