"""Every registered kernel: normalised to 1 in 1D, 2D and 3D, gradient equal to finite differences."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from sphfw.registry import get_registry

KERNELS = get_registry().names("kernel")


def make(name: str):  # type: ignore[no-untyped-def]
    cls = get_registry().get("kernel", name).cls
    return cls(cls.Parameters())


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("name", KERNELS)
def test_kernel_integrates_to_one(name: str, dim: int) -> None:
    kernel = make(name)
    sphere = {1: lambda q: 2.0, 2: lambda q: 2.0 * math.pi * q, 3: lambda q: 4.0 * math.pi * q * q}[dim]
    sigma = kernel.normalisation(dim)
    # Quadrature over the support in the radial variable; breakpoints at the spline knots.
    total, err = integrate.quad(lambda q: sigma * kernel.shape(q, dim) * sphere(q), 0.0, kernel.support,
                                points=[0.5 * kernel.support, 1.0] if kernel.support > 1 else None, limit=200)
    assert total == pytest.approx(1.0, abs=1e-9), f"{name} in {dim}D integrates to {total}"


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("name", KERNELS)
def test_kernel_derivative_matches_finite_differences(name: str, dim: int) -> None:
    kernel = make(name)
    eps = 1e-6
    for q in np.linspace(0.01, kernel.support - 0.01, 57):
        fd = (kernel.shape(q + eps, dim) - kernel.shape(q - eps, dim)) / (2 * eps)
        # Central differences of a piecewise polynomial: error O(eps^2) away from knots.
        assert kernel.dshape(q, dim) == pytest.approx(fd, abs=1e-6), f"{name} {dim}D at q={q}"


@pytest.mark.parametrize("name", KERNELS)
def test_kernel_is_compact_positive_and_decreasing(name: str) -> None:
    kernel = make(name)
    for dim in (1, 2, 3):
        q = np.linspace(0.0, kernel.support * 1.5, 301)
        w = np.array([kernel.shape(v, dim) for v in q])
        assert np.all(w[q >= kernel.support] == 0.0)
        assert np.all(w >= 0.0)
        assert np.all(np.diff(w) <= 1e-15)


def test_cubic_spline_constants_are_those_of_the_review() -> None:
    # Review eq 8: C = 2/3 (1D), 10/(7 pi) (2D), 1/pi (3D); W(0) = C / h^D.
    kernel = make("cubic_spline")
    assert kernel.normalisation(1) == pytest.approx(2.0 / 3.0)
    assert kernel.normalisation(2) == pytest.approx(10.0 / (7.0 * math.pi))
    assert kernel.normalisation(3) == pytest.approx(1.0 / math.pi)
    assert kernel.shape(0.0, 2) == 1.0 and kernel.shape(1.0, 2) == pytest.approx(0.25)
