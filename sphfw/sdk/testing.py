"""The properties every plugin of a family must have, as checks a plugin package can import.

sphfw's own tests run them over every registered kernel (``tests/test_kernels.py``); a third-party
package runs them over its own, e.g. in the test that ``sphfw new-plugin`` writes::

    from sphfw.sdk.testing import check_kernel
    from my_kernel import MyKernel

    def test_my_kernel() -> None:
        check_kernel(MyKernel)

Each check raises ``AssertionError`` naming the plugin, the dimension and the value that is off;
none needs pytest. Families covered: ``kernel`` (:func:`check_kernel`), ``integrator``
(:func:`check_integrator_order`), ``eos`` (:func:`check_eos_round_trip`); any family's parameter
model (:func:`check_parameters_reject_unknown_keys`).
"""
from __future__ import annotations

import inspect
import itertools
import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from pydantic import ValidationError
from scipy import integrate
from scipy.spatial import cKDTree

from ..particles import BOUNDARY, FLUID, State
from ..plugin import (
    DIRECTIONS,
    VECTOR_FIELDS,
    VECTOR_RATES,
    EOSPlugin,
    IntegratorPlugin,
    KernelPlugin,
    Parameters,
    Plugin,
    SceneContext,
    Term,
)
from ..runtime_parameters import clocked, float_tuple, with_clock

DIMENSIONS = (1, 2, 3)
UNKNOWN_KEY = "sphfw_testing_no_such_parameter"


def term_parameters(plugin: Plugin, ctx: SceneContext, dt: float = 0.0, time: float = 0.0) -> tuple[float, ...]:
    """The run-time tuple the plugin's terms receive in a run of the scene ``ctx``, during a step
    of size ``dt`` at the time ``time`` (for a call of a term's ``python_function``)."""
    values = float_tuple(plugin.runtime_parameters(ctx), type(plugin).__name__)
    takes = clocked({"params": values}).get("params")
    return with_clock(values, takes, dt, time) if takes else values


def _close(actual: float, expected: float, rel: float = 0.0, abs_: float = 0.0) -> bool:
    """|actual - expected| <= max(rel |expected|, abs_), False for NaN (pytest.approx's rule)."""
    return bool(abs(actual - expected) <= max(rel * abs(expected), abs_))


def make_kernel(cls: type[KernelPlugin], params: Mapping[str, Any] | None = None) -> KernelPlugin:
    """The kernel as sphfw builds it from a config section (``params``; defaults if None)."""
    return cls(cls.Parameters.model_validate(dict(params or {})))


def _label(kernel: KernelPlugin) -> str:
    return type(kernel).__name__


def knots(kernel: KernelPlugin) -> list[float]:
    """Where a kernel may be non-smooth: the integers below the support (the knots of the
    splines, harmless for the others) and the support itself (the truncation)."""
    return [float(k) for k in range(1, math.ceil(kernel.support))] + [float(kernel.support)]


def w_and_gradw(kernel: KernelPlugin, xij: np.ndarray, h: float, dim: int) -> tuple[float, np.ndarray]:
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


def kernel_values(kernel: KernelPlugin, r: np.ndarray, h: float, dim: int) -> np.ndarray:
    """W(r, h) for an array of distances (zero at and beyond the support)."""
    scale = kernel.normalisation(dim) / h**dim
    return scale * np.array([kernel.shape(float(q), dim) for q in np.ravel(r) / h]).reshape(np.shape(r))


def lattice(n: int, dim: int, dx: float) -> tuple[np.ndarray, np.ndarray]:
    """Points of a cubic lattice of spacing dx, integer coordinates -n..n, and those coordinates."""
    ax = np.arange(-n, n + 1)
    idx = np.array(list(itertools.product(ax, repeat=dim)), dtype=np.int64)
    return idx * dx, idx


