"""Every registered kernel: normalised to 1 in 1D, 2D and 3D, gradient equal to finite differences,
symmetric in i and j, and consistent to first order inside a lattice; the built-in kernels'
constants are those of their sources."""
from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy import integrate
from scipy.spatial import cKDTree

from sphfw.registry import get_registry

KERNELS = get_registry().names("kernel")
DIMS = [1, 2, 3]


def make(name: str):  # type: ignore[no-untyped-def]
    cls = get_registry().get("kernel", name).cls
    return cls(cls.Parameters())


def knots(kernel) -> list[float]:  # type: ignore[no-untyped-def]
    """Where a kernel may be non-smooth: the integers below the support (the knots of the
    splines, harmless for the others) and the support itself (the truncation)."""
    return [float(k) for k in range(1, math.ceil(kernel.support))] + [float(kernel.support)]


def w_and_gradw(kernel, xij: np.ndarray, h: float, dim: int) -> tuple[float, np.ndarray]:  # type: ignore[no-untyped-def]
    """W_ij and grad_i W_ij as the assembler forms them (sphfw/assembly.py):
    W = sigma/h^D shape(q), grad W = sigma/h^D dshape(q)/h x_ij/r, q = r/h, or
    sigma/h^(D+2) dshape_over_q(q) x_ij for a kernel that gives dshape_over_q."""
    r = math.sqrt(float(np.dot(xij, xij)))
    q = r / h
    if q >= kernel.support:
        return 0.0, np.zeros(dim)
    scale = kernel.normalisation(dim) / h**dim
    w = scale * kernel.shape(q, dim)
    if kernel.dshape_over_q is not None:
        return w, scale / h**2 * kernel.dshape_over_q(q, dim) * xij
    f = scale / h * kernel.dshape(q, dim) / r if r > 0.0 else 0.0
    return w, f * xij


def kernel_values(kernel, r: np.ndarray, h: float, dim: int) -> np.ndarray:  # type: ignore[no-untyped-def]
    """W(r, h) for an array of distances (zero at and beyond the support)."""
    scale = kernel.normalisation(dim) / h**dim
    return scale * np.array([kernel.shape(float(q), dim) for q in np.ravel(r) / h]).reshape(np.shape(r))


def lattice(n: int, dim: int, dx: float) -> tuple[np.ndarray, np.ndarray]:
    """Points of a cubic lattice of spacing dx, integer coordinates -n..n, and those coordinates."""
    ax = np.arange(-n, n + 1)
    idx = np.array(list(itertools.product(ax, repeat=dim)), dtype=np.int64)
    return idx * dx, idx


@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("name", KERNELS)
def test_kernel_integrates_to_one(name: str, dim: int) -> None:
    kernel = make(name)
    sphere = {1: lambda q: 2.0, 2: lambda q: 2.0 * math.pi * q, 3: lambda q: 4.0 * math.pi * q * q}[dim]
    sigma = kernel.normalisation(dim)
    # Quadrature over the support in the radial variable, with breakpoints at the spline knots
    # (the integers below the support); the truncation is the upper limit.
    total, _ = integrate.quad(lambda q: sigma * kernel.shape(q, dim) * sphere(q), 0.0, kernel.support,
                              points=knots(kernel)[:-1] or None, limit=200, epsabs=1e-13, epsrel=1e-13)
    assert total == pytest.approx(1.0, abs=1e-12), f"{name} in {dim}D integrates to {total}"


@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("name", KERNELS)
def test_kernel_derivative_matches_finite_differences(name: str, dim: int) -> None:
    kernel = make(name)
    eps = 1e-6
    points = [q for q in np.linspace(0.01, kernel.support - 0.01, 57)
              if all(abs(q - k) > 1e-3 for k in knots(kernel))]
    assert len(points) > 50
    for q in points:
        fd = (kernel.shape(q + eps, dim) - kernel.shape(q - eps, dim)) / (2 * eps)
        # Central differences, kept away from knots and from the truncation (where the Gaussian
        # jumps): error O(eps^2) from truncation, O(1e-16 f / eps) from round-off.
        assert kernel.dshape(q, dim) == pytest.approx(fd, abs=1e-6), f"{name} {dim}D at q={q}"


@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("name", [k for k in KERNELS if make(k).dshape_over_q is not None])
def test_dshape_over_q_is_the_derivative_over_q(name: str, dim: int) -> None:
    # the division-free form the pair loops use instead of dshape(q) / r, where a kernel gives
    # it: the same numbers to round-off (a few ulps of the polynomials), finite at q = 0, zero
    # beyond the support
    kernel = make(name)
    for q in np.linspace(1e-3, kernel.support * 1.2, 401):
        assert kernel.dshape_over_q(q, dim) == pytest.approx(kernel.dshape(q, dim) / q, rel=1e-12, abs=1e-300), \
            f"{name} {dim}D at q={q}"
    assert math.isfinite(kernel.dshape_over_q(0.0, dim))
    assert kernel.dshape_over_q(0.0, dim) == pytest.approx(kernel.dshape(1e-7, dim) / 1e-7, rel=1e-5)


@pytest.mark.parametrize("name", KERNELS)
def test_kernel_is_compact_positive_and_decreasing(name: str) -> None:
    kernel = make(name)
    for dim in (1, 2, 3):
        q = np.linspace(0.0, kernel.support * 1.5, 301)
        w = np.array([kernel.shape(v, dim) for v in q])
        assert np.all(w[q >= kernel.support] == 0.0)
        assert np.all(w >= 0.0)
        assert np.all(np.diff(w) <= 1e-15)


