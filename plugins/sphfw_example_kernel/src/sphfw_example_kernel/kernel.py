"""The kernel sphfw_example_kernel: as generated, the M5 quartic B-spline, support 2.5 h.

THIS IS THE PLACE FOR YOUR OWN KERNEL: replace the formula in shape() and dshape(), the
constants in NORMALISATION, the support and the default h_factor below, write your kernel's
reference and equation here in place of these, and run the tests (``python -m pytest``).

M5 is the fourth-degree member of Schoenberg's B-splines (Schoenberg 1946, Quart. Appl. Math.
4, 45), the family whose cubic member M4 is SPH's standard kernel (Monaghan & Lattanzio 1985,
Astron. Astrophys. 149, 135); its constants are those tabulated by Price (2012, J. Comput.
Phys. 231, 759). With q = r/h,

    W(r, h) = sigma_D / h^D f(q),
    f(q) = (5/2 - q)^4 - 5 (3/2 - q)^4 + 10 (1/2 - q)^4    for 0 <= q < 1/2,
           (5/2 - q)^4 - 5 (3/2 - q)^4                      for 1/2 <= q < 3/2,
           (5/2 - q)^4                                      for 3/2 <= q < 5/2,
           0                                                for q >= 5/2,
    sigma_1 = 1/24, sigma_2 = 96/(1199 pi), sigma_3 = 1/(20 pi);

df/dq is -4 (5/2 - q)^3 + 20 (3/2 - q)^3 - 40 (1/2 - q)^3, each term where its piece applies.
f is three times continuously differentiable (the knots at q = 1/2 and 3/2 join the pieces).

Default h_factor 1.15: the width of the cubic spline at its default h = 1.3 dx (standard
deviation 0.73 dx in 2D; M5's is 0.632 h); the support radius is then 2.9 dx, within the 3 wall
layers of the example config.
"""
from __future__ import annotations

import math

from numba import njit
from pydantic import Field
from sphfw.sdk import KernelPlugin, Parameters

SUPPORT = 2.5
NORMALISATION = {1: 1.0 / 24.0, 2: 96.0 / (1199.0 * math.pi), 3: 1.0 / (20.0 * math.pi)}
"""sigma_D: 1 over the integral of f over the D-dimensional ball of radius SUPPORT."""


# shape and dshape are compiled into sphfw's pair loops: module-level @njit functions of (q, dim).
# dim is a compile-time constant there, so a kernel whose formula depends on the dimension
# (as Wendland's do) can branch on it at no cost.
@njit
def shape(q, dim):  # type: ignore[no-untyped-def]
    if q >= SUPPORT:
        return 0.0
    a = 2.5 - q
    f = a * a * a * a
    if q < 1.5:
        b = 1.5 - q
        f -= 5.0 * b * b * b * b
    if q < 0.5:
        c = 0.5 - q
        f += 10.0 * c * c * c * c
    return f


@njit
def dshape(q, dim):  # type: ignore[no-untyped-def]
    if q >= SUPPORT:
        return 0.0
    a = 2.5 - q
    df = -4.0 * a * a * a
    if q < 1.5:
        b = 1.5 - q
        df += 20.0 * b * b * b
    if q < 0.5:
        c = 0.5 - q
        df -= 40.0 * c * c * c
    return df


class SphfwExampleKernelParameters(Parameters):
    h_factor: float = Field(
        1.15, gt=0.5, le=3.0, json_schema_extra={"unit": "1"},
        description="smoothing length over particle spacing, h = h_factor dx; default 1.15 "
        "(the cubic spline's width at its default 1.3)",
    )


class SphfwExampleKernel(KernelPlugin):
    __doc__ = __doc__
    Parameters = SphfwExampleKernelParameters
    support = SUPPORT
    shape = staticmethod(shape)
    dshape = staticmethod(dshape)
    # Optional: dshape_over_q = staticmethod(f), f(q) = dshape(q) / q written without the
    # division where q cancels (finite at q = 0); the pair loops then save a division per pair.

    def normalisation(self, dim: int) -> float:
        return NORMALISATION[dim]