def check_parameters_reject_unknown_keys(cls: type[Plugin]) -> None:
    """The plugin's parameter model derives from ``sphfw.sdk.Parameters`` and refuses a key it
    does not define (a misspelt parameter in a config is an error, not silently ignored)."""
    assert issubclass(cls.Parameters, Parameters), \
        f"{cls.__name__}.Parameters must derive from sphfw.sdk.Parameters"
    try:
        cls.Parameters.model_validate({UNKNOWN_KEY: 1.0})
    except ValidationError as exc:
        extra = [e for e in exc.errors() if e["type"] == "extra_forbidden" and e["loc"] == (UNKNOWN_KEY,)]
        assert extra, f"{cls.__name__}.Parameters did not name the unknown key: {exc}"
    else:
        raise AssertionError(f"{cls.__name__}.Parameters accepted the unknown key {UNKNOWN_KEY!r}")


def check_kernel_class(cls: type[KernelPlugin]) -> None:
    """What the assembler takes from a kernel class: the family, a positive support, numba
    ``shape`` and ``dshape`` (and ``dshape_over_q`` if given) and a default ``h_factor``."""
    assert isinstance(cls, type) and issubclass(cls, KernelPlugin), f"{cls!r} is not a KernelPlugin subclass"
    assert cls.family == "kernel", f"{cls.__name__}.family is {cls.family!r}, not 'kernel'"
    assert math.isfinite(cls.support) and cls.support > 0.0, f"{cls.__name__}.support is {cls.support!r}"
    for attr in ("shape", "dshape", "dshape_over_q"):
        raw = inspect.getattr_static(cls, attr, None)
        if raw is None and attr == "dshape_over_q":
            continue
        # a numba dispatcher set without staticmethod would bind as a method (kernel.shape(q, dim)
        # would pass the kernel as q); py_func marks an @njit dispatcher
        assert isinstance(raw, staticmethod) and hasattr(raw.__func__, "py_func"), \
            f"{cls.__name__}.{attr} must be an @njit function set with staticmethod(...)"
    field = cls.Parameters.model_fields.get("h_factor")
    assert field is not None and not field.is_required(), \
        f"{cls.__name__}.Parameters needs an h_factor field with a default (sphfw sets h = h_factor dx)"
    check_parameters_reject_unknown_keys(cls)


def check_normalisation(kernel: KernelPlugin, dim: int) -> None:
    """The kernel integrates to 1 over its support, to 1e-12."""
    sphere = {1: lambda q: 2.0, 2: lambda q: 2.0 * math.pi * q, 3: lambda q: 4.0 * math.pi * q * q}[dim]
    sigma = kernel.normalisation(dim)
    # Quadrature over the support in the radial variable, with breakpoints at the spline knots
    # (the integers below the support); the truncation is the upper limit.
    total, _ = integrate.quad(lambda q: sigma * kernel.shape(q, dim) * sphere(q), 0.0, kernel.support,
                              points=knots(kernel)[:-1] or None, limit=200, epsabs=1e-13, epsrel=1e-13)
    assert _close(total, 1.0, abs_=1e-12), f"{_label(kernel)} in {dim}D integrates to {total}"


def check_derivative(kernel: KernelPlugin, dim: int) -> None:
    """dshape equals central differences of shape, to 1e-6, at 57 points of the support."""
    eps = 1e-6
    points = [q for q in np.linspace(0.01, kernel.support - 0.01, 57)
              if all(abs(q - k) > 1e-3 for k in knots(kernel))]
    assert len(points) > 50
    for q in points:
        fd = (kernel.shape(q + eps, dim) - kernel.shape(q - eps, dim)) / (2 * eps)
        # Central differences, kept away from knots and from the truncation (where the Gaussian
        # jumps): error O(eps^2) from truncation, O(1e-16 f / eps) from round-off.
        assert _close(kernel.dshape(q, dim), fd, abs_=1e-6), f"{_label(kernel)} {dim}D at q={q}"


