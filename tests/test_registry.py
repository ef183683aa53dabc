"""Plugin discovery: lookups, duplicates, broken plugins, and the core's independence."""
from __future__ import annotations

import ast
import json
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
import yaml
from conftest import REPO, small_tank

from sphfw import registry as registry_module
from sphfw.errors import ConfigError
from sphfw.plugin import KernelPlugin
from sphfw.registry import Registry, get_registry

ALL_FAMILIES = get_registry().families


def test_every_family_has_builtin_plugins_registered_through_entry_points() -> None:
    reg = get_registry()
    for family in ALL_FAMILIES:
        assert reg.names(family), family
        for info in reg.plugins[family].values():
            assert info.cls.family == family
            assert info.cls.__doc__ and len(info.cls.__doc__) > 40, f"{info.name} lacks its reference docstring"


def test_lookup_error_suggests_the_closest_name() -> None:
    with pytest.raises(ConfigError, match=r"Did you mean 'wendland_c2'\?"):
        get_registry().get("kernel", "wendlnd_c2")


@dataclass
class FakeDist:
    name: str


@dataclass
class FakeEntryPoint:
    name: str
    value: str
    dist: FakeDist
    target: Any = None
    group: str = "sphfw.kernel"
    loads: int = 0

    def load(self) -> Any:
        self.loads += 1
        if isinstance(self.target, Exception):
            raise self.target
        return self.target


class OtherKernel(KernelPlugin):
    """A stand-in kernel class for registry tests (never compiled)."""


@dataclass
class FakeEntryPoints:
    eps: list[FakeEntryPoint]

    def select(self, group: str) -> list[FakeEntryPoint]:
        return [ep for ep in self.eps if ep.group == group]


def fake_registry(monkeypatch: pytest.MonkeyPatch, eps: list[FakeEntryPoint]) -> Registry:
    """A registry that discovers ``eps`` as the installed entry points."""
    monkeypatch.setattr(registry_module, "entry_points", lambda: FakeEntryPoints(eps))
    return Registry()


def test_a_duplicate_name_stops_only_the_lookups_of_that_name(monkeypatch: pytest.MonkeyPatch) -> None:
    eps = [FakeEntryPoint("blob", "pkg_a.k:Blob", FakeDist("pkg-a"), OtherKernel),
           FakeEntryPoint("blob", "pkg_b.k:Blob", FakeDist("pkg-b"), OtherKernel),
           FakeEntryPoint("good", "pkg_c.k:Good", FakeDist("pkg-c"), OtherKernel),
           FakeEntryPoint("same", "pkg_d.k:Same", FakeDist("pkg-d"), OtherKernel),
           FakeEntryPoint("same", "pkg_d.k:Same", FakeDist("pkg-d"), OtherKernel)]  # one package on two paths
    reg = fake_registry(monkeypatch, eps)
    assert reg.get("kernel", "good").cls is OtherKernel
    assert reg.get("kernel", "same").package == "pkg-d"
    with pytest.raises(ConfigError, match=r"physics.kernel.name: kernel plugin 'blob' is registered twice: "
                                          r"by pkg-a \(pkg_a.k:Blob\) and by pkg-b \(pkg_b.k:Blob\)"):
        reg.get("kernel", "blob", key_path="physics.kernel.name")
    assert reg.names("kernel") == ["good", "same"] and "blob" not in reg.plugins["kernel"]
    assert [(family, name, [r.package for r in regs]) for family, name, regs in reg.duplicates] == [
        ("kernel", "blob", ["pkg-a", "pkg-b"])]
    assert reg.broken == [] and eps[0].loads == eps[1].loads == 0  # a duplicate is refused unimported


def test_a_broken_plugin_is_reported_and_the_others_work(monkeypatch: pytest.MonkeyPatch) -> None:
    eps = [FakeEntryPoint("broken", "pkg_b.k:Broken", FakeDist("pkg-b"), ImportError("no module named pkg_b")),
           FakeEntryPoint("good", "pkg_a.k:Good", FakeDist("pkg-a"), OtherKernel),
           FakeEntryPoint("notaplugin", "pkg_c:thing", FakeDist("pkg-c"), object())]
    reg = fake_registry(monkeypatch, eps)
    assert reg.get("kernel", "good").cls is OtherKernel
    assert eps[0].loads == eps[2].loads == 0  # looking one plugin up imports that one only
    with pytest.raises(ConfigError, match="kernel plugin 'broken' from pkg-b is installed but failed to load: "
                                          "ImportError: no module named pkg_b"):
        reg.get("kernel", "broken")
    assert reg.names("kernel") == ["good"]
    assert [b[1] for b in reg.broken] == ["broken", "notaplugin"]
    assert reg.duplicates == [] and [ep.loads for ep in eps] == [1, 1, 1]  # each imported once
    with pytest.raises(ConfigError, match=r"unknown kernel plugin 'god'; installed: broken, good, notaplugin. "
                                          r"Did you mean 'good'\?"):
        reg.get("kernel", "god")


