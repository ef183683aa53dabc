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


def fake_distribution(site: Path, name: str, entry_points: str, modules: dict[str, str]) -> None:
    """Install by hand (a .dist-info folder and its modules) a distribution ``name`` whose
    ``entry_points.txt`` is ``entry_points``."""
    info = site / f"{name.replace('-', '_')}-1.0.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(entry_points)
    for module, source in modules.items():
        (site / f"{module}.py").write_text(source)


BLOB = '''from sphfw.plugin import KernelPlugin


class Blob(KernelPlugin):
    """A kernel two distributions register under one name."""
'''


@pytest.fixture(scope="module")
def clashing_site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Third-party distributions that register kernel ``blob`` twice (fake-a and fake-b) and an
    eos ``shattered`` whose module fails to import (fake-broken)."""
    site = tmp_path_factory.mktemp("clashing")
    fake_distribution(site, "fake-a", "[sphfw.kernel]\nblob = fake_a:Blob\n", {"fake_a": BLOB})
    fake_distribution(site, "fake-b", "[sphfw.kernel]\nblob = fake_b:Blob\n", {"fake_b": BLOB})
    fake_distribution(site, "fake-broken", "[sphfw.eos]\nshattered = fake_broken:Shattered\n",
                      {"fake_broken": "raise ImportError('fake_broken needs libshatter, which is not installed')\n"})
    return site


def validate(site: Path, tmp_path: Path, **physics: object) -> subprocess.CompletedProcess[str]:
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(small_tank(**physics)))
    return sphfw(site, "validate", str(path))


def test_other_configs_ignore_a_duplicate_or_broken_plugin(clashing_site: Path, tmp_path: Path) -> None:
    """Other names of the same families (default kernel and eos) work, without a word about them."""
    proc = validate(clashing_site, tmp_path, eos={"name": "linear"})
    assert proc.returncode == 0, proc.stderr
    assert "blob" not in proc.stderr and "shattered" not in proc.stderr, proc.stderr


@pytest.mark.parametrize(("section", "message"), [
    ({"kernel": "blob"}, ("physics.kernel.name: kernel plugin 'blob' is registered twice: by fake-a (fake_a:Blob) "
                         "and by fake-b (fake_b:Blob); uninstall one of them")),
    ({"eos": "shattered"}, ("physics.eos.name: eos plugin 'shattered' from fake-broken is installed but failed to "
                           "load: ImportError: fake_broken needs libshatter")),
], ids=["duplicate", "broken"])
def test_a_config_naming_a_duplicate_or_broken_plugin_is_refused_saying_why(
        clashing_site: Path, tmp_path: Path, section: dict, message: str) -> None:
    proc = validate(clashing_site, tmp_path, **section)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert message in proc.stderr


def test_plugins_lists_everything_and_marks_the_broken_and_the_duplicates(clashing_site: Path) -> None:
    proc = sphfw(clashing_site, "plugins")
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert any(line.split()[:1] == ["wendland_c2"] for line in lines) and "eos: equation of state p(rho) or p(rho, e)" in lines
    assert "broken: eos plugin 'shattered' from fake-broken: ImportError: fake_broken needs libshatter, which is not " \
           "installed" in lines
    assert "duplicate: kernel plugin 'blob' is registered by fake-a (fake_a:Blob) and by fake-b (fake_b:Blob); a " \
           "config naming it is refused until one is uninstalled" in lines
