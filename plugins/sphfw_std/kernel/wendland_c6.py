"""Wendland C6 kernel (Wendland 1995), support 2h, constants of Dehnen & Aly (2012, table 1).

Dehnen & Aly write W = C_D / H^D * psi(r/H) with support radius H; here H = 2h, so with
q = r/h in [0, 2] and s = q/2, sigma_D = C_D / 2^D:
2D and 3D (the C6 function positive definite in 3D): f(q) = (1 - s)^8 (1 + 8 s + 25 s^2 + 32 s^3),
C_2 = 78/(7 pi), C_3 = 1365/(64 pi), so sigma_2 = 39/(14 pi), sigma_3 = 1365/(512 pi);
1D (the C6 function of the line): f(q) = (1 - s)^7 (1 + 7 s + 19 s^2 + 21 s^3), C_1 = 55/32,
sigma_1 = 55/64.
df/ds = -22 s (1 + 7 s + 16 s^2) (1 - s)^7 (2D, 3D) and -6 s (3 + 18 s + 35 s^2) (1 - s)^6 (1D).

Default h_factor 1.9: the C6 function is more centrally peaked than C4 and C2, so for the same
resolution it needs a wider support. At h = 1.9 dx its standard deviation (per coordinate) in
2D and 3D is within 1 % of that of Wendland C2 at its default h = 1.5 dx, 0.79 dx in 2D (Dehnen &
Aly 2012 compare kernels at equal standard deviation); support radius 3.8 dx, 45 lattice
neighbours in 2D (the particle included).
"""
from __future__ import annotations

import math

from numba import njit
from pydantic import Field

from sphfw.sdk import KernelPlugin, Parameters

NORMALISATION = {1: 55.0 / 64.0, 2: 39.0 / (14.0 * math.pi), 3: 1365.0 / (512.0 * math.pi)}


@njit
def shape(q, dim):  # type: ignore[no-untyped-def]
    if q >= 2.0:
        return 0.0
    s = 0.5 * q
    t = 1.0 - s
    t2 = t * t
    t4 = t2 * t2
    if dim == 1:
        return t4 * t2 * t * (1.0 + s * (7.0 + s * (19.0 + 21.0 * s)))
    return t4 * t4 * (1.0 + s * (8.0 + s * (25.0 + 32.0 * s)))


@njit
def dshape_over_q(q, dim):  # type: ignore[no-untyped-def]
    if q >= 2.0:
        return 0.0
    s = 0.5 * q
    t = 1.0 - s
    t2 = t * t
    t4 = t2 * t2
    if dim == 1:
        return -1.5 * (3.0 + s * (18.0 + 35.0 * s)) * t4 * t2
    return -5.5 * (1.0 + s * (7.0 + 16.0 * s)) * t4 * t2 * t


@njit
def dshape(q, dim):  # type: ignore[no-untyped-def]
    return q * dshape_over_q(q, dim)


class WendlandC6Parameters(Parameters):
    h_factor: float = Field(
        1.9, gt=0.5, le=3.0,
        json_schema_extra={"unit": "1"},
        description="smoothing length over particle spacing, h = h_factor dx; default 1.9 "
        "(the standard deviation of Wendland C2 at h = 1.5 dx in 2D/3D)",
    )


class WendlandC6(KernelPlugin):
    __doc__ = __doc__
    Parameters = WendlandC6Parameters
    support = 2.0
    shape = staticmethod(shape)
    dshape = staticmethod(dshape)
    dshape_over_q = staticmethod(dshape_over_q)

    def normalisation(self, dim: int) -> float:
        return NORMALISATION[dim]
