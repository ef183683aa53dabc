"""Every registered force term in the coefficients form (dv_i += a gradw + b xij + c vij) returns
exactly 0.0 for the vectors it leaves out of ``Term.directions``: the generated pair loop
multiplies only the declared ones, so a non-zero coefficient left out would be dropped silently.
Checked on random pair states, the terms called as plain Python."""
from __future__ import annotations

import numpy as np
import pytest

from sphfw.plugin import (
    DIRECTIONS,
    VECTOR_RATES,
    SceneContext,
    Term,
)
from sphfw.registry import get_registry
from sphfw.sdk.testing import pair_fields, term_parameters

REG = get_registry()
FAMILIES = REG.scheme_families
DIM = 2
CTX = SceneContext(dimension=DIM, dx=0.02, h=0.026, rho0=1000.0, gravity=(0.0, -9.81), fluid_height=1.0,
                   sound_speed=40.0, kernel_at_dx=1000.0)


def coefficient_terms() -> list[tuple[str, str, Term, object]]:
    found = []
    for family in FAMILIES:
        for name in REG.names(family):
            cls = REG.get(family, name).cls
            required = {key: 1.0 for key, spec in cls.Parameters.model_fields.items() if spec.is_required()}
            plugin = cls(cls.Parameters(**required))  # e.g. a conductivity, which has no default
            for term in plugin.terms():
                if term.stage == "force" and term.target in VECTOR_RATES and term.dv_form == "coefficients":
                    found.append((family, name, term, plugin))
    return found


TERMS = coefficient_terms()


@pytest.mark.parametrize("family, name, term, plugin", TERMS,
                         ids=[f"{f}-{n}-{t.python_function.__name__}" for f, n, t, _ in TERMS])
def test_coefficients_outside_the_declared_directions_are_zero(family: str, name: str, term: Term,
                                                             plugin: object) -> None:
    rng = np.random.default_rng(0)
    params = term_parameters(plugin, CTX, dt=1e-4)  # type: ignore[arg-type]
    returned = np.zeros(3)
    for _ in range(50):
        xij = rng.normal(size=DIM) * CTX.h
        r = float(np.linalg.norm(xij))
        vij = rng.normal(size=DIM)
        gradw = -xij * rng.uniform(1e3, 1e4)
        coefficients = term.python_function(0, 1, r, rng.uniform(0.1, 10.0), tuple(xij), tuple(vij), tuple(gradw),
                                            *pair_fields(plugin, term, rng, DIM), params)
        for slot, direction in enumerate(DIRECTIONS):
            if direction not in term.directions:
                assert coefficients[slot] == 0.0, f"{family} {name}: non-zero coefficient of {direction}"
        returned += np.abs(np.asarray(coefficients, dtype=float))
    # and the declared ones are not all zero: the term does something along what it declares
    assert all(returned[DIRECTIONS.index(d)] > 0.0 for d in term.directions), f"{family} {name}: {returned}"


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
