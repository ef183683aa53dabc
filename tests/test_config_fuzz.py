"""Mutated shipped configs either validate or fail with a ConfigError: never another exception.

A bounded hypothesis search (the full fuzzing of the reliability issue goes further): each
example replaces one leaf or mapping of a shipped config with a random value, or deletes it.
"""
from __future__ import annotations

import copy
from typing import Any

import pytest
from conftest import CONFIGS, load_yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sphfw.config import apply_overrides, resolve
from sphfw.errors import ConfigError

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


PATHS = paths(BASE)
values = st.recursive(
    st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats(allow_nan=True, allow_infinity=True)
    | st.text(max_size=12) | st.sampled_from(["cubic_spline", "tait", "top", "1e-3", "-1"]),
    lambda children: st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=8), children, max_size=3),
    max_leaves=8,
)


def mutate(path: tuple, value: Any, delete: bool) -> dict:
    data = copy.deepcopy(BASE)
    node = data
    for part in path[:-1]:
        node = node[part]
    if delete and isinstance(node, dict):
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(PATHS), values, st.booleans())
def test_mutated_config_validates_or_reports(path: tuple, value: Any, delete: bool) -> None:
    try:
        resolve(mutate(path, value, delete), source="fuzz.yaml")
    except ConfigError as exc:
        assert str(exc).startswith("fuzz.yaml") or "plugin" in str(exc), exc


@settings(max_examples=80, deadline=None)
@given(st.text(max_size=30))
def test_random_overrides_validate_or_report(override: str) -> None:
    try:
        resolve(apply_overrides(BASE, [override]), source="fuzz.yaml")
    except ConfigError:
        pass


def test_the_base_of_the_fuzz_is_valid() -> None:
    assert resolve(copy.deepcopy(BASE)).scene.dx == pytest.approx(0.1)
