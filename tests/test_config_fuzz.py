"""Generated and mutated configs either validate or fail with a ConfigError (exit 2 with a
message): never another exception, never a hang (issue 12, acceptance 1: at least 2,000 cases).

Three sources, 2,000 cases in all: configs generated from the JSON Schema that ``sphfw schema``
prints (1,000, through ``sphfw validate`` in-process, so the exit code and message are the
command line's), shipped configs with one leaf or mapping replaced by a random value or deleted
(800), and random ``--set`` overrides (200). Each case has a 5 s deadline (a case takes
milliseconds; a hang or an explosion of work fails it).
"""
from __future__ import annotations

import copy
import tempfile
from datetime import timedelta
from pathlib import Path
from typing import Any

import pytest
import yaml
from conftest import CONFIGS, load_yaml
from helpers import cli_runner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sphfw.cli import main
from sphfw.config import apply_overrides, json_schema, resolve
from sphfw.errors import ConfigError

DEADLINE = timedelta(seconds=5)
BASE = load_yaml(CONFIGS / "hydrostatic_tank_2d.yaml")
BASE["scene"]["dx"] = 0.1  # keep valid examples cheap to build


def paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    found = [prefix] if prefix else []
    if isinstance(node, dict):
        for key, value in node.items():
            found += paths(value, prefix + (key,))
    elif isinstance(node, list):
        for k, value in enumerate(node):
            found += paths(value, prefix + (k,))
    return found


SHIPPED = {path.name: load_yaml(path) for path in sorted(CONFIGS.glob("*.yaml"))}
SHIPPED_PATHS = [(name, path) for name, data in SHIPPED.items() for path in paths(data)]
values = st.recursive(
    st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=12) | st.sampled_from(["cubic_spline", "tait", "top", "1e-3", "-1"]),
    lambda children: st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=8), children, max_size=3),
    max_leaves=8,
)


def mutate(base: dict, path: tuple, value: Any, delete: bool) -> dict:
    data = copy.deepcopy(base)
    node = data
    for part in path[:-1]:
        node = node[part]
    if delete and isinstance(node, dict):
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


@settings(max_examples=800, deadline=DEADLINE, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(SHIPPED_PATHS), values, st.booleans())
def test_mutated_config_validates_or_reports(where: tuple[str, tuple], value: Any, delete: bool) -> None:
    """Any shipped config with one leaf or mapping replaced by a random value, or deleted."""
    name, path = where
    try:
        resolve(mutate(SHIPPED[name], path, value, delete), source="fuzz.yaml")
    except ConfigError as exc:
        assert str(exc).startswith("fuzz.yaml") or "plugin" in str(exc), exc


@settings(max_examples=200, deadline=DEADLINE)
@given(st.text(max_size=30))
def test_random_overrides_validate_or_report(override: str) -> None:
    try:
        resolve(apply_overrides(BASE, [override]), source="fuzz.yaml")
    except ConfigError:
        pass


def test_the_base_of_the_fuzz_is_valid() -> None:
    assert resolve(copy.deepcopy(BASE)).scene.dx == pytest.approx(0.1)


def from_schema(node: dict[str, Any], defs: dict[str, Any], depth: int = 0) -> st.SearchStrategy[Any]:
    """Values a JSON Schema node admits (the subset pydantic writes: $ref, anyOf, const, enum,
    objects with properties and required keys, arrays, bounded numbers, strings, booleans, null)."""
    if depth > 24:  # the schema is not recursive; this only bounds the open-ended values
        return st.none()
    if "$ref" in node:
        return from_schema(defs[node["$ref"].rsplit("/", 1)[-1]], defs, depth + 1)
    if "const" in node:
        return st.just(node["const"])
    if "enum" in node:
        return st.sampled_from(node["enum"])
    if "anyOf" in node or "oneOf" in node:
        return st.one_of([from_schema(sub, defs, depth + 1) for sub in node.get("anyOf", node.get("oneOf"))])
    kind = node.get("type")
    if isinstance(kind, list):
        return st.one_of([from_schema({**node, "type": k}, defs, depth) for k in kind])
    if kind == "object":
        properties = {k: from_schema(v, defs, depth + 1) for k, v in node.get("properties", {}).items()}
        required = set(node.get("required", ()))
        return st.fixed_dictionaries({k: v for k, v in properties.items() if k in required},
                                     optional={k: v for k, v in properties.items() if k not in required})
    if kind == "array":
        items = from_schema(node.get("items", {}), defs, depth + 1)
        low = node.get("minItems", 0)
        return st.lists(items, min_size=low, max_size=max(low, min(node.get("maxItems", 4), 4)))
    if kind in ("number", "integer"):
        low = node.get("minimum", node.get("exclusiveMinimum"))
        high = node.get("maximum", node.get("exclusiveMaximum"))
        if kind == "integer":
            return st.integers(None if low is None else int(low), None if high is None else int(high))
        return st.floats(low, high, allow_nan=False, allow_infinity=False,
                         exclude_min="exclusiveMinimum" in node, exclude_max="exclusiveMaximum" in node)
    if kind == "string":
        return st.text(max_size=10)
    if kind == "boolean":
        return st.booleans()
    if kind == "null":
        return st.none()
    return values


SCHEMA = json_schema()
CONFIG_FILE = Path(tempfile.mkdtemp(prefix="sphfw-fuzz-")) / "fuzz.yaml"


DEFS = SCHEMA.get("$defs", {})
WHOLE_CONFIGS = from_schema(SCHEMA, DEFS)
SECTION_NODES = {("physics", family): node for family, node in SCHEMA["properties"]["physics"]["properties"].items()}
SECTION_NODES.update({(top, key): node for top in ("run", "output")
                      for key, node in DEFS[SCHEMA["properties"][top]["$ref"].rsplit("/", 1)[-1]]["properties"].items()})
SECTIONS = {where: from_schema(node, DEFS) for where, node in SECTION_NODES.items()}


@st.composite
def schema_configs(draw: st.DrawFn) -> dict[str, Any]:
    """Half whole configs from the schema (mostly refused early: random coordinates rarely match
    the dimension), half the base config with one plugin section or run/output setting drawn from
    the schema (each plugin's own parameter validation, one at a time)."""
    if draw(st.booleans()):
        return draw(WHOLE_CONFIGS)
    top, key = draw(st.sampled_from(sorted(SECTIONS)))
    data = copy.deepcopy(BASE)
    data.setdefault(top, {})[key] = draw(SECTIONS[top, key])
    return data


@settings(max_examples=1000, deadline=DEADLINE, suppress_health_check=list(HealthCheck))
@given(schema_configs())
def test_configs_from_the_schema_validate_or_exit_2_with_a_message(config: dict[str, Any]) -> None:
    CONFIG_FILE.write_text(yaml.safe_dump(config))
    result = cli_runner().invoke(main, ["validate", str(CONFIG_FILE)])
    assert isinstance(result.exception, SystemExit | None), result.exception
    assert result.exit_code in (0, 2), result.output
    if result.exit_code == 2:
        assert result.stderr.startswith("sphfw: error: ") and "Traceback" not in result.stderr
