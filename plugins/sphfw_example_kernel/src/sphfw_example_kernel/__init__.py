"""The sphfw kernel plugin ``sphfw_example_kernel`` (its entry point is in pyproject.toml)."""
from __future__ import annotations

from .kernel import SphfwExampleKernel

__all__ = ["SphfwExampleKernel"]
