"""Fluid at rest: zero velocity, and under gravity the hydrostatic pressure when
``scene.hydrostatic_start`` is set (sphfw_std.theory.hydrostatics: the depth below the fluid
surface over each particle)."""
from __future__ import annotations

from sphfw_std.theory.hydrostatics import HydrostaticStart


class Rest(HydrostaticStart):
    __doc__ = __doc__
