"""Wendland C2 kernel (Wendland 1995), support 2h, constants of Dehnen & Aly (2012, table 1).

With q = r/h in [0, 2] (so that the support radius is H = 2h):
2D and 3D: f(q) = (1 - q/2)^4 (2q + 1), C_2 = 7/(4 pi), C_3 = 21/(16 pi);
1D (the C2 function of the line): f(q) = (1 - q/2)^3 (1.5 q + 1), C_1 = 5/8.

Default h_factor 1.5: support radius 3 dx, 25 lattice neighbours in 2D (the particle included);
the width of the hydrostatic-tank validation, where it keeps particles from pairing up as the
cubic spline's do (docs/validation.md).
"""
from __future__ import annotations

import math

from numba import njit
from pydantic import Field

from sphfw.sdk import KernelPlugin, Parameters

NORMALISATION = {1: 5.0 / 8.0, 2: 7.0 / (4.0 * math.pi), 3: 21.0 / (16.0 * math.pi)}


@njit
def shape(q, dim):  # type: ignore[no-untyped-def]
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    if dim == 1:
        return t * t * t * (1.5 * q + 1.0)
    return t * t * t * t * (2.0 * q + 1.0)


@njit
def dshape_over_q(q, dim):  # type: ignore[no-untyped-def]
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    if dim == 1:
        return -3.0 * t * t
    return -5.0 * t * t * t


@njit
def dshape(q, dim):  # type: ignore[no-untyped-def]
    return q * dshape_over_q(q, dim)


class WendlandC2Parameters(Parameters):
    h_factor: float = Field(
        1.5, gt=0.5, le=3.0,
        json_schema_extra={"unit": "1"},
        description="smoothing length over particle spacing, h = h_factor dx; default 1.5 "
        "(support radius 3 dx, the width of the hydrostatic-tank validation)",
    )


class WendlandC2(KernelPlugin):
    __doc__ = __doc__
    Parameters = WendlandC2Parameters
    support = 2.0
    shape = staticmethod(shape)
    dshape = staticmethod(dshape)
    dshape_over_q = staticmethod(dshape_over_q)

    def normalisation(self, dim: int) -> float:
        return NORMALISATION[dim]
