"""sphfw's shared kernel properties (sphfw.sdk.testing.check_kernel) for sphfw_example_kernel."""
from __future__ import annotations

from sphfw.sdk.testing import check_kernel

from sphfw_example_kernel.kernel import SphfwExampleKernel


def test_kernel_has_the_properties_sphfw_requires() -> None:
    # normalised to 1 in 1D, 2D and 3D; dshape equal to finite differences of shape (and
    # dshape_over_q to dshape / q, if given); zero beyond the support, non-negative, decreasing;
    # symmetric in i and j; first-order consistent on a lattice; unknown parameters refused
    check_kernel(SphfwExampleKernel)
