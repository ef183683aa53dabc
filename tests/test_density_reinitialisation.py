"""Normalised summation density (Chen et al. 1999), the renormalised density gradient of delta-SPH
(Antuono et al. 2010) and the periodic density filters (Shepard; MLS, Colagrossi & Landrini 2003)
against independent numpy evaluations of their formulas and their consistency properties."""
from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from conftest import small_tank
from helpers import kernel_matrix, run_steps, simulation

from sphfw.particles import FLUID

EXACT = 1e-10
"""Relative tolerance for identities that hold to round-off (sums of ~30 terms of O(1))."""


def disordered_block(density: str, **physics: object) -> dict:
    """A free 2D block (no walls, no gravity), positions to be shifted by ``shake``."""
    data = small_tank(dx=0.05, density=density, eos={"name": "tait", "c0": 20.0}, **physics)
    data["scene"]["walls"] = []
    data["scene"]["gravity"] = None
    return data


def shake(sim, amplitude: float = 0.2, seed: int = 5) -> None:  # type: ignore[no-untyped-def]
    f = sim.state.fields
    f["x"] += np.random.default_rng(seed).uniform(-amplitude, amplitude, f["x"].shape) * 0.05
    sim.evaluate.neighbours = None


def test_normalised_summation_is_eq_15_with_the_summed_neighbour_volumes() -> None:
    """rho = rho* / S with rho* = sum m W and S = sum (m / rho*) W, both from this evaluation."""
    sim = simulation(disordered_block("normalised_summation"))
    shake(sim)
    sim.refresh()
    w = kernel_matrix(sim)
    m = sim.state.fields["m"]
    rho_star = w @ m
    expected = rho_star / (w @ (m / rho_star))
    rho = sim.state.fields["rho"]
    assert np.abs(rho / expected - 1.0).max() < EXACT
    # and it is not plain summation: the disorder and the free edges make S differ from 1
    assert np.abs(rho / rho_star - 1.0).max() > 0.05


def test_normalised_summation_repairs_part_of_the_surface_deficit() -> None:
    """At the free surface of a tank at rest rho* is low (the truncated kernel); dividing by S
    moves it towards rho0, and in the interior the two formulations agree (S = 1)."""
    rho = {}
    for density in ("summation", "normalised_summation"):
        sim = simulation(small_tank(dx=0.05, density=density, eos="linear"))
        f = sim.state.fields
        rho[density] = f["rho"].copy()
    fluid = f["kind"] == FLUID
    z = f["x"][:, 1]
    top = fluid & (z == z[fluid].max())
    deep = fluid & (np.abs(z - 0.3) < 0.03) & (np.abs(f["x"][:, 0] - 0.3) < 0.1)
    plain, normalised = rho["summation"], rho["normalised_summation"]
    assert np.all(normalised[top] > plain[top]) and np.all(normalised[top] < 1000.0)
    assert np.abs(normalised[deep] / plain[deep] - 1.0).max() < EXACT


def test_renormalised_density_gradient_is_exact_for_a_linear_field() -> None:
    """L_i makes the gradient exact for a linear density, at the free surface and next to the
    walls too (fluid-only stencils, truncated there): the delta-SPH term then vanishes."""
    data = small_tank(dx=0.05, eos="linear", density_diffusion="antuono")
    data["scene"]["hydrostatic_start"] = True  # rho = rho0 + rho0 g depth / c0^2, linear in z
    sim = simulation(data)
    f = sim.state.fields
    fluid = f["kind"] == FLUID
    slope = -1000.0 * 9.81 / sim.ctx.sound_speed**2
    gradient = f["density_gradient"][fluid]
    assert np.abs(gradient - [0.0, slope]).max() < EXACT * abs(slope)
    raw = f["density_raw_gradient"][fluid]
    assert np.abs(raw[:, 1] / slope - 1.0).max() > 0.2  # what the renormalisation repaired


def noisy_hydrostatic_tank(filter_name: str, every: int = 1):  # type: ignore[no-untyped-def]
    data = small_tank(dx=0.05, eos="linear", density_reinitialisation={"name": filter_name, "every": every})
    data["scene"]["hydrostatic_start"] = True
    sim = simulation(data)
    return sim, sim.state.fields["rho"].copy()


