"""A plugin package outside sphfw is discovered through its entry point and runs from YAML:
plugins/sphfw_example_kernel, the output of ``sphfw new-plugin --family kernel
sphfw_example_kernel`` (tests/test_new_plugin.py holds the two equal and runs that output's own
tests)."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import xarray as xr
import yaml
from conftest import small_tank

PACKAGE = Path(__file__).resolve().parents[1] / "plugins" / "sphfw_example_kernel"
KERNEL = "sphfw_example_kernel"


def install(package: Path, target: Path) -> Path:
    """Install a plugin package into the folder ``target`` of its own (kept off the test
    environment: a process sees it with ``target`` on PYTHONPATH)."""
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-build-isolation", "--target", str(target), str(package)],
        check=True,
    )
    return target


def with_site(site: Path) -> dict[str, str]:
    """The environment of a process that sees the packages installed in ``site``; no bytecode
    written into a package's folder when its tests run there."""
    return dict(os.environ, PYTHONPATH=os.pathsep.join([str(site), os.environ.get("PYTHONPATH", "")]),
                PYTHONDONTWRITEBYTECODE="1")


def sphfw(plugin_path: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "sphfw", *args], capture_output=True, text=True, env=with_site(plugin_path),
                          check=False)


@pytest.fixture(scope="module")
def plugin_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return install(PACKAGE, tmp_path_factory.mktemp("site"))


def test_third_party_kernel_is_listed(plugin_path: Path) -> None:
    proc = sphfw(plugin_path, "plugins")
    assert proc.returncode == 0, proc.stderr
    line = next(line for line in proc.stdout.splitlines() if KERNEL in line)
    assert "[sphfw-example-kernel]" in line and "h_factor=1.15" in line


def test_third_party_kernel_runs_from_yaml(plugin_path: Path, tmp_path: Path) -> None:
    data = small_tank(dx=0.1, kernel={"name": KERNEL, "h_factor": 1.15})
    data["run"]["max_steps"] = 20
    path = tmp_path / "example.yaml"
    path.write_text(yaml.safe_dump(data))
    proc = sphfw(plugin_path, "run", str(path), "-o", str(tmp_path / "out"))
    assert proc.returncode == 0, proc.stderr
    assert KERNEL in (tmp_path / "out" / "config.yaml").read_text()
    with xr.open_dataset(tmp_path / "out" / "diagnostics.nc") as ds:  # the plugin's distribution is recorded
        assert json.loads(ds.attrs["versions"])["sphfw-example-kernel"] == "0.1.0"
    schema = sphfw(plugin_path, "schema")
    assert f'"const": "{KERNEL}"' in schema.stdout


def test_without_the_package_the_name_is_unknown(tmp_path: Path) -> None:
    data = small_tank(kernel=KERNEL)
    path = tmp_path / "example.yaml"
    path.write_text(yaml.safe_dump(data))
    proc = subprocess.run([sys.executable, "-m", "sphfw", "validate", str(path)], capture_output=True, text=True,
                          check=False)
    assert proc.returncode == 2 and f"unknown kernel plugin '{KERNEL}'" in proc.stderr
