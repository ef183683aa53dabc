"""Fluid at rest: zero velocity, and hydrostatic pressure when ``scene.hydrostatic_start`` is set."""
from __future__ import annotations

from sphfw.sdk import InitialConditionPlugin


class Rest(InitialConditionPlugin):
    __doc__ = __doc__