def check_dshape_over_q(kernel: KernelPlugin, dim: int) -> None:
    """If the kernel gives dshape_over_q: equal to dshape(q) / q, finite at q = 0."""
    if kernel.dshape_over_q is None:
        return
    # the division-free form the pair loops use instead of dshape(q) / r: the same numbers to
    # round-off (a few ulps of the polynomials), finite at q = 0, zero beyond the support
    for q in np.linspace(1e-3, kernel.support * 1.2, 401):
        expected = kernel.dshape(q, dim) / q
        assert _close(kernel.dshape_over_q(q, dim), expected, rel=1e-12, abs_=1e-300), \
            f"{_label(kernel)} {dim}D at q={q}"
    at_zero = kernel.dshape_over_q(0.0, dim)
    assert math.isfinite(at_zero), f"{_label(kernel)} {dim}D: dshape_over_q(0) = {at_zero}"
    assert _close(at_zero, kernel.dshape(1e-7, dim) / 1e-7, rel=1e-5, abs_=1e-12), \
        f"{_label(kernel)} {dim}D: dshape_over_q(0) = {at_zero}, dshape(q)/q -> {kernel.dshape(1e-7, dim) / 1e-7}"


def check_compact_positive_decreasing(kernel: KernelPlugin, dim: int) -> None:
    """shape and dshape are 0 from the support on; shape is non-negative and non-increasing."""
    q = np.linspace(0.0, kernel.support * 1.5, 301)
    w = np.array([kernel.shape(v, dim) for v in q])
    dw = np.array([kernel.dshape(v, dim) for v in q])
    outside = q >= kernel.support
    assert np.all(w[outside] == 0.0), f"{_label(kernel)} {dim}D: shape is not 0 beyond the support"
    assert np.all(dw[outside] == 0.0), f"{_label(kernel)} {dim}D: dshape is not 0 beyond the support"
    assert np.all(w >= 0.0), f"{_label(kernel)} {dim}D: shape < 0 at q = {q[w < 0.0]}"
    assert np.all(np.diff(w) <= 1e-15), f"{_label(kernel)} {dim}D: shape increases at q = {q[1:][np.diff(w) > 1e-15]}"


def check_symmetry(kernel: KernelPlugin, dim: int) -> None:
    """W_ij = W_ji and grad_i W_ij = -grad_j W_ji, with h_ij = (h_i + h_j)/2 as the assembler uses,
    for 200 random pairs inside the support; grad_i W_ij points from i towards j (W decreases)."""
    rng = np.random.default_rng(3)
    for _ in range(200):
        h_i, h_j = rng.uniform(0.8, 1.2, 2)
        h_ij, h_ji = 0.5 * (h_i + h_j), 0.5 * (h_j + h_i)
        x_i = rng.uniform(-1.0, 1.0, dim)
        direction = rng.normal(size=dim)
        x_j = x_i + direction / np.linalg.norm(direction) * rng.uniform(0.0, kernel.support * 0.8)
        w_ij, grad_ij = w_and_gradw(kernel, x_i - x_j, h_ij, dim)
        w_ji, grad_ji = w_and_gradw(kernel, x_j - x_i, h_ji, dim)
        where = f"{_label(kernel)} {dim}D, x_i - x_j = {x_i - x_j}, h = {h_ij}"
        assert w_ij == w_ji and w_ij > 0.0, f"{where}: W_ij = {w_ij}, W_ji = {w_ji}"
        assert np.array_equal(grad_ij, -grad_ji), f"{where}: grad_i W_ij = {grad_ij}, grad_j W_ji = {grad_ji}"
        assert float(np.dot(grad_ij, x_i - x_j)) <= 0.0, f"{where}: grad_i W_ij = {grad_ij} points away from j"


