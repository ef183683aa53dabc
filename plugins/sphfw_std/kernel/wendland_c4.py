"""Wendland C4 kernel (Wendland 1995), support 2h, constants of Dehnen & Aly (2012, table 1).

Dehnen & Aly write W = C_D / H^D * psi(r/H) with support radius H; here H = 2h, so with
q = r/h in [0, 2] and s = q/2, sigma_D = C_D / 2^D:
2D and 3D (the C4 function positive definite in 3D): f(q) = (1 - s)^6 (1 + 6 s + 35/3 s^2),
C_2 = 9/pi, C_3 = 495/(32 pi), so sigma_2 = 9/(4 pi), sigma_3 = 495/(256 pi);
1D (the C4 function of the line): f(q) = (1 - s)^5 (1 + 5 s + 8 s^2), C_1 = 3/2, sigma_1 = 3/4.
df/ds = -56/3 s (1 + 5 s) (1 - s)^5 (2D, 3D) and -14 s (1 + 4 s) (1 - s)^4 (1D).

Default h_factor 1.7: the C4 function is more centrally peaked than C2, so for the same
resolution it needs a wider support. At h = 1.7 dx its standard deviation (per coordinate) in
2D and 3D is within 1 % of that of Wendland C2 at its default h = 1.5 dx, 0.79 dx in 2D (Dehnen &
Aly 2012 compare kernels at equal standard deviation); support radius 3.4 dx, 37 lattice
neighbours in 2D (the particle included).
"""
from __future__ import annotations

import math

from numba import njit
from pydantic import Field

from sphfw.sdk import KernelPlugin, Parameters

NORMALISATION = {1: 3.0 / 4.0, 2: 9.0 / (4.0 * math.pi), 3: 495.0 / (256.0 * math.pi)}


@njit
def shape(q, dim):  # type: ignore[no-untyped-def]
    if q >= 2.0:
        return 0.0
    s = 0.5 * q
    t = 1.0 - s
    t2 = t * t
    if dim == 1:
        return t2 * t2 * t * (1.0 + 5.0 * s + 8.0 * s * s)
    return t2 * t2 * t2 * (1.0 + 6.0 * s + (35.0 / 3.0) * s * s)


@njit
def dshape_over_q(q, dim):  # type: ignore[no-untyped-def]
    if q >= 2.0:
        return 0.0
    s = 0.5 * q
    t = 1.0 - s
    t2 = t * t
    if dim == 1:
        return -3.5 * (1.0 + 4.0 * s) * t2 * t2
    return -(14.0 / 3.0) * (1.0 + 5.0 * s) * t2 * t2 * t


@njit
def dshape(q, dim):  # type: ignore[no-untyped-def]
    return q * dshape_over_q(q, dim)


class WendlandC4Parameters(Parameters):
    h_factor: float = Field(
        1.7, gt=0.5, le=3.0,
        json_schema_extra={"unit": "1"},
        description="smoothing length over particle spacing, h = h_factor dx; default 1.7 "
        "(the standard deviation of Wendland C2 at h = 1.5 dx in 2D/3D)",
    )


class WendlandC4(KernelPlugin):
    __doc__ = __doc__
    Parameters = WendlandC4Parameters
    support = 2.0
    shape = staticmethod(shape)
    dshape = staticmethod(dshape)
    dshape_over_q = staticmethod(dshape_over_q)

    def normalisation(self, dim: int) -> float:
        return NORMALISATION[dim]
