"""``sphfw new-plugin --family kernel NAME`` writes a package that installs, passes its own tests and
runs from YAML; every other family's package passes its own tests too and imports nothing of
sphfw but ``sphfw.sdk``; bad names and existing folders exit 2; plugins/sphfw_example_kernel is
its output."""
from __future__ import annotations

import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner
from test_registry import imported_modules
from test_third_party import PACKAGE, install, sphfw, with_site

from sphfw.cli import main
from sphfw.registry import get_registry
from sphfw.scaffold import SCAFFOLD_FAMILIES, new_plugin, render

NAME = "my_kernel"
IGNORED = {"__pycache__", ".pytest_cache", ".ruff_cache"}
"""Folders a test run, an import or a lint run may leave in a package; not the scaffold's output."""


def files_in(folder: Path) -> dict[str, str]:
    """Every file under ``folder`` (path relative to it -> text), caches left out."""
    return {p.relative_to(folder).as_posix(): p.read_text(encoding="utf-8") for p in sorted(folder.rglob("*"))
            if p.is_file() and not IGNORED & set(p.relative_to(folder).parts)}


def package_tests(package: Path, site: Path) -> subprocess.CompletedProcess[str]:
    """Run a plugin package's own tests against its installed copy in ``site``, with the package's
    pytest configuration (-c), not the repository's (which adds -n auto), in one process."""
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-c", str(package / "pyproject.toml"), "--rootdir", str(package),
         "-p", "no:cacheprovider", "-p", "no:xdist", "-q", str(package / "tests")],
        cwd=package, capture_output=True, text=True, env=with_site(site), check=False,
    )


@pytest.fixture(scope="module")
def generated(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, subprocess.CompletedProcess[str]]:
    """(package folder, folder it is installed in, the command's result): written once per module."""
    parent = tmp_path_factory.mktemp("new_plugin")
    proc = subprocess.run([sys.executable, "-m", "sphfw", "new-plugin", "--family", "kernel", NAME], cwd=parent,
                          capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    return parent / NAME, install(parent / NAME, tmp_path_factory.mktemp("site")), proc


def test_writes_the_package_with_its_entry_point(generated: tuple[Path, Path, subprocess.CompletedProcess[str]]) -> None:
    package, _, proc = generated
    written = files_in(package)
    assert written == render("kernel", NAME)
    assert sorted(written) == sorted(["pyproject.toml", "README.md", f"src/{NAME}/__init__.py", f"src/{NAME}/kernel.py",
                                      f"tests/test_{NAME}.py", "tests/test_entry_point.py", f"{NAME}.yaml"])
    assert proc.stdout.split() == [str(Path(NAME) / path) for path in render("kernel", NAME)]
    project = tomllib.loads(written["pyproject.toml"])
    assert project["project"]["entry-points"]["sphfw.kernel"] == {NAME: f"{NAME}.kernel:MyKernel"}
    assert project["tool"]["hatch"]["build"]["targets"]["wheel"]["packages"] == [f"src/{NAME}"]


def test_package_passes_its_own_tests(generated: tuple[Path, Path, subprocess.CompletedProcess[str]]) -> None:
    package, site, _ = generated
    proc = package_tests(package, site)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "3 passed" in proc.stdout, proc.stdout  # the kernel checks, the entry point, and sphfw finding it


def test_example_config_runs_with_the_new_kernel(generated: tuple[Path, Path, subprocess.CompletedProcess[str]],
                                                 tmp_path: Path) -> None:
    package, site, _ = generated
    out = tmp_path / "out"
    proc = sphfw(site, "run", str(package / f"{NAME}.yaml"), "-o", str(out), "--set", "run.max_steps=30", "--no-progress")
    assert proc.returncode == 0, proc.stderr
    assert "30 steps" in proc.stderr
    resolved = yaml.safe_load((out / "config.yaml").read_text())
    assert resolved["physics"]["kernel"] == {"name": NAME, "h_factor": 1.15}


def test_an_existing_folder_is_refused(generated: tuple[Path, Path, subprocess.CompletedProcess[str]]) -> None:
    package, _, _ = generated
    before = files_in(package)
    result = CliRunner().invoke(main, ["new-plugin", "--family", "kernel", NAME, "-o", str(package.parent)])
    assert result.exit_code == 2, result.output
    assert result.stderr.startswith("sphfw: error:") and "exists already" in result.stderr, result.stderr
    assert files_in(package) == before


@pytest.mark.parametrize(("name", "message"), [
    ("My-Kernel", "lower-case Python identifier"),
    ("2d_kernel", "lower-case Python identifier"),
    ("lambda", "lower-case Python identifier"),
    ("cubic_spline", "installed already, from sphfw"),  # registered by sphfw's own distribution
    ("json", "already importable"),  # a standard-library module
])
def test_a_bad_name_is_refused(name: str, message: str, tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["new-plugin", "--family", "kernel", name, "-o", str(tmp_path)])
    assert result.exit_code == 2, result.output
    assert result.stderr.startswith("sphfw: error:") and message in result.stderr, result.stderr
    assert not any(tmp_path.iterdir())


def test_a_family_without_a_template_is_a_usage_error(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["new-plugin", "--family", "drift_forces", NAME, "-o", str(tmp_path)])
    assert result.exit_code == 2 and "'drift_forces' is not" in result.stderr


def test_every_standard_family_has_a_scaffold() -> None:
    standard = [key for key, family in get_registry().families.items() if family.base.__module__ == "sphfw.plugin"]
    assert list(SCAFFOLD_FAMILIES) == standard  # in rank order, as the example configs list physics


@pytest.fixture(scope="module")
def every_family(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The package of plugin ``my_<family>`` for every family, written by ``new_plugin`` into one
    folder ``packages``: family -> package folder. The folder above it is the tests' rootdir:
    pytest's importlib mode names a test module by its path below the rootdir, and a name starting
    with a package's (``my_kernel.tests...``) would shadow that package."""
    parent = tmp_path_factory.mktemp("scaffolds") / "packages"
    return {family: new_plugin(family, f"my_{family}", parent)[0] for family in SCAFFOLD_FAMILIES}


def test_every_familys_package_passes_its_own_tests(every_family: dict[str, Path]) -> None:
    """All packages' tests in one process, uninstalled: each package's src/ on PYTHONPATH, the
    first package's pytest configuration (-c), not the repository's (which adds -n auto)."""
    packages = list(every_family.values())
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1",
               PYTHONPATH=os.pathsep.join([*(str(p / "src") for p in packages), os.environ.get("PYTHONPATH", "")]))
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "no:xdist", "--import-mode=importlib",
         "-c", str(packages[0] / "pyproject.toml"), "--rootdir", str(packages[0].parents[1]),
         *(str(p / "tests") for p in packages)],
        cwd=packages[0].parents[1], capture_output=True, text=True, env=env, check=False,
    )
    assert proc.returncode == 0, proc.stdout[-20000:] + proc.stderr
    passed = re.search(r"(\d+) passed", proc.stdout)
    assert passed and int(passed.group(1)) >= 2 * len(packages), proc.stdout  # the entry point and the plugin's own
    # the one test each package skips uninstalled: sphfw finding the plugin through its entry point
    assert f"{len(packages)} skipped" in proc.stdout, proc.stdout


