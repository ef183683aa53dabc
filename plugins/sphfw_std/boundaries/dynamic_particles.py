"""Dynamic boundary particles (Dalrymple & Knio 2001; Crespo, Gomez-Gesteira & Dalrymple 2007).

Wall particles obey the same continuity (or summation) density and equation of state as the
fluid and enter every interior pair term, but do not move: a fluid particle approaching the
wall compresses the wall particles' density, their pressure rises and pushes it back. This is
the default wall of SPHysics and DualSPHysics.
"""
from __future__ import annotations

from sphfw.plugin import BoundaryPlugin


class DynamicParticles(BoundaryPlugin):
    __doc__ = __doc__
    walls_in_sums = True
