"""sphfw.sdk.testing's kernel checks pass for a built-in kernel and catch each kind of broken one
(so the test ``sphfw new-plugin`` writes, which runs them, can fail)."""
from __future__ import annotations

from typing import Any, ClassVar

import pytest
from numba import njit
from pydantic import ConfigDict

from sphfw.plugin import KernelPlugin, Parameters
from sphfw.registry import get_registry
from sphfw.sdk import testing

GOOD: type[KernelPlugin] = get_registry().get("kernel", "wendland_c2").cls
good_shape = GOOD.shape
good_dshape = GOOD.dshape
good_dshape_over_q = GOOD.dshape_over_q


@njit
def steeper_dshape(q, dim):  # type: ignore[no-untyped-def]
    return 1.01 * good_dshape(q, dim)


@njit
def steeper_dshape_over_q(q, dim):  # type: ignore[no-untyped-def]
    return 1.01 * good_dshape_over_q(q, dim)


@njit
def lowered_shape(q, dim):  # type: ignore[no-untyped-def]
    # negative near the edge of the support
    return good_shape(q, dim) - 1e-3 if q < 2.0 else 0.0


@njit
def reversed_shape(q, dim):  # type: ignore[no-untyped-def]
    # increasing from 0 to W(0) at the support, then 0
    return good_shape(2.0 - q, dim) if q < 2.0 else 0.0


@njit
def narrow_shape(q, dim):  # type: ignore[no-untyped-def]
    # zero from q = 1 on while the class says support 2: pairs inside the support get no weight
    return good_shape(2.0 * q, dim)


@njit
def dshape_beyond_support(q, dim):  # type: ignore[no-untyped-def]
    return good_dshape(q, dim) if q < 2.0 else -1e-3


class Narrow(Parameters):
    # support radius 1.4 dx: too few neighbours for first-order consistency on a disordered lattice
    h_factor: float = 0.7


class ExtraIgnored(Parameters):
    model_config = ConfigDict(extra="ignore")
    h_factor: float = 1.5


def variant(**attributes: Any) -> type[KernelPlugin]:
    """Wendland C2 with some attributes replaced (functions given bare are set as staticmethods)."""
    body = {k: staticmethod(v) if k in ("shape", "dshape", "dshape_over_q") and v is not None else v
            for k, v in attributes.items()}
    return type("Broken", (GOOD,), body)


class OffByTwoPercent(GOOD):  # type: ignore[misc, valid-type]
    def normalisation(self, dim: int) -> float:
        return 1.02 * super().normalisation(dim)


class BoundShape(GOOD):  # type: ignore[misc, valid-type]
    shape: ClassVar[Any] = good_shape  # a dispatcher without staticmethod binds as a method


def test_a_builtin_kernel_passes_every_check() -> None:
    testing.check_kernel(GOOD)


def test_a_kernel_in_the_wrong_family_fails() -> None:
    with pytest.raises(AssertionError, match="not a KernelPlugin subclass"):
        testing.check_kernel_class(Parameters)  # type: ignore[arg-type]


@pytest.mark.parametrize(("cls", "check", "message"), [
    pytest.param(OffByTwoPercent, testing.check_normalisation, "integrates to", id="normalisation"),
    pytest.param(OffByTwoPercent, testing.check_consistency_with_lattice_volumes, "sum dx", id="lattice_volumes"),
    pytest.param(variant(Parameters=Narrow), testing.check_consistency_with_summation_density_volumes,
                 r"sum V \(x_j - x_i\) W", id="summation_volumes"),
    pytest.param(variant(dshape=steeper_dshape, dshape_over_q=None), testing.check_derivative, "at q=", id="dshape"),
    pytest.param(variant(dshape_over_q=steeper_dshape_over_q), testing.check_dshape_over_q, "at q=",
                 id="dshape_over_q"),
    pytest.param(variant(shape=lowered_shape), testing.check_compact_positive_decreasing, "shape < 0", id="negative"),
    pytest.param(variant(shape=reversed_shape), testing.check_compact_positive_decreasing, "shape increases",
                 id="increasing"),
    pytest.param(variant(support=1.5), testing.check_compact_positive_decreasing,
                 "shape is not 0 beyond the support", id="shape_beyond_support"),
    pytest.param(variant(dshape=dshape_beyond_support, dshape_over_q=None), testing.check_compact_positive_decreasing,
                 "dshape is not 0 beyond the support", id="dshape_beyond_support"),
    pytest.param(variant(shape=narrow_shape), testing.check_symmetry, "W_ij = 0.0", id="zero_inside_support"),
])
def test_a_broken_kernel_fails_its_check(cls: type[KernelPlugin], check: Any, message: str) -> None:
    kernel = testing.make_kernel(cls)
    with pytest.raises(AssertionError, match=message):
        for dim in testing.DIMENSIONS:
            check(kernel, dim)
    with pytest.raises(AssertionError):  # the whole set stops at the first check that fails
        testing.check_kernel(cls)


def test_a_parameter_model_that_ignores_unknown_keys_fails() -> None:
    with pytest.raises(AssertionError, match="accepted the unknown key"):
        testing.check_kernel(variant(Parameters=ExtraIgnored))


def test_a_shape_without_staticmethod_fails() -> None:
    with pytest.raises(AssertionError, match="staticmethod"):
        testing.check_kernel(BoundShape)


def test_a_kernel_without_a_default_h_factor_fails() -> None:
    class NoDefault(Parameters):
        h_factor: float

    with pytest.raises(AssertionError, match="h_factor"):
        testing.check_kernel_class(variant(Parameters=NoDefault))
