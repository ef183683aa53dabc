"""sphfw-example-kernel: the sphfw kernel plugin ``sphfw_example_kernel`` (registered in pyproject.toml)."""
from __future__ import annotations

from .kernel import SphfwExampleKernel

__all__ = ["SphfwExampleKernel"]
