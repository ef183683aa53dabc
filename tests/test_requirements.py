"""Cross-plugin requirements are declarations the core checks (issue 37, item 4): a plugin says what
it needs of the others (``requirements``), what it gives (``capabilities``), and adapts to the
scheme's declarations (``adapt``); the error names the plugin that needs and the chosen plugin of
the family expected to give. No plugin looks another up."""
from __future__ import annotations

import ast
from pathlib import Path
from typing import Any

import pytest
from conftest import small_tank

from sphfw.config import resolve
from sphfw.errors import ConfigError
from sphfw.plugin import Plugin, Requirement, SchemeView, Term
from sphfw.requirements import prepare_plugins

PLUGINS = Path(__file__).resolve().parents[1] / "plugins"


@pytest.mark.parametrize("physics, expected", [
    ({"density": "summation", "density_diffusion": "molteni_colagrossi"},
     (r"physics\.density_diffusion: molteni_colagrossi adds to the density rate, and needs rho evolved .*"
      r"physics\.density: summation does not give it \(set physics\.density: continuity\)")),
    ({"density": "summation", "density_reinitialisation": "shepard"},
     (r"physics\.density_reinitialisation: shepard .* physics\.density: summation does not give it")),
    ({"eos": "ideal_gas", "energy": "none"},
     (r"physics\.eos: ideal_gas is an equation of state p\(rho, e\), and needs e evolved .* "
      r"physics\.energy: none does not give it \(set physics\.energy: thermal\)")),
    ({"boundary": "monaghan_kajtar", "kernel_correction": "kernel_gradient_correction"},
     (r"physics\.kernel_correction: kernel_gradient_correction .* needs 'walls_in_sums'; "
      r"physics\.boundary: monaghan_kajtar does not give it")),
    ({"energy": {"name": "thermal", "form": "symmetric"}, "pressure_gradient": "pressure_sum"},
     (r"physics\.energy: thermal takes the pressure work of form symmetric.*physics\.pressure_gradient: "
      r"pressure_sum does not give it \(set physics\.pressure_gradient: symmetric\)")),
    ({"eos": "ideal_gas", "energy": "thermal", "boundary": "adami_generalised_wall"},
     (r"physics\.boundary: adami_generalised_wall .* needs the walls' state from their p .* "
      r"physics\.eos: ideal_gas does not give it")),
], ids=["density-rate", "reinitialisation", "energy-eos", "walls-in-sums", "conjugate-work", "eos-inverse"])
def test_an_unmet_requirement_names_both_plugins(physics: dict[str, Any], expected: str) -> None:
    data = small_tank(dx=0.1, **physics)
    with pytest.raises(ConfigError, match=expected):
        resolve(data)


def test_a_met_requirement_passes_and_the_walls_adapt_to_the_eos() -> None:
    # dynamic walls floor the density where the EOS gives p from rho, the pressure where it evolves p
    assert resolve(small_tank(dx=0.1, eos="tait")).plugins["boundary"].floored == "rho"  # type: ignore[attr-defined]
    assert resolve(small_tank(dx=0.1, eos="edac")).plugins["boundary"].floored == "p"  # type: ignore[attr-defined]


class _Needy(Plugin):
    family = "extra_forces"

    def requirements(self) -> list[Requirement]:
        return [Requirement("capability", "a porous matrix", family="porosity", why="drags through the matrix",
                            suggestion="darcy")]


class _Matrix(Plugin):
    family = "porosity"

    def __init__(self, gives: bool) -> None:
        super().__init__(Plugin.Parameters())
        self.gives = gives

    def capabilities(self) -> tuple[str, ...]:
        return ("a porous matrix",) if self.gives else ()


class _Adapting(Plugin):
    family = "extra_forces"
    seen: SchemeView | None = None

    def adapt(self, scheme: SchemeView) -> None:
        self.seen = scheme


def test_the_core_checks_families_it_does_not_know() -> None:
    # neither family is the core's or the standard package's: the check works from the declarations alone
    prepare_plugins({"extra_forces.0": _Needy(Plugin.Parameters()), "porosity": _Matrix(True)}, [])
    with pytest.raises(ConfigError, match=r"physics\.extra_forces\.0: _Needy drags through the matrix, and needs "
                                          r"'a porous matrix'; physics\.porosity: _Matrix does not give it "
                                          r"\(set physics\.porosity: darcy\)"):
        prepare_plugins({"extra_forces.0": _Needy(Plugin.Parameters()), "porosity": _Matrix(False)}, [])
    with pytest.raises(ConfigError, match="no porosity plugin is chosen"):
        prepare_plugins({"extra_forces.0": _Needy(Plugin.Parameters())}, [])
    adapting = _Adapting(Plugin.Parameters())
    prepare_plugins({"extra_forces.0": adapting, "porosity": _Matrix(True)}, [])
    assert adapting.seen is not None and adapting.seen.capabilities == {"a porous matrix"}


def test_a_view_answers_from_terms() -> None:
    def f(i, rho, params):  # type: ignore[no-untyped-def]
        return 0.0, 0.0

    view = SchemeView((Term(stage="particle", func=f, reads=("rho",), writes=("p", "c")),), frozenset())
    assert view.computes("p", ("rho",)) and not view.computes("p", ("rho", "e"))
    assert not view.evolves("rho") and not view.gives_wall_state("p")


def test_no_plugin_looks_another_up() -> None:
    # a plugin's methods get no mapping of the other plugins: no check_plugins, no plugins[...] lookups
    offenders = []
    for path in PLUGINS.rglob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef) and node.name == "check_plugins":
                offenders.append(f"{path}:{node.lineno} defines check_plugins")
            if isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name) and node.value.id == "plugins":
                offenders.append(f"{path}:{node.lineno} indexes plugins")
    assert not offenders, offenders