def check_consistency_with_summation_density_volumes(kernel: KernelPlugin, dim: int) -> None:
    """Zeroth and first moments below 2e-2 with summation-density volumes on a lattice jittered
    by +-2 % dx.

    Particle volumes m_j/rho_j, rho_j = sum_k m_k W_jk the summation density (self term
    included), on a lattice jittered by up to +-2 % dx (fixed seed), for the 3^D particles at the
    centre (their neighbours have full support): the zeroth moment sum_j V_j W_ij - 1 and the
    first moment sum_j V_j (x_j - x_i) W_ij / h. On the regular lattice both are exactly 0 for
    any kernel (all rho_j equal, lattice symmetric); with disorder, uncorrected SPH is not
    consistent and both grow linearly with the jitter amplitude (measured: at most 0.39 and
    0.46 times the amplitude for the built-in kernels at their defaults, 7.8e-3 and 9.1e-3 at
    +-2 %; 10 times smaller at +-0.2 %). The bound is the amplitude itself, 2e-2. Summation
    density without the self term fails the zeroth moment by 9e-2 or more.
    """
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
        assert zeroth < jitter, f"{_label(kernel)} {dim}D particle {i}: sum V W - 1 = {zeroth:.3g}"
        assert first < jitter, f"{_label(kernel)} {dim}D particle {i}: |sum V (x_j - x_i) W| / h = {first:.3g}"


def check_consistency_with_lattice_volumes(kernel: KernelPlugin, dim: int) -> None:
    """First moment 0 to 1e-12 and zeroth moment within 1e-2 of 1 on the regular lattice.

    Exact volumes dx^D on the regular lattice, for the particle at the centre (full support).
    First moment: zero by the lattice's symmetry, to round-off. Zeroth moment: the lattice sum
    differs from the integral (1) by the kernel's aliasing error at the lattice wavenumbers
    2 pi/dx (Poisson summation), of order 1e-3 to 1e-2 at h = 1.3 - 1.5 dx for the B-spline and
    Wendland kernels and smaller for the wide ones; measured values in docs/theory.md (at most
    5.1e-3, Wendland C2 in 2D). A kernel with a constant 2 % off fails.
    """
    dx = 0.1
    h = kernel.h_factor * dx
    x, _ = lattice(math.ceil(kernel.support * kernel.h_factor) + 1, dim, dx)
    r = np.linalg.norm(x, axis=1)
    vw = dx**dim * kernel_values(kernel, r, h, dim)
    first = float(np.linalg.norm(vw @ x)) / h
    zeroth = abs(vw.sum() - 1.0)
    assert first < 1e-12, f"{_label(kernel)} {dim}D: |sum dx^D (x_j - x_i) W| / h = {first:.3g}"
    assert zeroth < 1e-2, f"{_label(kernel)} {dim}D: sum dx^D W - 1 = {zeroth:.3g}"


KERNEL_CHECKS: tuple[Callable[[KernelPlugin, int], None], ...] = (
    check_normalisation,
    check_derivative,
    check_dshape_over_q,
    check_compact_positive_decreasing,
    check_symmetry,
    check_consistency_with_summation_density_volumes,
    check_consistency_with_lattice_volumes,
)
"""The checks of one kernel in one dimension, in the order :func:`check_kernel` runs them."""


def check_kernel(cls: type[KernelPlugin], params: Mapping[str, Any] | None = None,
                 dimensions: tuple[int, ...] = DIMENSIONS) -> None:
    """Every property sphfw requires of a kernel, for the kernel built from ``params`` (its
    defaults if None) in each of ``dimensions``: :func:`check_kernel_class`, then each of
    :data:`KERNEL_CHECKS`. Raises AssertionError at the first that fails."""
    check_kernel_class(cls)
    kernel = make_kernel(cls, params)
    for dim in dimensions:
        for check in KERNEL_CHECKS:
            check(kernel, dim)


OSCILLATOR_OMEGA = 2.0 * math.pi
"""Angular frequency of the harmonic oscillator the integrator checks step (one period per unit time)."""


