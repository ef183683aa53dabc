"""The documentation site: `mkdocs build --strict` passes, and its generated config reference lists
every registered plugin and every core section with the defaults, bounds and units of their
pydantic models (issue 11)."""
from __future__ import annotations

import importlib.util
import json
import re
import subprocess
import sys
import types
import typing
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

import annotated_types
import pytest
from pydantic import BaseModel, Field
from pydantic.fields import FieldInfo
from pydantic_core import to_jsonable_python

from sphfw.config import TopLevel
from sphfw.plugin import KernelPlugin, Parameters
from sphfw.registry import PluginInfo, Registry, get_registry

ALL_FAMILIES = get_registry().families

ROOT = Path(__file__).resolve().parents[1]
BOUNDS = {annotated_types.Gt: ("gt", ">"), annotated_types.Ge: ("ge", "≥"),
          annotated_types.Lt: ("lt", "<"), annotated_types.Le: ("le", "≤")}
UNIT = re.compile(r"^(1|-|(1|[A-Za-z]+(\^\d)?)( ?[*/]? ?\(?[A-Za-z]+(\^\d)?\)?)*)$")
"""A unit: "1" (dimensionless), "-" (not a quantity) or SI symbols such as m/s, m^2/s, W/(m K), 1/s."""


class PageTables(HTMLParser):
    """The table rows of a built page, by the id of the h2 heading above them, and each section's text."""

    def __init__(self) -> None:
        super().__init__()
        self.section = ""
        self.rows: dict[str, list[list[str]]] = {}
        self.text: dict[str, str] = {}
        self._row: list[str] | None = None
        self._cell: list[str] | None = None

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag == "h2":
            self.section = dict(attrs).get("id") or ""
        elif tag == "tr":
            self._row = []
        elif tag in ("td", "th"):
            self._cell = []

    def handle_endtag(self, tag: str) -> None:
        if tag in ("td", "th") and self._cell is not None and self._row is not None:
            self._row.append("".join(self._cell).strip())
            self._cell = None
        elif tag == "tr" and self._row is not None:
            self.rows.setdefault(self.section, []).append(self._row)
            self._row = None

    def handle_data(self, data: str) -> None:
        if self._cell is not None:
            self._cell.append(data)
        self.text[self.section] = self.text.get(self.section, "") + data


def read_page(site: Path, page: str) -> PageTables:
    parser = PageTables()
    parser.feed((site / page / "index.html").read_text(encoding="utf-8"))
    return parser


def nested_model(annotation: Any) -> type[BaseModel] | None:
    models = nested_models(annotation)
    return models[0] if models else None


def nested_models(annotation: Any) -> list[type[BaseModel]]:
    """Every model a field holds: a model, a list or mapping of them, or a keyed union's members."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for arg in typing.get_args(annotation) for m in nested_models(arg)]


def declared_unit(field: FieldInfo) -> str | None:
    extra = field.json_schema_extra
    return extra.get("unit") if isinstance(extra, dict) else None


def expected_row(name: str, field: FieldInfo) -> tuple[str, str, frozenset[str], str]:
    """(name, default, bounds, unit) as the reference must show them, from the model alone."""
    if field.is_required():
        default = "required"
    else:
        value = field.get_default(call_default_factory=True)
        default = "its defaults" if isinstance(value, BaseModel) else json.dumps(to_jsonable_python(value))
    bounds = {f"{symbol} {json.dumps(getattr(item, attribute))}"
              for item in field.metadata for kind, (attribute, symbol) in BOUNDS.items() if isinstance(item, kind)}
    lengths = {type(item).__name__: item for item in field.metadata
               if isinstance(item, annotated_types.MinLen | annotated_types.MaxLen)}
    if "MinLen" in lengths and "MaxLen" in lengths and lengths["MinLen"].min_length == lengths["MaxLen"].max_length:
        bounds.add(f"length {lengths['MinLen'].min_length}")
    else:
        bounds |= {f"length ≥ {lengths['MinLen'].min_length}"} if "MinLen" in lengths else set()
        bounds |= {f"length ≤ {lengths['MaxLen'].max_length}"} if "MaxLen" in lengths else set()
    unit = "" if nested_model(field.annotation) is not None else (declared_unit(field) or "not given")
    return name, default, frozenset(bounds), unit


def shown_rows(rows: list[list[str]]) -> set[tuple[str, str, frozenset[str], str]]:
    header, *body = rows
    assert header == ["parameter", "type", "default", "bounds", "unit", "description"], header
    return {(name, default, frozenset(filter(None, bounds.split(", "))), unit)
            for name, _, default, bounds, unit, _ in body}


def core_models(model: type[BaseModel] = TopLevel) -> list[type[BaseModel]]:
    """TopLevel and every model nested in it (each once)."""
    found = [model]
    for field in model.model_fields.values():
        for nested in nested_models(field.annotation):
            if nested not in found:
                found += [m for m in core_models(nested) if m not in found]
    return found


def registered() -> list[PluginInfo]:
    registry = get_registry()
    return [registry.plugins[family][name] for family in ALL_FAMILIES for name in registry.names(family)]


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The site built as CI builds it: strict, so any warning (a broken link or anchor) fails."""
    out = tmp_path_factory.mktemp("site")
    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-f", str(ROOT / "mkdocs.yml"),
                           "-d", str(out)], capture_output=True, text=True, cwd=ROOT, timeout=120, check=False)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "WARNING" not in proc.stderr, proc.stderr
    return out