@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("name", KERNELS)
def test_kernel_is_symmetric_in_i_and_j(name: str, dim: int) -> None:
    # W_ij = W_ji and grad_i W_ij = -grad_j W_ji, with h_ij = (h_i + h_j)/2 as the assembler uses,
    # for random pairs inside the support; and grad_i W_ij points from i towards j (W decreases).
    kernel = make(name)
    rng = np.random.default_rng(3)
    for _ in range(200):
        h_i, h_j = rng.uniform(0.8, 1.2, 2)
        h_ij, h_ji = 0.5 * (h_i + h_j), 0.5 * (h_j + h_i)
        x_i = rng.uniform(-1.0, 1.0, dim)
        direction = rng.normal(size=dim)
        x_j = x_i + direction / np.linalg.norm(direction) * rng.uniform(0.0, kernel.support * 0.8)
        w_ij, grad_ij = w_and_gradw(kernel, x_i - x_j, h_ij, dim)
        w_ji, grad_ji = w_and_gradw(kernel, x_j - x_i, h_ji, dim)
        assert w_ij == w_ji and w_ij > 0.0
        assert np.array_equal(grad_ij, -grad_ji)
        assert float(np.dot(grad_ij, x_i - x_j)) <= 0.0


@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("name", KERNELS)
def test_first_order_consistency_with_summation_density_volumes(name: str, dim: int) -> None:
    # Particle volumes m_j/rho_j, rho_j = sum_k m_k W_jk the summation density (self term
    # included), on a lattice jittered by up to +-2 % dx (fixed seed), for the 3^D particles at the
    # centre (their neighbours have full support): the zeroth moment sum_j V_j W_ij - 1 and the
    # first moment sum_j V_j (x_j - x_i) W_ij / h. On the regular lattice both are exactly 0 for
    # any kernel (all rho_j equal, lattice symmetric); with disorder, uncorrected SPH is not
    # consistent and both grow linearly with the jitter amplitude (measured: at most 0.39 and
    # 0.46 times the amplitude for the built-in kernels at their defaults, 7.8e-3 and 9.1e-3 at
    # +-2 %; 10 times smaller at +-0.2 %). The bound is the amplitude itself, 2e-2. Summation
    # density without the self term fails the zeroth moment by 9e-2 or more.
    kernel = make(name)
    jitter = 0.02
    dx = 1.0
    h = kernel.h_factor * dx
    radius = kernel.support * h
    x, idx = lattice(math.ceil(2.0 * radius / dx) + 1, dim, dx)
    x = x + np.random.default_rng(1).uniform(-jitter, jitter, x.shape) * dx
    mass = dx**dim  # rho0 = 1
    tree = cKDTree(x)
    rho: dict[int, float] = {}

    def density(j: int) -> float:
        if j not in rho:
            nb = tree.query_ball_point(x[j], radius)
            rho[j] = mass * float(kernel_values(kernel, np.linalg.norm(x[nb] - x[j], axis=1), h, dim).sum())
        return rho[j]

    for i in np.flatnonzero(np.abs(idx).max(axis=1) <= 1):
        nb = tree.query_ball_point(x[i], radius)
        xji = x[nb] - x[i]
        vw = np.array([mass / density(j) for j in nb]) * kernel_values(kernel, np.linalg.norm(xji, axis=1), h, dim)
        zeroth = abs(vw.sum() - 1.0)
        first = float(np.linalg.norm(vw @ xji)) / h
        assert zeroth < jitter, f"{name} {dim}D particle {i}: sum V W - 1 = {zeroth:.3g}"
        assert first < jitter, f"{name} {dim}D particle {i}: |sum V (x_j - x_i) W| / h = {first:.3g}"


@pytest.mark.parametrize("dim", DIMS)
@pytest.mark.parametrize("name", KERNELS)
def test_first_order_consistency_with_lattice_volumes(name: str, dim: int) -> None:
    # Exact volumes dx^D on the regular lattice, for the particle at the centre (full support).
    # First moment: zero by the lattice's symmetry, to round-off. Zeroth moment: the lattice sum
    # differs from the integral (1) by the kernel's aliasing error at the lattice wavenumbers
    # 2 pi/dx (Poisson summation), of order 1e-3 to 1e-2 at h = 1.3 - 1.5 dx for the B-spline and
    # Wendland kernels and smaller for the wide ones; measured values in docs/theory.md (at most
    # 5.1e-3, Wendland C2 in 2D). A kernel with a constant 2 % off fails.
    kernel = make(name)
    dx = 0.1
    h = kernel.h_factor * dx
    x, _ = lattice(math.ceil(kernel.support * kernel.h_factor) + 1, dim, dx)
    r = np.linalg.norm(x, axis=1)
    vw = dx**dim * kernel_values(kernel, r, h, dim)
    first = float(np.linalg.norm(vw @ x)) / h
    zeroth = abs(vw.sum() - 1.0)
    assert first < 1e-12, f"{name} {dim}D: |sum dx^D (x_j - x_i) W| / h = {first:.3g}"
    assert zeroth < 1e-2, f"{name} {dim}D: sum dx^D W - 1 = {zeroth:.3g}"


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
