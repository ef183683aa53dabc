"""The shared property checks of ``sphfw.sdk.testing``, run over every installed plugin of each
family they apply to (issue 37, item 5): a pair force conserves momentum pair by pair, and the
rates of a viscosity, a diffusion, a conduction, a continuity equation or a pressure work vanish
in a uniform state at rest."""
from __future__ import annotations

import pytest

from sphfw.plugin import Plugin, SceneContext
from sphfw.registry import get_registry
from sphfw.sdk.testing import check_directions, check_pair_momentum, check_zero_at_rest

REG = get_registry()
CTX = SceneContext(dimension=2, dx=0.02, h=0.026, rho0=1000.0, gravity=(0.0, -9.81), fluid_height=1.0,
                   sound_speed=40.0, kernel_at_dx=1000.0)
WEIGHTLESS = SceneContext(dimension=2, dx=0.02, h=0.026, rho0=1000.0, gravity=(0.0, 0.0), fluid_height=1.0,
                          sound_speed=40.0, kernel_at_dx=1000.0)
"""Without gravity the state at rest is uniform (under gravity it is hydrostatic, and a diffusion
toward the hydrostatic density, Fourtakas et al. 2019, rightly acts on a uniform one)."""

MOMENTUM_FAMILIES = ("viscosity", "pressure_gradient", "tensile_correction", "position_correction")
"""Families whose dv pair terms are forces between the pair."""
AT_REST_FAMILIES = ("density", "density_diffusion", "viscosity", "heat_conduction", "energy", "eos",
                    "smoothing_length")
"""Families whose pair rates are driven by differences of velocity, density or energy."""
NOT_A_PAIR_FORCE = {("position_correction", "particle_shifting"):
                    "its dv term carries the velocity along the shift, (delta u . grad) v: a transport, not a force"}


def _plugin(family: str, name: str) -> Plugin:
    cls = REG.get(family, name).cls
    required = {key: 1.0 for key, spec in cls.Parameters.model_fields.items() if spec.is_required()}
    return cls(cls.Parameters(**required))  # e.g. a conductivity, which has no default


def _with_pair_terms(families: tuple[str, ...], target: str | None) -> list[tuple[str, str]]:
    return [(family, name) for family in families for name in REG.names(family)
            if any(t.stage == "force" and t.pairs == "interior" and (target is None or t.target == target)
                   for t in _plugin(family, name).terms())]


PAIR_FORCES = _with_pair_terms(MOMENTUM_FAMILIES, "dv")
AT_REST = _with_pair_terms(AT_REST_FAMILIES, None)


@pytest.mark.parametrize("family, name", PAIR_FORCES, ids=[f"{f}-{n}" for f, n in PAIR_FORCES])
def test_pair_forces_conserve_momentum(family: str, name: str) -> None:
    if (family, name) in NOT_A_PAIR_FORCE:
        pytest.skip(NOT_A_PAIR_FORCE[family, name])
    check_pair_momentum(_plugin(family, name), CTX)


@pytest.mark.parametrize("family, name", AT_REST, ids=[f"{f}-{n}" for f, n in AT_REST])
def test_rates_vanish_at_rest(family: str, name: str) -> None:
    check_zero_at_rest(_plugin(family, name), WEIGHTLESS)


def _one_sided(i, j, r, w, xij, vij, gradw, m, h, params):  # type: ignore[no-untyped-def]
    return -m[j] * h[i], 0.0, 0.0  # h_i, not the pair's mean: i and j push each other unequally


def _undeclared(i, j, r, w, xij, vij, gradw, params):  # type: ignore[no-untyped-def]
    return 1.0, 0.5, 0.0  # an xij coefficient its directions leave out


def _stirring(i, j, r, w, xij, vij, gradw, rho, params):  # type: ignore[no-untyped-def]
    return 1.0e-3 * rho[j]  # a density rate that is not zero in a fluid at rest


def test_the_checks_catch_a_wrong_term() -> None:
    from sphfw.plugin import Term

    class OneSided(Plugin):
        def terms(self) -> list[Term]:
            return [Term(stage="force", func=_one_sided, reads=("m", "h"), target="dv", directions=("gradw",))]

    class Undeclared(Plugin):
        def terms(self) -> list[Term]:
            return [Term(stage="force", func=_undeclared, target="dv", directions=("gradw",))]

    class Stirring(Plugin):
        def terms(self) -> list[Term]:
            return [Term(stage="force", func=_stirring, reads=("rho",), target="drho")]

    with pytest.raises(AssertionError, match="m_i a_ij"):
        check_pair_momentum(OneSided(Plugin.Parameters()), CTX)
    with pytest.raises(AssertionError, match="a non-zero coefficient of xij"):
        check_directions(Undeclared(Plugin.Parameters()), CTX)
    with pytest.raises(AssertionError, match="at rest"):
        check_zero_at_rest(Stirring(Plugin.Parameters()), WEIGHTLESS)
