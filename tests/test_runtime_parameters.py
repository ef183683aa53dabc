"""Named run-time parameters (issue 37, item 3): terms read ``params.<name>`` from a NamedTuple of
floats; the evaluator fills the ``dt`` and ``time`` fields; a changed value is an argument, not a
recompile."""
from __future__ import annotations

import ast
from pathlib import Path
from typing import NamedTuple

import pytest

from sphfw.runtime_parameters import EMPTY, clocked, float_tuple, with_clock

PLUGINS = Path(__file__).resolve().parents[1] / "plugins"


class _Clocked(NamedTuple):
    alpha: float
    dt: float = 0.0
    time: float = 0.0


def test_every_field_becomes_a_float_of_the_plugins_class() -> None:
    values = float_tuple(_Clocked(1), "test")  # an int from a config would otherwise compile a second time
    assert type(values) is _Clocked and type(values.alpha) is float and values.alpha == 1.0
    assert float_tuple((), "test") == EMPTY


def test_a_plain_tuple_or_a_non_number_is_refused_naming_the_plugin() -> None:
    with pytest.raises(TypeError, match="my.Plugin: runtime_parameters must return a typing.NamedTuple"):
        float_tuple((1.0, 2.0), "my.Plugin")
    with pytest.raises(TypeError, match="my.Plugin: every field"):
        float_tuple(_Clocked("fast"), "my.Plugin")  # type: ignore[arg-type]


def test_the_step_size_and_time_are_filled_where_declared() -> None:
    arguments = {"params_a": _Clocked(1.0), "params_b": EMPTY}
    takes = clocked(arguments)
    assert takes == {"params_a": (True, True)}
    assert with_clock(arguments["params_a"], takes["params_a"], 0.01, 2.5) == _Clocked(1.0, 0.01, 2.5)


def test_a_sweep_of_values_compiles_once() -> None:
    from numba import njit

    @njit
    def term(params):  # type: ignore[no-untyped-def]
        return params.alpha * params.dt

    for alpha in (0.1, 0.2, 0.3):
        term(float_tuple(_Clocked(alpha, 0.5), "test"))
    assert len(term.signatures) == 1


def test_no_standard_plugin_reads_its_parameters_by_position() -> None:
    offenders = []
    for path in PLUGINS.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name) and node.value.id == "params":
                offenders.append(f"{path}:{node.lineno}: params[...]")
            if isinstance(node, ast.Assign) and isinstance(node.value, ast.Name) and node.value.id == "params" \
                    and isinstance(node.targets[0], ast.Tuple):
                offenders.append(f"{path}:{node.lineno}: unpacks params")
    assert not offenders, offenders
