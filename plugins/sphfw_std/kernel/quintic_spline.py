"""Quintic spline kernel (Morris 1996; Morris, Fox & Zhu 1997), support 3h.

W(r, h) = C_D / h^D * f(q), q = r/h, with
f(q) = (3 - q)^5 - 6 (2 - q)^5 + 15 (1 - q)^5 for 0 <= q < 1,
f(q) = (3 - q)^5 - 6 (2 - q)^5 for 1 <= q < 2, f(q) = (3 - q)^5 for 2 <= q < 3, 0 beyond
(the quintic B-spline of knot spacing h, scaled so that f(0) = 66);
C_1 = 1/120, C_2 = 7/(478 pi) (Morris, Fox & Zhu 1997), C_3 = 1/(120 pi).

The 3D constant is the exact integral of f over the ball of radius 3 (4 pi int_0^3 q^2 f dq = 120 pi).
The value 3/(359 pi) quoted for 3D by Liu & Liu (2003) and copied by several codes is 0.28 % too
large; a kernel normalised with it integrates to 1.0028.

Default h_factor 1.0: support radius 3 dx, as in PySPH's Taylor-Green example (QuinticSpline,
h/dx = 1.0). The kernel's standard deviation is then 0.70 dx in 2D, close to the cubic spline's at
its default h = 1.3 dx (0.73 dx), so the two resolve alike. At h = dx the knots fall on the lattice
and the 1D lattice sum reproduces a constant exactly (as the cubic B-spline's does at h = dx).
"""
from __future__ import annotations

import math

from numba import njit
from pydantic import Field

from sphfw.sdk import KernelPlugin, Parameters

NORMALISATION = {1: 1.0 / 120.0, 2: 7.0 / (478.0 * math.pi), 3: 1.0 / (120.0 * math.pi)}


@njit
def shape(q, dim):  # type: ignore[no-untyped-def]
    if q >= 3.0:
        return 0.0
    t3 = 3.0 - q
    w = t3 * t3 * t3 * t3 * t3
    if q < 2.0:
        t2 = 2.0 - q
        w -= 6.0 * t2 * t2 * t2 * t2 * t2
        if q < 1.0:
            t1 = 1.0 - q
            w += 15.0 * t1 * t1 * t1 * t1 * t1
    return w


@njit
def dshape(q, dim):  # type: ignore[no-untyped-def]
    if q >= 3.0:
        return 0.0
    t3 = 3.0 - q
    d = -5.0 * t3 * t3 * t3 * t3
    if q < 2.0:
        t2 = 2.0 - q
        d += 30.0 * t2 * t2 * t2 * t2
        if q < 1.0:
            t1 = 1.0 - q
            d -= 75.0 * t1 * t1 * t1 * t1
    return d


class QuinticSplineParameters(Parameters):
    h_factor: float = Field(
        1.0, gt=0.5, le=3.0,
        json_schema_extra={"unit": "1"},
        description="smoothing length over particle spacing, h = h_factor dx; default 1.0 "
        "(support radius 3 dx, as in PySPH's Taylor-Green example)",
    )


class QuinticSpline(KernelPlugin):
    __doc__ = __doc__
    Parameters = QuinticSplineParameters
    support = 3.0
    shape = staticmethod(shape)
    dshape = staticmethod(dshape)

    def normalisation(self, dim: int) -> float:
        return NORMALISATION[dim]
