"""The roles the engine itself calls a plugin in, found among the chosen plugins by base class.

The core names no family: it resolves, compiles and runs whatever families are declared. A few
plugins it must call by what they are, each role defined by a base class of the SDK:

* ``KernelPlugin``: the kernel the compiled pair loops evaluate;
* ``NeighbourSearchPlugin``: every spatial query of a run;
* ``IntegratorPlugin`` and ``TimestepPlugin``: the step the run loop takes and its size;
* ``EOSPlugin``: the scene starts from its inverse (a pressure gives a density), the time step
  and the health checks from its sound speed;
* ``BoundaryPlugin``: how the scene builder lays out the wall particles, and whether walls take
  part in the interior sums;
* ``InitialConditionPlugin``: the fluid's starting state;
* ``SmoothingLengthPlugin`` (optional): how the pair loop pairs h_i and h_j.

A config chooses exactly one plugin for each of these (families of cardinality ``one``); any
other family is plain data to the core.
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import TypeVar, overload

from .plugin import Plugin

P = TypeVar("P", bound=Plugin)


@overload
def role(plugins: Mapping[str, Plugin], base: type[P]) -> P: ...
@overload
def role(plugins: Mapping[str, Plugin], base: type[P], optional: bool) -> P | None: ...


def role(plugins: Mapping[str, Plugin], base: type[P], optional: bool = False) -> P | None:
    """The one chosen plugin that is a ``base``; None if there is none and it is ``optional``."""
    found = [plugin for plugin in plugins.values() if isinstance(plugin, base)]
    if len(found) > 1:
        raise ValueError(f"{len(found)} chosen plugins are {base.__name__}s; the engine calls one")
    if not found:
        if optional:
            return None
        raise ValueError(f"no chosen plugin is a {base.__name__}; the engine needs one")
    return found[0]