def _oscillator() -> State:
    """Particles with x'' = -omega^2 x, x(0) = 1, v(0) = 0, and an evolved q with q' = v (q = x - 1 + q0)."""
    n = 3
    fields = {"x": np.ones((n, 1)), "v": np.zeros((n, 1)), "q": np.full(n, 5.0), "kind": np.full(n, FLUID),
              "id": np.arange(n)}
    state = State(fields, {"dv": np.zeros((n, 1)), "dq": np.zeros(n)}, {"q": "dq"})
    _oscillator_rates(state)
    return state


def _oscillator_rates(state: State) -> None:
    state.rates["dv"][:] = -OSCILLATOR_OMEGA**2 * state.fields["x"]
    state.rates["dq"][:] = state.fields["v"][:, 0]


def integrator_error(integrator: IntegratorPlugin, steps_per_period: int, periods: float = 2.0) -> float:
    """The largest error of x, v / omega and an evolved field q after ``periods`` periods of the
    oscillator x'' = -omega^2 x (q' = v), at ``steps_per_period`` steps a period."""
    state = _oscillator()
    dt = 1.0 / steps_per_period
    for k in range(int(periods * steps_per_period)):
        integrator.step(state, dt, _oscillator_rates)
        state.step = k + 1
        _oscillator_rates(state)  # the rates of the new state, as the run loop's refresh gives them
    exact_x, exact_v = np.cos(OSCILLATOR_OMEGA * periods), -OSCILLATOR_OMEGA * np.sin(OSCILLATOR_OMEGA * periods)
    f = state.fields
    return float(max(abs(f["x"][0, 0] - exact_x), abs(f["v"][0, 0] - exact_v) / OSCILLATOR_OMEGA,
                     abs(f["q"][0] - (exact_x - 1.0 + 5.0))))


def check_integrator_order(cls: type[IntegratorPlugin], order: int, params: Mapping[str, Any] | None = None,
                           steps: tuple[int, ...] = (256, 512, 1024), tolerance: float = 0.3) -> None:
    """The integrator's error on the harmonic oscillator falls at its formal ``order`` as dt halves
    (each slope within ``tolerance``), for x, v and a third evolved field alike. The default dt
    of 1/256 to 1/1024 of the period is small enough for the asymptotic slope and large enough that
    a fourth-order scheme's error (1.5e-10 at 1/1024) stays above round-off."""
    check_parameters_reject_unknown_keys(cls)
    integrator = cls(cls.Parameters.model_validate(dict(params or {})))
    errors = np.array([integrator_error(integrator, n) for n in steps])
    slopes = np.log2(errors[:-1] / errors[1:])
    assert np.all(np.abs(slopes - order) < tolerance), \
        f"{cls.__name__}: errors {errors.tolist()} at {list(steps)} steps a period fall at slopes {slopes.tolist()}, " \
        f"not {order}"


def check_eos_round_trip(eos: EOSPlugin, ctx: SceneContext, pressures: np.ndarray, rel: float = 1e-10,
                         abs_: float = 1e-6) -> None:
    """The density (and energy) ``initial_state`` gives for each gauge pressure makes the EOS's own
    particle term return that pressure plus the background, and a positive sound speed where the
    pressure is positive; for an EOS whose first term computes ``p`` (not one that evolves it)."""
    term = eos.terms()[0]
    assert "p" in term.writes, f"{type(eos).__name__}: its first term does not compute p (an evolved pressure)"
    n = len(pressures)
    rho, e = eos.initial_state(np.full(n, ctx.rho0), pressures, ctx)
    arrays = {"rho": rho, "e": e}
    params = term_parameters(eos, ctx)
    values = [term.python_function(i, *(arrays[name] for name in term.reads), params) for i in range(n)]
    p, c = np.array([v[0] for v in values]), np.array([v[1] for v in values])
    background = getattr(eos.params, "background_pressure", 0.0)
    expected = pressures + background
    bad = np.abs(p - expected) > np.maximum(rel * np.abs(expected), abs_)
    assert not bad.any(), f"{type(eos).__name__}: p {p[bad].tolist()} for the gauge pressures {pressures[bad].tolist()}"
    assert np.all(c[pressures > 0.0] > 0.0), f"{type(eos).__name__}: a sound speed not positive: {c.tolist()}"