def test_every_familys_plugin_imports_nothing_of_sphfw_but_its_sdk(every_family: dict[str, Path]) -> None:
    """The generated modules and tests use sphfw's plugin API only (``sphfw.sdk``, ``sphfw.sdk.testing``,
    ``sphfw.sdk.neighbours``), never a core module or the standard plugins (``sphfw_std``)."""
    offenders = [f"{path.relative_to(package.parent)}: {name}" for package in every_family.values()
                 for path in sorted(package.rglob("*.py")) for name in imported_modules(path)
                 if name.split(".")[0] in ("sphfw_std", "plugins")
                 or (name.split(".")[0] == "sphfw" and name != "sphfw.sdk" and not name.startswith("sphfw.sdk."))]
    assert not offenders
    for family, package in every_family.items():
        module = package / "src" / package.name / f"{family}.py"
        assert any(name.startswith("sphfw.sdk") for name in imported_modules(module)), module


def test_the_example_package_is_the_scaffold_output_for_its_name() -> None:
    # regenerate with `rm -rf plugins/sphfw_example_kernel && sphfw new-plugin --family kernel sphfw_example_kernel -o plugins`
    assert files_in(PACKAGE) == render("kernel", PACKAGE.name)


def test_a_new_family_package_declares_it_passes_its_tests_and_lists_it(tmp_path: Path) -> None:
    """``--new-family KEY NAME``: a package declaring family KEY and its plugin NAME, whose own
    tests (the entry points, and a block accelerated by the plugin against v = a t) pass once it
    is installed, with nothing under sphfw/ changed for the family."""
    proc = subprocess.run([sys.executable, "-m", "sphfw", "new-plugin", "--new-family", "drift_forces", "steady_push"],
                          cwd=tmp_path, capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    package = tmp_path / "steady_push"
    project = tomllib.loads((package / "pyproject.toml").read_text())["project"]["entry-points"]
    assert project["sphfw.families"] == {"drift_forces": "steady_push.family:DRIFT_FORCES"}
    assert project["sphfw.drift_forces"] == {"steady_push": "steady_push.steady_push:SteadyPush"}
    site = install(package, tmp_path / "site")
    own = package_tests(package, site)
    assert own.returncode == 0 and "2 passed" in own.stdout, own.stdout + own.stderr
    listing = sphfw(site, "plugins")
    assert "drift_forces: accelerations added to the momentum equation (any number) (a list: any number of them)" \
        in listing.stdout.splitlines()


@pytest.mark.parametrize(("args", "message"), [
    (["--new-family", "kernel", "my_thing"], "family 'kernel' is declared already"),
    (["--new-family", "Bad-Key", "my_thing"], "family name 'Bad-Key'"),
    (["--family", "kernel", "--new-family", "extra", "my_thing"], "give one of --family"),
    (["my_thing"], "give one of --family"),
])
def test_a_new_family_needs_a_free_key_and_one_choice(args: list[str], message: str, tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["new-plugin", *args, "-o", str(tmp_path)])
    assert result.exit_code == 2 and message in result.stderr, result.stderr
    assert not any(tmp_path.iterdir())