def test_site_builds_strict_with_every_page(site: Path) -> None:
    for page in ("index.html", "parameters/index.html", "theory/index.html", "reference/index.html",
                 "reference/config/index.html"):
        assert (site / page).is_file(), page
    assert not (site / "scripts").exists() and not (site / "hooks").exists()


def test_reference_lists_every_plugin_with_defaults_bounds_and_units(site: Path) -> None:
    pages = {family: read_page(site, f"reference/{family}") for family in ALL_FAMILIES}
    for info in registered():
        page = pages[info.family]
        assert info.name in page.text, (info.family, info.name)
        assert info.value in page.text[info.name] and info.package in page.text[info.name], (info.family, info.name)
        fields = info.cls.Parameters.model_fields
        if fields:
            expected = {expected_row(name, field) for name, field in fields.items()}
            assert shown_rows(page.rows[info.name]) == expected, (info.family, info.name)
        else:
            assert "No parameters." in page.text[info.name], (info.family, info.name)


def test_reference_lists_every_core_section(site: Path) -> None:
    page = read_page(site, "reference/config")
    tables = [shown_rows(rows) for section, rows in page.rows.items() if section]
    for model in core_models():
        expected = {expected_row(name, field) for name, field in model.model_fields.items()}
        assert expected in tables, model.__name__


def test_every_parameter_declares_a_unit() -> None:
    missing = [f"{info.family}.{info.name}.{name}" for info in registered()
               for name, field in info.cls.Parameters.model_fields.items() if not declared_unit(field)]
    missing += [f"{model.__name__}.{name}" for model in core_models() for name, field in model.model_fields.items()
                if nested_model(field.annotation) is None and not declared_unit(field)]
    assert not missing, f"parameters without json_schema_extra={{'unit': ...}}: {missing}"
    units = {declared_unit(field) for info in registered() for field in info.cls.Parameters.model_fields.values()}
    assert all(UNIT.match(str(unit)) for unit in units), sorted(map(str, units))


def load_hook() -> types.ModuleType:
    spec = importlib.util.spec_from_file_location("sphfw_docs_reference", ROOT / "docs" / "hooks" / "reference.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class ExampleParameters(Parameters):
    speed: float = Field(2.0, gt=0, json_schema_extra={"unit": "m/s"}, description="a speed | with a pipe")
    count: int = Field(3, ge=1, le=9, description="no unit declared")


class ExampleKernel(KernelPlugin):
    """A third-party kernel that only this test registers."""

    Parameters = ExampleParameters


def test_reference_reads_third_party_plugins_from_the_registry() -> None:
    """A plugin the registry holds is documented, and a parameter without a unit is marked so."""
    real = get_registry()
    plugins = {family: dict(found) for family, found in real.plugins.items()}
    plugins["kernel"]["example_third_party"] = PluginInfo(
        "example_third_party", "kernel", "sphfw-example", "example_pkg.kernel:ExampleKernel", ExampleKernel)
    page = load_hook().reference_pages(Registry(plugins=plugins))["reference/kernel.md"]
    section = page[page.index("## example_third_party"):]
    assert "`sphfw-example`" in section and "example_pkg.kernel:ExampleKernel" in section
    assert "A third-party kernel that only this test registers." in section
    assert "| `speed` | float | `2.0` | > 0 | m/s | a speed \\| with a pipe |" in section
    assert "| `count` | integer | `3` | ≥ 1, ≤ 9 | not given | no unit declared |" in section
