"""Every equation of state inverts to the pressure it was given; the energy field exists only
when an energy equation is chosen, and the artificial-viscosity heating joins it."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import small_tank
from helpers import simulation

from sphfw.errors import ConfigError
from sphfw.plugin import EOSPlugin, SceneContext
from sphfw.registry import get_registry
from sphfw.sdk.testing import check_eos_round_trip

REG = get_registry()
EOS_NAMES = REG.names("eos")


def make_eos(name: str) -> EOSPlugin:
    cls = REG.get("eos", name).cls
    fields = cls.Parameters.model_fields
    params = {"c0": 20.0} if "c0" in fields else {}
    if "background_pressure" in fields:
        params["background_pressure"] = 500.0
    return cls(cls.Parameters(**params))


def context(eos: EOSPlugin) -> SceneContext:
    ctx = SceneContext(1, 0.01, 0.013, 1000.0, (0.0,), 1.0, block_states=((1000.0, 2.0e5),))
    ctx.sound_speed = eos.sound_speed(ctx)
    return ctx


def pressure_and_sound_speed(eos: EOSPlugin, ctx: SceneContext, rho: np.ndarray, e: np.ndarray):  # type: ignore[no-untyped-def]
    term = eos.terms()[0]
    if "p" not in term.writes:
        pytest.skip("the pressure is evolved, not a function of the state (tests/test_edac.py)")
    arrays = {"rho": rho, "e": e}
    params = eos.runtime_parameters(ctx)
    values = [term.python_function(i, *(arrays[name] for name in term.reads), params) for i in range(len(rho))]
    return np.array([v[0] for v in values]), np.array([v[1] for v in values])


@pytest.mark.parametrize("name", EOS_NAMES)
def test_eos_round_trips_the_pressure(name: str) -> None:
    eos = make_eos(name)
    if "p" not in eos.terms()[0].writes:
        pytest.skip("the pressure is evolved, not a function of the state (tests/test_edac.py)")
    check_eos_round_trip(eos, context(eos), np.linspace(0.0, 2.0e5, 9))  # an ideal gas at p = 0 has no sound speed


@pytest.mark.parametrize("name", EOS_NAMES)
def test_barotropic_sound_speed_is_the_pressure_slope(name: str) -> None:
    # c^2 = dp/drho for p(rho) (Batchelor 1967); an EOS p(rho, e) is checked by the shock tube.
    eos = make_eos(name)
    ctx = context(eos)
    if "e" in eos.terms()[0].reads:
        pytest.skip("p(rho, e): the isentropic slope is checked by tests/test_sod_shock_tube.py")
    rho = np.array([990.0, 1000.0, 1010.0, 1030.0])
    eps = 1e-4
    p_hi, _ = pressure_and_sound_speed(eos, ctx, rho + eps, np.zeros(4))
    p_lo, _ = pressure_and_sound_speed(eos, ctx, rho - eps, np.zeros(4))
    _, c = pressure_and_sound_speed(eos, ctx, rho, np.zeros(4))
    np.testing.assert_allclose(c**2, (p_hi - p_lo) / (2 * eps), rtol=1e-6)


def tank(**physics: object) -> dict:
    return small_tank(dx=0.1, eos={"name": "tait", "pressure_floor": 0.0}, **physics)


def test_without_an_energy_equation_no_energy_field_exists() -> None:
    sim = simulation(tank())
    assert "e" not in sim.state.fields and "e" not in sim.state.evolved
    assert "e" not in sim.evaluate.scheme.source.fields


def test_thermal_energy_adds_e_and_the_viscous_heating() -> None:
    sim = simulation(tank(energy="thermal"))
    assert "e" in sim.state.fields and "e" in sim.state.evolved
    source = sim.evaluate.scheme.source.source
    assert "energy_0_pressure_work" in source and "viscosity_1_heating" in source
    inviscid = simulation(tank(energy="thermal", viscosity="none"))
    assert "heating" not in inviscid.evaluate.scheme.source.source


def test_a_gas_eos_without_an_energy_equation_is_rejected() -> None:
    data = tank()
    data["physics"]["eos"] = {"name": "ideal_gas"}
    with pytest.raises(ConfigError, match="physics.eos: .*physics.energy: thermal"):
        simulation(data)


def test_thermal_energy_with_another_pressure_gradient_is_rejected() -> None:
    if "pressure_sum" not in REG.names("pressure_gradient"):
        pytest.skip("no second pressure-gradient form installed")
    with pytest.raises(ConfigError, match="physics.energy"):
        simulation(tank(energy="thermal", pressure_gradient="pressure_sum"))


ENERGY_EOS = [name for name in EOS_NAMES if "e" in make_eos(name).terms()[0].reads]


@pytest.mark.parametrize("name", ENERGY_EOS)
def test_energy_eos_sound_speed_is_the_isentropic_slope(name: str) -> None:
    # c^2 = (dp/drho)_s = (dp/drho)_e + (p / rho^2) (dp/de)_rho (Menikoff & Plohr 1989, eq 2.4), from
    # central differences of p over states from expanded to compressed (relative step 1e-6:
    # the truncation error, of order 1e-12, stays below the round-off of p, about 1e-10). No state
    # sits at 1000 kg/m^3, where the Mie-Grueneisen reference curve changes branch (p is C1 there,
    # not C2, and a central difference across it is only first-order accurate).
    eos = make_eos(name)
    ctx = context(eos)
    rho = np.array([0.5, 0.9, 1.05, 1.2, 1.6]) * 1000.0
    e = np.array([2.0e5, 1.0e6, 3.0e6, 5.0e6, 8.0e6])
    p, c = pressure_and_sound_speed(eos, ctx, rho, e)
    drho, de = 1e-6 * rho, 1e-6 * e
    dp_drho = (pressure_and_sound_speed(eos, ctx, rho + drho, e)[0] - pressure_and_sound_speed(eos, ctx, rho - drho, e)[0]) / (2 * drho)
    dp_de = (pressure_and_sound_speed(eos, ctx, rho, e + de)[0] - pressure_and_sound_speed(eos, ctx, rho, e - de)[0]) / (2 * de)
    slope = dp_drho + p / rho**2 * dp_de
    physical = slope > 0.0  # the stiffened gas at 500 kg/m^3 and 2e5 J/kg has p + p_inf < 0: no sound speed
    assert physical.sum() >= 4
    np.testing.assert_allclose(c[physical] ** 2, slope[physical], rtol=1e-6)
    assert np.all(c[~physical] == 0.0)
