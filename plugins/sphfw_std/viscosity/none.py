"""No viscosity: the Euler equations (review section 3, eq 17 with tau = 0)."""
from __future__ import annotations

from sphfw.sdk import ViscosityPlugin


class NoViscosity(ViscosityPlugin):
    __doc__ = __doc__
