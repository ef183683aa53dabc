"""Every registered force term in the coefficients form (dv_i += a gradw + b xij + c vij) returns
exactly 0.0 for the vectors it leaves out of ``Term.directions``: the generated pair loop
multiplies only the declared ones, so a non-zero coefficient left out would be dropped silently.
Checked on random pair states, the terms called as plain Python (``sphfw.sdk.testing.check_directions``)."""
from __future__ import annotations

import pytest

from sphfw.plugin import (
    VECTOR_RATES,
    Plugin,
    SceneContext,
    Term,
)
from sphfw.registry import get_registry
from sphfw.sdk.testing import check_directions

REG = get_registry()
FAMILIES = REG.scheme_families
DIM = 2
CTX = SceneContext(dimension=DIM, dx=0.02, h=0.026, rho0=1000.0, gravity=(0.0, -9.81), fluid_height=1.0,
                   sound_speed=40.0, kernel_at_dx=1000.0)


def with_coefficient_terms() -> list[tuple[str, str, Plugin]]:
    found = []
    for family in FAMILIES:
        for name in REG.names(family):
            cls = REG.get(family, name).cls
            required = {key: 1.0 for key, spec in cls.Parameters.model_fields.items() if spec.is_required()}
            plugin = cls(cls.Parameters(**required))  # e.g. a conductivity, which has no default
            if any(t.stage == "force" and t.target in VECTOR_RATES and t.dv_form == "coefficients"
                   for t in plugin.terms()):
                found.append((family, name, plugin))
    return found


PLUGINS = with_coefficient_terms()


@pytest.mark.parametrize("family, name, plugin", PLUGINS, ids=[f"{f}-{n}" for f, n, _ in PLUGINS])
def test_coefficients_outside_the_declared_directions_are_zero(family: str, name: str, plugin: Plugin) -> None:
    check_directions(plugin, CTX)


def _unit(*args):  # type: ignore[no-untyped-def]
    return 1.0, 0.0, 0.0


@pytest.mark.parametrize("settings", [
    {"target": "dv", "directions": ()},
    {"target": "dv", "directions": ("gradw", "gradw")},
    {"target": "dv", "directions": ("gradW",)},
    {"target": "drho", "directions": ("gradw",)},
    {"target": "dv", "directions": ("gradw",), "dv_form": "vector"},
], ids=["none", "twice", "unknown", "scalar-target", "vector-form"])
def test_directions_are_validated(settings: dict[str, object]) -> None:
    with pytest.raises(ValueError, match="directions"):
        Term(stage="force", func=_unit, **settings)  # type: ignore[arg-type]