def test_the_class_of_a_chosen_plugin_names_its_registration(monkeypatch: pytest.MonkeyPatch) -> None:
    eps = [FakeEntryPoint("good", "pkg_a.k:Good", FakeDist("pkg-a"), OtherKernel),
           FakeEntryPoint("elsewhere", "pkg_not_imported:Thing", FakeDist("pkg-e"), ImportError("not imported"))]
    reg = fake_registry(monkeypatch, eps)
    assert reg.info_of("kernel", OtherKernel) is None  # its module is not imported, so not looked at
    reg.get("kernel", "good")
    info = reg.info_of("kernel", OtherKernel)
    assert info is not None and info.package == "pkg-a"
    assert eps[1].loads == 0


LAZY = """
import json, sys
from sphfw.cli import main
main([*sys.argv[1:-1]])
json.dump(sorted(m for m in sys.modules if m.startswith("sphfw_std.")), open(sys.argv[-1], "w"))
"""


def imported_by(tmp_path: Path, *args: str) -> list[str]:
    """The built-in plugin modules a fresh process has imported after the command ``args``."""
    out = tmp_path / "modules.json"
    proc = subprocess.run([sys.executable, "-c", LAZY, *args, str(out)], capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    return json.loads(out.read_text())


def test_a_command_imports_only_the_plugins_it_uses(tmp_path: Path) -> None:
    """validate imports the plugins its config names and the defaults it resolves, no others;
    plugins (and schema) import them all."""
    path = tmp_path / "scene.yaml"
    path.write_text(yaml.safe_dump(small_tank(kernel="wendland_c2", eos="linear")))
    modules = imported_by(tmp_path, "validate", str(path))
    assert {"sphfw_std.kernel.wendland_c2", "sphfw_std.eos.linear", "sphfw_std.integrator.symplectic"} <= set(modules)
    assert not {"sphfw_std.eos.jwl", "sphfw_std.eos.tait", "sphfw_std.kernel.cubic_spline",
                "sphfw_std.metric.shock_tube_l1"} & set(modules), modules
    assert {"sphfw_std.eos.jwl", "sphfw_std.metric.shock_tube_l1"} <= set(imported_by(tmp_path, "plugins"))


def imported_modules(path: Path) -> list[str]:
    """The modules a file imports (``from x import y`` gives ``x``; relative imports resolved
    against ``path``'s package are left out: they stay inside it)."""
    names = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            names.append(node.module)
    return names


def test_core_imports_nothing_from_the_builtin_plugins() -> None:
    offenders = [f"{path.name}: {name}" for path in sorted((REPO / "sphfw").rglob("*.py"))
                 for name in imported_modules(path) if name.split(".")[0] in ("sphfw_std", "plugins")]
    assert not offenders


def test_plugins_import_nothing_of_sphfw_but_its_sdk() -> None:
    """The plugin API is drawn: a built-in plugin (or the example third-party package) uses
    ``sphfw.sdk`` as any plugin package would, never a core module."""
    offenders = [f"{path.relative_to(REPO)}: {name}" for path in sorted((REPO / "plugins").rglob("*.py"))
                 for name in imported_modules(path)
                 if name.split(".")[0] == "sphfw" and name != "sphfw.sdk" and not name.startswith("sphfw.sdk.")]
    assert not offenders
    assert any("sphfw.sdk" in imported_modules(p) for p in (REPO / "plugins").rglob("*.py"))


def test_builtin_plugin_folders_are_named_after_their_family() -> None:
    """One rule for the layout: the plugins of family F live in ``sphfw_std/F/`` (and the family
    declarations, group ``sphfw.families``, in ``sphfw_std/families.py``)."""
    import tomllib

    groups = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["entry-points"]
    misplaced = [f"{group}: {value}" for group, entries in groups.items() for value in entries.values()
                 if value.startswith("sphfw_std.") and value.split(":")[0].split(".")[1] != group.removeprefix("sphfw.")]
    assert not misplaced


def test_builtin_plugins_are_declared_as_entry_points_in_pyproject() -> None:
    import tomllib

    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    groups = project["entry-points"]
    modules = {p.relative_to(REPO / "plugins").with_suffix("").as_posix().replace("/", ".")
               for p in (REPO / "plugins" / "sphfw_std").rglob("*.py")
               if not p.name.startswith("_") and "theory" not in p.relative_to(REPO / "plugins").parts}
    declared = {value.split(":")[0] for group in groups.values() for value in group.values()}
    assert modules == declared, modules ^ declared
    assert set(groups) == {"sphfw.families", *(f"sphfw.{f}" for f in ALL_FAMILIES)}