PAIR_SCALES = {"rho": 1000.0, "p": 1.0e4, "c": 40.0, "m": 0.4, "h": 0.026, "e": 1.0e5}
"""Typical magnitudes of the core scalar fields in the two-particle states of the pair checks."""


def pair_fields(plugin: Plugin, term: Term, rng: np.random.Generator, dim: int,
                at_rest: bool = False) -> list[np.ndarray]:
    """The arrays named in ``term.reads`` for two particles, 0 (i) and 1 (j), in plausible ranges:
    random, or ``at_rest``: one uniform state at rest (i and j equal, zero velocities and zero
    auxiliary fields, which are the gradients and stresses of a uniform state). Particle 1 is a
    wall particle for a ``fluid_wall`` term, fluid otherwise."""
    aux = {spec.name: spec for spec in plugin.auxiliary_fields()}
    arrays = []
    for name in term.reads:
        if name in VECTOR_FIELDS:
            arrays.append(np.zeros((2, dim)) if at_rest and name == "v" else rng.normal(size=(2, dim)))
        elif name == "kind":
            arrays.append(np.array([FLUID, BOUNDARY if term.pairs == "fluid_wall" else FLUID]))
        elif name in aux:
            shape = (2, *aux[name].components(dim))
            arrays.append(np.zeros(shape) if at_rest else rng.uniform(0.5, 1.5, size=shape))
        else:
            scale = PAIR_SCALES.get(name, 1.0)
            arrays.append(np.full(2, scale) if at_rest else scale * rng.uniform(0.8, 1.2, size=2))
    return arrays


def _pair_vectors(rng: np.random.Generator, dim: int, h: float, at_rest: bool) -> tuple[np.ndarray, ...]:
    """x_ij, v_ij and a kernel gradient of a pair (grad_i W_ij = -x_ij F(r) with F > 0)."""
    xij = rng.normal(size=dim) * h
    vij = np.zeros(dim) if at_rest else rng.normal(size=dim)
    return xij, vij, -xij * rng.uniform(1.0e3, 1.0e4)


def _pair_rate(term: Term, i: int, j: int, xij: np.ndarray, vij: np.ndarray, gradw: np.ndarray, w: float,
               arrays: list[np.ndarray], params: tuple[float, ...]) -> np.ndarray | float:
    """The term's contribution to particle i's rate from j: the vector for ``dv`` and ``dx`` (either
    form), the number for a scalar rate."""
    value = term.python_function(i, j, float(np.linalg.norm(xij)), w, tuple(xij), tuple(vij), tuple(gradw),
                                 *arrays, params)
    if term.target not in VECTOR_RATES:
        return float(value)
    dim = len(xij)
    if term.dv_form == "vector":
        return np.asarray(value[:dim], dtype=float)
    a, b, c = value
    return a * gradw + b * xij + c * vij


def _force_terms(plugin: Plugin, target: str | None = None) -> list[Term]:
    return [t for t in plugin.terms() if t.stage == "force" and t.pairs == "interior"
            and (target is None or t.target == target)]


