"""Cubic B-spline kernel (Monaghan & Lattanzio 1985; review eq 8), support 2h.

W(r, h) = C_D / h^D * f(q), q = r/h, with
f(q) = 1 - 1.5 q^2 + 0.75 q^3 for 0 <= q < 1, f(q) = 0.25 (2 - q)^3 for 1 <= q < 2, 0 beyond;
C_1 = 2/3, C_2 = 10/(7 pi), C_3 = 1/pi (review eq 8).

Default h_factor 1.3: the width of the dam-break validation (docs/validation.md); support radius
2.6 dx, 21 lattice neighbours in 2D (the particle included), standard deviation 0.73 dx in 2D.
"""
from __future__ import annotations

import math

from numba import njit
from pydantic import Field

from sphfw.sdk import KernelPlugin, Parameters

NORMALISATION = {1: 2.0 / 3.0, 2: 10.0 / (7.0 * math.pi), 3: 1.0 / math.pi}


@njit
def shape(q, dim):  # type: ignore[no-untyped-def]
    if q < 1.0:
        return 1.0 - 1.5 * q * q + 0.75 * q * q * q
    if q < 2.0:
        t = 2.0 - q
        return 0.25 * t * t * t
    return 0.0


@njit
def dshape(q, dim):  # type: ignore[no-untyped-def]
    if q < 1.0:
        return -3.0 * q + 2.25 * q * q
    if q < 2.0:
        t = 2.0 - q
        return -0.75 * t * t
    return 0.0


@njit
def dshape_over_q(q, dim):  # type: ignore[no-untyped-def]
    if q < 1.0:
        return -3.0 + 2.25 * q
    if q < 2.0:
        t = 2.0 - q
        return -0.75 * t * t / q
    return 0.0


class CubicSplineParameters(Parameters):
    h_factor: float = Field(
        1.3, gt=0.5, le=3.0,
        json_schema_extra={"unit": "1"},
        description="smoothing length over particle spacing, h = h_factor dx; default 1.3 "
        "(the width of the dam-break validation)",
    )


class CubicSpline(KernelPlugin):
    __doc__ = __doc__
    Parameters = CubicSplineParameters
    support = 2.0
    shape = staticmethod(shape)
    dshape = staticmethod(dshape)
    dshape_over_q = staticmethod(dshape_over_q)

    def normalisation(self, dim: int) -> float:
        return NORMALISATION[dim]
