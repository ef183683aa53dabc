"""A plugin package outside sphfw is discovered through its entry point and runs from YAML."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from conftest import small_tank

PACKAGE = Path(__file__).parent / "third_party" / "sphfw_example_kernel"


@pytest.fixture(scope="module")
def plugin_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Install the example package into a folder of its own (kept off the test environment)."""
    target = tmp_path_factory.mktemp("site")
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-build-isolation", "--target", str(target), str(PACKAGE)],
        check=True,
    )
    return target


def sphfw(plugin_path: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(plugin_path), os.environ.get("PYTHONPATH", "")]))
    return subprocess.run([sys.executable, "-m", "sphfw", *args], capture_output=True, text=True, env=env)


def test_third_party_kernel_is_listed(plugin_path: Path) -> None:
    proc = sphfw(plugin_path, "plugins")
    assert proc.returncode == 0, proc.stderr
    line = next(line for line in proc.stdout.splitlines() if "example_lucy" in line)
    assert "[sphfw-example-kernel]" in line and "h_factor=2.6" in line


def test_third_party_kernel_runs_from_yaml(plugin_path: Path, tmp_path: Path) -> None:
    data = small_tank(dx=0.1, kernel={"name": "example_lucy", "h_factor": 2.6})
    data["run"]["max_steps"] = 20
    path = tmp_path / "lucy.yaml"
    path.write_text(yaml.safe_dump(data))
    proc = sphfw(plugin_path, "run", str(path), "-o", str(tmp_path / "out"))
    assert proc.returncode == 0, proc.stderr
    assert "example_lucy" in (tmp_path / "out" / "config.yaml").read_text()
    schema = sphfw(plugin_path, "schema")
    assert '"const": "example_lucy"' in schema.stdout


def test_without_the_package_the_name_is_unknown(tmp_path: Path) -> None:
    data = small_tank(kernel="example_lucy")
    path = tmp_path / "lucy.yaml"
    path.write_text(yaml.safe_dump(data))
    proc = subprocess.run([sys.executable, "-m", "sphfw", "validate", str(path)], capture_output=True, text=True)
    assert proc.returncode == 2 and "unknown kernel plugin 'example_lucy'" in proc.stderr