def check_pair_momentum(plugin: Plugin, ctx: SceneContext, rel: float = 1.0e-12, trials: int = 20,
                        seed: int = 0) -> None:
    """Every ``dv`` pair term of the plugin conserves linear momentum pair by pair: the force of j on
    i and of i on j cancel, m_i a_ij + m_j a_ji = 0 (Newton's third law: the symmetric momentum
    equation, review eq 17, conserves momentum exactly because its pair terms do), for random
    two-particle states."""
    terms = _force_terms(plugin, "dv")
    assert terms, f"{type(plugin).__name__} has no dv pair term"
    rng = np.random.default_rng(seed)
    params = term_parameters(plugin, ctx, dt=1.0e-4)
    for term in terms:
        forced = 0
        for _ in range(trials):
            arrays = pair_fields(plugin, term, rng, ctx.dimension)
            m = arrays[term.reads.index("m")] if "m" in term.reads else np.ones(2)
            xij, vij, gradw = _pair_vectors(rng, ctx.dimension, ctx.h, at_rest=False)
            w = float(rng.uniform(0.1, 10.0))
            on_i = m[0] * _pair_rate(term, 0, 1, xij, vij, gradw, w, arrays, params)
            on_j = m[1] * _pair_rate(term, 1, 0, -xij, -vij, -gradw, w, arrays, params)
            scale = float(np.abs(on_i).max())  # zero for some states: an artificial viscosity's receding pairs
            forced += scale > 0.0
            assert np.abs(on_i + on_j).max() <= rel * scale, \
                f"{type(plugin).__name__}.{term.python_function.__name__}: m_i a_ij + m_j a_ji = {on_i + on_j} " \
                f"for a pair force of {on_i}"
        assert forced, f"{type(plugin).__name__}.{term.python_function.__name__}: no force in {trials} random states"


def check_zero_at_rest(plugin: Plugin, ctx: SceneContext, trials: int = 5, seed: int = 0) -> None:
    """Every pair term of the plugin adds nothing in a uniform state at rest (equal fields of i and
    j, no velocities, zero auxiliary fields): a viscosity, a diffusion, a conduction or a
    continuity rate that moves a fluid at rest would drive it."""
    terms = _force_terms(plugin)
    assert terms, f"{type(plugin).__name__} has no pair term"
    rng = np.random.default_rng(seed)
    params = term_parameters(plugin, ctx, dt=1.0e-4)
    for term in terms:
        for _ in range(trials):
            arrays = pair_fields(plugin, term, rng, ctx.dimension, at_rest=True)
            xij, vij, gradw = _pair_vectors(rng, ctx.dimension, ctx.h, at_rest=True)
            rate = _pair_rate(term, 0, 1, xij, vij, gradw, float(rng.uniform(0.1, 10.0)), arrays, params)
            assert np.all(np.asarray(rate) == 0.0), \
                f"{type(plugin).__name__}.{term.python_function.__name__}: {rate} at rest"


def check_directions(plugin: Plugin, ctx: SceneContext, trials: int = 50, seed: int = 0) -> None:
    """Every ``dv`` or ``dx`` pair term of the plugin in the coefficients form returns exactly 0.0
    for the vectors it leaves out of ``Term.directions`` (the generated loop multiplies only the
    declared ones, so a coefficient left out would be dropped silently), and something non-zero
    along each declared one, over random pair states."""
    terms = [t for t in plugin.terms() if t.stage == "force" and t.target in VECTOR_RATES
             and t.dv_form == "coefficients"]
    assert terms, f"{type(plugin).__name__} has no pair term in the coefficients form"
    rng = np.random.default_rng(seed)
    params = term_parameters(plugin, ctx, dt=1.0e-4)
    for term in terms:
        name = f"{type(plugin).__name__}.{term.python_function.__name__}"
        returned = np.zeros(len(DIRECTIONS))
        for _ in range(trials):
            xij, vij, gradw = _pair_vectors(rng, ctx.dimension, ctx.h, at_rest=False)
            w = float(rng.uniform(0.1, 10.0))
            coefficients = term.python_function(0, 1, float(np.linalg.norm(xij)), w, tuple(xij), tuple(vij),
                                                tuple(gradw), *pair_fields(plugin, term, rng, ctx.dimension), params)
            for k, direction in enumerate(DIRECTIONS):
                assert direction in term.directions or coefficients[k] == 0.0, \
                    f"{name}: a non-zero coefficient of {direction}, which its directions leave out"
            returned += np.abs(np.asarray(coefficients, dtype=float))
        silent = [d for d in term.directions if returned[DIRECTIONS.index(d)] == 0.0]
        assert not silent, f"{name}: always 0 along the declared {silent}"
