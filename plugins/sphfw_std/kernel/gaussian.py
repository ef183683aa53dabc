"""Gaussian kernel (Gingold & Monaghan 1977; Monaghan 1992; Liu & Liu 2003), truncated at
q = 3, shifted to vanish continuously there, and renormalised over the truncated support.

W(r, h) = C_D / h^D * f(q), q = r/h, with f(q) = exp(-q^2) - exp(-9) for 0 <= q < 3, 0 beyond.
The untruncated Gaussian has C_D = 1/pi^(D/2). Plainly cut at q = 3 it would jump by 1.2e-4 of
W(0) there; at the default h = dx that jump sits exactly on the lattice distance 3 dx, where
round-off in the positions decided whether a neighbour counted (a 1e-4 density scatter on a
lattice at rest, measured). The shift removes the jump (the slope at the cut, -6 exp(-9), stays).
C_D is the reciprocal of the integral of f over the ball of radius 3, so the kernel integrates
to exactly 1: C_1 = 1/(sqrt(pi) erf(3) - 6 e^-9), C_2 = 1/(pi (1 - e^-9) - 9 pi e^-9),
C_3 = 1/(pi^(3/2) erf(3) - 6 pi e^-9 - 36 pi e^-9).

Default h_factor 1.0: support radius 3 dx, as for the quintic spline (PySPH also cuts its
Gaussian at 3h). The standard deviation is then 0.71 dx in 2D, close to the cubic spline's at its
default h = 1.3 dx (0.73 dx); the lattice errors are small there (docs/theory.md), since the
Gaussian's Fourier transform exp(-k^2 h^2/4) is 5e-5 at the lattice wavenumber k = 2 pi/dx.
"""
from __future__ import annotations

import math

from numba import njit
from pydantic import Field

from sphfw.sdk import KernelPlugin, Parameters

CUT = 3.0
FLOOR = math.exp(-CUT * CUT)
BALL_VOLUME = {1: 2.0 * CUT, 2: math.pi * CUT**2, 3: 4.0 / 3.0 * math.pi * CUT**3}
NORMALISATION = {
    1: 1.0 / (math.sqrt(math.pi) * math.erf(CUT) - FLOOR * BALL_VOLUME[1]),
    2: 1.0 / (math.pi * (1.0 - FLOOR) - FLOOR * BALL_VOLUME[2]),
    3: 1.0 / (math.pi**1.5 * math.erf(CUT) - 2.0 * math.pi * CUT * FLOOR - FLOOR * BALL_VOLUME[3]),
}


@njit
def shape(q, dim):  # type: ignore[no-untyped-def]
    if q >= 3.0:
        return 0.0
    return math.exp(-q * q) - FLOOR


@njit
def dshape_over_q(q, dim):  # type: ignore[no-untyped-def]
    if q >= 3.0:
        return 0.0
    return -2.0 * math.exp(-q * q)


@njit
def dshape(q, dim):  # type: ignore[no-untyped-def]
    return q * dshape_over_q(q, dim)


class GaussianParameters(Parameters):
    h_factor: float = Field(
        1.0, gt=0.5, le=3.0,
        json_schema_extra={"unit": "1"},
        description="smoothing length over particle spacing, h = h_factor dx; default 1.0 "
        "(support radius 3 dx, as for the quintic spline)",
    )


class Gaussian(KernelPlugin):
    __doc__ = __doc__
    Parameters = GaussianParameters
    support = CUT
    shape = staticmethod(shape)
    dshape = staticmethod(dshape)
    dshape_over_q = staticmethod(dshape_over_q)

    def normalisation(self, dim: int) -> float:
        return NORMALISATION[dim]
