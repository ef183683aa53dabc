"""The package's entry point, as sphfw reads it.

The entry point in pyproject.toml names the plugin class, a ``KernelPlugin`` of family
``kernel`` whose parameters refuse unknown keys; once the package is installed
(``pip install -e .``), sphfw finds the plugin through it.

Run ``python -m pytest`` in this package's folder; the tests import the plugin from ``src/``, so
all but the last run before the package is installed.
"""
from __future__ import annotations

import importlib
import tomllib
from importlib import metadata
from pathlib import Path

import pytest
from sphfw.sdk import KernelPlugin, plugin_class
from sphfw.sdk.testing import check_parameters_reject_unknown_keys

from sphfw_example_kernel.kernel import SphfwExampleKernel

FAMILY = "kernel"
NAME = "sphfw_example_kernel"
PYPROJECT = Path(__file__).resolve().parents[1] / "pyproject.toml"


def test_the_entry_point_names_the_plugin_class() -> None:
    entry_points = tomllib.loads(PYPROJECT.read_text(encoding="utf-8"))["project"]["entry-points"]
    module, _, attribute = entry_points[f"sphfw.{FAMILY}"][NAME].partition(":")
    assert getattr(importlib.import_module(module), attribute) is SphfwExampleKernel
    assert issubclass(SphfwExampleKernel, KernelPlugin)
    assert SphfwExampleKernel.family == FAMILY
    check_parameters_reject_unknown_keys(SphfwExampleKernel)  # a misspelt parameter in a config is an error


def test_sphfw_finds_the_plugin_through_its_entry_point() -> None:
    try:
        metadata.distribution("sphfw-example-kernel")
    except metadata.PackageNotFoundError:
        pytest.skip("the package is not installed (pip install -e . registers its entry point)")
    assert plugin_class(FAMILY, NAME) is SphfwExampleKernel
