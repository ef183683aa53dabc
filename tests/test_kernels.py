"""Every registered kernel: normalised to 1 in 1D, 2D and 3D, gradient equal to finite differences,
symmetric in i and j, and consistent to first order inside a lattice (the shared checks of
sphfw.sdk.testing, which third-party kernel packages run too); the built-in kernels' constants are
those of their sources."""
from __future__ import annotations

import itertools
import math

import pytest

from sphfw.plugin import KernelPlugin
from sphfw.registry import get_registry
from sphfw.sdk import testing

KERNELS = get_registry().names("kernel")
DIMS = list(testing.DIMENSIONS)


def make(name: str) -> KernelPlugin:
    return testing.make_kernel(get_registry().get("kernel", name).cls)


@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("name", KERNELS)
def test_kernel_integrates_to_one(name: str, dim: int) -> None:
    testing.check_normalisation(make(name), dim)


@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("name", KERNELS)
def test_kernel_derivative_matches_finite_differences(name: str, dim: int) -> None:
    testing.check_derivative(make(name), dim)


@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("name", [k for k in KERNELS if make(k).dshape_over_q is not None])
def test_dshape_over_q_is_the_derivative_over_q(name: str, dim: int) -> None:
    testing.check_dshape_over_q(make(name), dim)


@pytest.mark.parametrize("name", KERNELS)
def test_kernel_is_compact_positive_and_decreasing(name: str) -> None:
    kernel = make(name)
    for dim in DIMS:
        testing.check_compact_positive_decreasing(kernel, dim)


@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("name", KERNELS)
def test_kernel_is_symmetric_in_i_and_j(name: str, dim: int) -> None:
    testing.check_symmetry(make(name), dim)


@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("name", KERNELS)
def test_first_order_consistency_with_summation_density_volumes(name: str, dim: int) -> None:
    testing.check_consistency_with_summation_density_volumes(make(name), dim)


@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("name", KERNELS)
def test_first_order_consistency_with_lattice_volumes(name: str, dim: int) -> None:
    testing.check_consistency_with_lattice_volumes(make(name), dim)


@pytest.mark.parametrize("name", KERNELS)
def test_kernel_class_gives_what_the_assembler_takes(name: str) -> None:
    # family, support, staticmethod @njit shape/dshape, a default h_factor, unknown keys refused
    testing.check_kernel_class(get_registry().get("kernel", name).cls)


PI = math.pi
# (kernel, dim, sigma_D, f(0), f(1)): the constants as printed in each kernel's source, converted to
# sigma_D with W = sigma_D / h^D f(r/h); f(0) and f(1) from the source's formula, to pin the scaling
# of f that sigma_D goes with. Dehnen & Aly (2012, table 1) give C_D for support radius H = 2h
# (sigma_D = C_D / 2^D); so does Lucy (1977) with his h_L = 2h.
SOURCE_CONSTANTS = [
    # cubic spline, review eq 8 (Monaghan & Lattanzio 1985)
    ("cubic_spline", 1, 2 / 3, 1.0, 0.25),
    ("cubic_spline", 2, 10 / (7 * PI), 1.0, 0.25),
    ("cubic_spline", 3, 1 / PI, 1.0, 0.25),
    # Wendland C2: Dehnen & Aly C = 5/4, 7/pi, 21/(2 pi); f(1) = (1/2)^3 (5/2), (1/2)^4 3
    ("wendland_c2", 1, 5 / 4 / 2, 1.0, 0.3125),
    ("wendland_c2", 2, 7 / PI / 4, 1.0, 0.1875),
    ("wendland_c2", 3, 21 / (2 * PI) / 8, 1.0, 0.1875),
    # Wendland C4: C = 3/2, 9/pi, 495/(32 pi); f(1) = (1/2)^5 (11/2), (1/2)^6 (4 + 35/12)
    ("wendland_c4", 1, 3 / 2 / 2, 1.0, 5.5 / 32),
    ("wendland_c4", 2, 9 / PI / 4, 1.0, (4 + 35 / 12) / 64),
    ("wendland_c4", 3, 495 / (32 * PI) / 8, 1.0, (4 + 35 / 12) / 64),
    # Wendland C6: C = 55/32, 78/(7 pi), 1365/(64 pi); f(1) = (1/2)^7 (95/8), (1/2)^8 (61/4)
    ("wendland_c6", 1, 55 / 32 / 2, 1.0, 95 / 8 / 128),
    ("wendland_c6", 2, 78 / (7 * PI) / 4, 1.0, 61 / 4 / 256),
    ("wendland_c6", 3, 1365 / (64 * PI) / 8, 1.0, 61 / 4 / 256),
    # quintic spline (Morris 1996; Morris, Fox & Zhu 1997): 1/120, 7/(478 pi); 3D 1/(120 pi), the
    # exact integral (the 3/(359 pi) of Liu & Liu 2003 is 0.28 % too large); f(0) = 3^5 - 6 2^5 + 15
    ("quintic_spline", 1, 1 / 120, 66.0, 26.0),
    ("quintic_spline", 2, 7 / (478 * PI), 66.0, 26.0),
    ("quintic_spline", 3, 1 / (120 * PI), 66.0, 26.0),
    # Gaussian exp(-q^2) (Monaghan 1992) minus its value e^-9 at the cut q = 3, renormalised over
    # q < 3: the Gaussian's integrals over the ball minus e^-9 times its volume (6, 9 pi, 36 pi)
    ("gaussian", 1, 1 / (math.sqrt(PI) * math.erf(3.0) - 6 * math.exp(-9.0)), 1.0 - math.exp(-9.0),
     math.exp(-1.0) - math.exp(-9.0)),
    ("gaussian", 2, 1 / (PI * (1 - math.exp(-9.0)) - 9 * PI * math.exp(-9.0)), 1.0 - math.exp(-9.0),
     math.exp(-1.0) - math.exp(-9.0)),
    ("gaussian", 3, 1 / (PI**1.5 * math.erf(3.0) - 42 * PI * math.exp(-9.0)), 1.0 - math.exp(-9.0),
     math.exp(-1.0) - math.exp(-9.0)),
    # Lucy (1977): 5/(4 h_L), 5/(pi h_L^2), 105/(16 pi h_L^3); f(1) = (5/2) (1/2)^3
    ("quartic_lucy", 1, 5 / 4 / 2, 1.0, 0.3125),
    ("quartic_lucy", 2, 5 / PI / 4, 1.0, 0.3125),
    ("quartic_lucy", 3, 105 / (16 * PI) / 8, 1.0, 0.3125),
]


@pytest.mark.parametrize(("name", "dim", "sigma", "f0", "f1"), SOURCE_CONSTANTS)
def test_builtin_kernel_constants_are_those_of_their_sources(name: str, dim: int, sigma: float,
                                                             f0: float, f1: float) -> None:
    kernel = make(name)
    assert kernel.normalisation(dim) == pytest.approx(sigma, rel=1e-14)
    assert kernel.shape(0.0, dim) == pytest.approx(f0, rel=1e-14)
    assert kernel.shape(1.0, dim) == pytest.approx(f1, rel=1e-14)


def test_every_builtin_kernel_has_its_constants_tabulated() -> None:
    builtin = {"cubic_spline", "wendland_c2", "wendland_c4", "wendland_c6", "quintic_spline", "gaussian", "quartic_lucy"}
    assert builtin <= set(KERNELS)
    assert {(n, d) for n, d, *_ in SOURCE_CONSTANTS} == set(itertools.product(builtin, DIMS))
