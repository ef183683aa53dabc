"""Quartic kernel of Lucy (1977), support 2h.

Lucy writes W = C_D / h_L^D * (1 + 3 s) (1 - s)^3 for s = r/h_L < 1, where his h_L is the
support radius, with C_1 = 5/4, C_2 = 5/pi, C_3 = 105/(16 pi) (Lucy 1977 gives the 3D form;
the 1D and 2D constants normalise the same function on the line and in the plane, as tabulated
by Liu & Liu 2003).
Here h_L = 2h, so that h has roughly the meaning it has for the cubic spline (support 2h), which
the time-step control and the artificial viscosity rely on: with q = r/h in [0, 2], s = q/2,
f(q) = (1 + 1.5 q) (1 - q/2)^3, sigma_D = C_D / 2^D:
sigma_1 = 5/8, sigma_2 = 5/(4 pi), sigma_3 = 105/(128 pi).
df/dq = -3 q (1 - q/2)^2. In 1D this is the Wendland C2 function of the line (wendland_c2 in 1D);
in 2D and 3D it is not one of Wendland's functions made positive definite in that dimension.

Default h_factor 1.5, as for Wendland C2: the same support radius, 3 dx, and in 1D the same
kernel. In 2D and 3D Lucy's function is flatter than Wendland C2's, so at equal h it smooths more
(standard deviation 0.90 dx against 0.79 dx in 2D); h = 1.32 dx would match Wendland C2's width.
"""
from __future__ import annotations

import math

from numba import njit
from pydantic import Field

from sphfw.sdk import KernelPlugin, Parameters

NORMALISATION = {1: 5.0 / 8.0, 2: 5.0 / (4.0 * math.pi), 3: 105.0 / (128.0 * math.pi)}


@njit
def shape(q, dim):  # type: ignore[no-untyped-def]
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    return (1.0 + 1.5 * q) * t * t * t


@njit
def dshape_over_q(q, dim):  # type: ignore[no-untyped-def]
    if q >= 2.0:
        return 0.0
    t = 1.0 - 0.5 * q
    return -3.0 * t * t


@njit
def dshape(q, dim):  # type: ignore[no-untyped-def]
    return q * dshape_over_q(q, dim)


class QuarticLucyParameters(Parameters):
    h_factor: float = Field(
        1.5, gt=0.5, le=3.0,
        json_schema_extra={"unit": "1"},
        description="smoothing length over particle spacing, h = h_factor dx (Lucy's support radius "
        "h_L = 2h); default 1.5, as for Wendland C2",
    )


class QuarticLucy(KernelPlugin):
    __doc__ = __doc__
    Parameters = QuarticLucyParameters
    support = 2.0
    shape = staticmethod(shape)
    dshape = staticmethod(dshape)
    dshape_over_q = staticmethod(dshape_over_q)

    def normalisation(self, dim: int) -> float:
        return NORMALISATION[dim]