@pytest.mark.parametrize("name", ["shepard", "mls"])
def test_filters_remove_density_noise(name: str) -> None:
    """Independent noise averaged over a kernel stencil: its standard deviation falls by about
    1 / sqrt(N_eff), N_eff = (sum W)^2 / sum W^2 ~ 10 neighbours here (measured 0.35 of the
    noise for both filters); the bound 0.5 leaves room for the surface particles' fewer
    neighbours. The wall particles keep their density."""
    sim, exact = noisy_hydrostatic_tank(name)
    f = sim.state.fields
    fluid = f["kind"] == FLUID
    noise = np.random.default_rng(1).normal(scale=0.5, size=len(exact)) * fluid
    f["rho"] += noise
    sim.evaluate.run_periodic(sim.state)
    error = f["rho"] - exact
    assert np.std(error[fluid]) < 0.5 * np.std(noise[fluid]), (np.std(error[fluid]), np.std(noise[fluid]))
    assert np.array_equal(f["rho"][~fluid], exact[~fluid])


def test_mls_keeps_a_linear_density_where_shepard_bends_it() -> None:
    """First-order consistency (Colagrossi & Landrini 2003): MLS reproduces the linear hydrostatic
    density at the truncated stencils of the surface and walls; the Shepard filter, zeroth
    order, pulls them towards the interior (measured 0.09 kg/m^3, 18 % of the density change
    over one dx)."""
    changes = {}
    for name in ("shepard", "mls"):
        sim, exact = noisy_hydrostatic_tank(name)
        sim.evaluate.run_periodic(sim.state)
        fluid = sim.state.fields["kind"] == FLUID
        changes[name] = np.abs(sim.state.fields["rho"] - exact)[fluid].max()
    step = 1000.0 * 9.81 * 0.05 / sim.ctx.sound_speed**2  # density change over one dx
    assert changes["mls"] < EXACT * 1000.0
    assert changes["shepard"] > 0.05 * step


def test_filter_runs_every_n_steps() -> None:
    """With every = 3 the density equals the unfiltered one after steps 1 and 2 and differs
    after step 3."""
    plain = simulation(small_tank(dx=0.1))
    filtered = simulation(small_tank(dx=0.1, density_reinitialisation={"name": "shepard", "every": 3}))
    for step in (1, 2, 3):
        run_steps(plain, 1)
        run_steps(filtered, 1)
        same = np.array_equal(plain.state.fields["rho"], filtered.state.fields["rho"])
        assert same == (step < 3), step


@pytest.mark.parametrize("name", ["shepard", "mls"])
def test_filter_with_summation_density_is_rejected(name: str, write_config) -> None:  # type: ignore[no-untyped-def]
    path = write_config(small_tank(density="summation", density_reinitialisation=name))
    result = subprocess.run([sys.executable, "-m", "sphfw", "validate", str(path)], capture_output=True, text=True,
                            check=False)
    assert result.returncode == 2, result.stderr
    assert "physics.density_reinitialisation" in result.stderr and "density: continuity" in result.stderr


def test_tank_with_delta_sph_and_mls_stays_at_rest() -> None:
    """The passes of both plugins in one scheme: 200 steps of the coarse tank stay finite, the
    fluid inside the walls and near rest (speeds below 1 % of c0)."""
    data = small_tank(dx=0.05, density_diffusion="antuono", density_reinitialisation={"name": "mls", "every": 20})
    data["scene"]["hydrostatic_start"] = True
    sim = run_steps(simulation(data), 200)
    f = sim.state.fields
    fluid = f["kind"] == FLUID
    assert np.all(np.isfinite(f["rho"])) and np.all(np.isfinite(f["v"]))
    assert f["x"][fluid, 1].min() > 0.0 and 0.0 < f["x"][fluid, 0].min() and f["x"][fluid, 0].max() < 0.6
    assert np.abs(f["v"][fluid]).max() < 0.01 * sim.ctx.sound_speed
