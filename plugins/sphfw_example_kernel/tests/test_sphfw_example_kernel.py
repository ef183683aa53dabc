"""sphfw's shared kernel properties (sphfw.sdk.testing.check_kernel) for sphfw_example_kernel, and its entry point.

Run ``python -m pytest`` in this package's folder once it is installed (``pip install -e .``):
the tests take the kernel the way sphfw does, through the entry point.
"""
from __future__ import annotations

from sphfw.sdk import KernelPlugin, plugin_class
from sphfw.sdk.testing import check_kernel

NAME = "sphfw_example_kernel"


def kernel_class() -> type[KernelPlugin]:
    return plugin_class("kernel", NAME)  # type: ignore[return-value]


def test_sphfw_finds_the_kernel_through_its_entry_point() -> None:
    cls = kernel_class()
    assert (cls.__module__, cls.__name__) == ("sphfw_example_kernel.kernel", "SphfwExampleKernel")


def test_kernel_has_the_properties_sphfw_requires() -> None:
    # normalised to 1 in 1D, 2D and 3D; dshape equal to finite differences of shape (and
    # dshape_over_q to dshape / q, if given); zero beyond the support, non-negative, decreasing;
    # symmetric in i and j; first-order consistent on a lattice; unknown parameters refused
    check_kernel(kernel_class())
