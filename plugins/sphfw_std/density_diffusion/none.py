"""No density diffusion: the continuity density rate as the density plugin gives it."""
from __future__ import annotations

from sphfw.sdk import DensityDiffusionPlugin


class NoDiffusion(DensityDiffusionPlugin):
    __doc__ = __doc__
