"""Variable smoothing length keeps the neighbour count while a patch expands (Benz 1990)."""
from __future__ import annotations

import logging

import numpy as np
import pytest
from conftest import CONFIGS, load_yaml
from helpers import simulation

from sphfw.config import resolve
from sphfw.particles import FLUID
from sphfw.scene.build import build_scene
from sphfw.simulation import Simulation


def expanding_patch(smoothing: dict, blocks: list | None = None, **physics: object) -> Simulation:  # type: ignore[type-arg]
    """A 1D patch [0, 1] given the velocity field v = x - 1/2: its length doubles, and its
    density halves, by t = 1 s. Pressure is floored at 0, so nothing resists the expansion and
    the motion stays ballistic (v = const per particle)."""
    data = {
        "scene": {"dimension": 1, "dx": 0.01, "fluid": blocks or [{"box": {"lower": [0.0], "upper": [1.0]}}]},
        "physics": {"density": "summation", "smoothing_length": smoothing, "viscosity": "none",
                    "eos": {"name": "tait", "c0": 2.0, "pressure_floor": 0.0}, **physics},
        # a ballistic expansion at up to 0.25 c0, the density halving and the sound speed falling
        # with it (Tait: c ~ rho^3): Mach 1 and rho < 0.1 rho0 at the ends are reached by design,
        # and with the pressure floored nothing depends on them
        "run": {"t_end": 1.0, "progress": False, "health": {"mach": {"action": "off"}, "density": {"action": "off"}}},
        "output": {"every": 1.0},
    }
    sim = simulation(data)
    f = sim.state.fields
    f["v"][:, 0] = f["x"][:, 0] - 0.5
    sim.refresh()
    return sim


def central_neighbours(sim: Simulation) -> float:
    f = sim.state.fields
    centre = np.abs(f["x"][:, 0] - 0.5) < 0.1 * (1.0 + sim.state.time)
    return float(sim.state.rates["nn"][centre].mean())


@pytest.mark.parametrize("smoothing", [
    {"name": "benz_density"},
    {"name": "benz_density", "pair_average": "mean_kernel"},
    {"name": "continuity"},
    {"name": "constant"},
])
def test_neighbour_count_follows_the_smoothing_length(smoothing: dict) -> None:
    sim = expanding_patch(smoothing)
    before = central_neighbours(sim)
    while sim.state.time < 1.0 - 1e-12:
        sim.advance(t_stop=1.0)
    f = sim.state.fields
    centre = np.abs(f["x"][:, 0] - 0.5) < 0.2
    ratio = central_neighbours(sim) / before
    if smoothing["name"] == "constant":
        assert abs(ratio - 0.5) < 0.1, ratio  # half the neighbours are lost
        # ... and with h = 0.65 of the new spacing the kernel sum over-estimates the halved
        # density (by 7.6 %, measured), one reason to let h follow the flow.
        assert f["rho"][centre].min() > 510.0
    else:
        assert np.abs(f["rho"][centre] / 500.0 - 1.0).max() < 0.02  # the density has halved
        assert abs(ratio - 1.0) < 0.2, ratio  # issue 3, acceptance 4: within +-20 %
        # h follows the spacing: h = h_factor m / rho in 1D (Benz 1990), here 1.3 (1000 dx) / rho.
        assert np.abs(f["h"][centre] / (0.013 * 1000.0 / f["rho"][centre]) - 1.0).max() < 0.03


VARIABLE = [{"name": "benz_density"}, {"name": "continuity"}]


def test_h_follows_each_particles_own_mass_and_density() -> None:
    """Issue 35, item 4: blocks of their own density and spacing in a scene whose rho0 is left at
    its default 1000 kg/m^3. h_i = h_factor (m_i / rho_i)^(1/D) is each block's h_factor dx at
    the start and follows its own expansion; h0 (rho0 / rho)^(1/D) with the scene's h0 and rho0
    gave the block at rho = 0.5 h = 2000 times that (26 m for dx = 0.01)."""
    blocks = [{"box": {"lower": [0.0], "upper": [0.5]}, "density": 0.5},
              {"box": {"lower": [0.5], "upper": [1.0]}, "dx": 0.02, "density": 0.25}]  # equal masses
    for smoothing in VARIABLE:
        # the Tait fluid's c0 (rho / rho0)^3 is ~0 at rho = 5e-4 rho0: the acoustic step would be
        # seconds; the existing patch's 0.005 s instead (its motion is ballistic, exact either way)
        sim = expanding_patch(smoothing, blocks, timestep={"name": "fixed", "dt": 0.005})
        assert sim.cfg.scene.rho0 == 1000.0
        f = sim.state.fields
        x = f["x"][:, 0]
        for lower, upper, h in ((0.1, 0.4, 0.013), (0.6, 0.9, 0.026)):  # away from the ends and the seam
            inside = (x > lower) & (x < upper)
            assert np.allclose(f["h"][inside], h, rtol=0.01), (smoothing, h, f["h"][inside].max())
        while sim.state.time < 0.5 - 1e-12:
            sim.advance(t_stop=0.5)
        f = sim.state.fields
        x = f["x"][:, 0]
        left = (x > -0.1) & (x < 0.3)  # the left block's inside, its length 1.5 times its start's
        # h = 1.3 (m / rho) with the block's own m = 0.5 dx: 0.0195 by now, as rho = 0.5 / 1.5
        assert np.abs(f["h"][left] / (0.013 * 0.5 / f["rho"][left]) - 1.0).max() < 0.03, smoothing
        assert np.abs(f["h"][left] / 0.0195 - 1.0).max() < 0.03, smoothing


@pytest.mark.parametrize("smoothing", VARIABLE, ids=lambda s: s["name"])
def test_h_is_bounded_by_h_max_with_one_warning(smoothing: dict, caplog: pytest.LogCaptureFixture) -> None:  # type: ignore[type-arg]
    """Issue 35, item 6: h = min(h, h_max); the warning that it binds comes once. The patch's
    h grows from 1.3 dx = 0.013 to 0.0195 by t = 0.5 (its length 1.5 times); h_max = 0.016
    binds from t = 0.23 on in the middle, earlier at the ends."""
    sim = expanding_patch({**smoothing, "h_max": 0.016})
    with caplog.at_level(logging.WARNING, logger="sphfw"):
        while sim.state.time < 0.5 - 1e-12:
            sim.advance(t_stop=0.5)
            assert sim.state.fields["h"].max() <= 0.016  # after every step, both plugins
    f = sim.state.fields
    assert (f["h"] == 0.016).sum() > 0.9 * len(f["h"])  # it does bind, nearly everywhere
    noted = [r for r in caplog.records if "reached its bound h_max = 0.016 m" in r.getMessage()]
    assert len(noted) == 1, [r.getMessage() for r in caplog.records]


@pytest.mark.parametrize("smoothing", VARIABLE, ids=lambda s: s["name"])
def test_h_max_defaults_to_four_times_the_start_volume(smoothing: dict) -> None:  # type: ignore[type-arg]
    """Default h_max = 4^(1/D) times the largest fluid h at the start (``h_max_expansion``): in
    1D 4 times 1.3 dx of the coarser block, in 2D twice 1.3 dx."""
    def start(scene: dict) -> dict:  # type: ignore[type-arg]
        cfg = resolve({"scene": scene, "physics": {"density": "summation", "smoothing_length": smoothing,
                                                   "eos": {"name": "tait", "c0": 10.0}},
                       "run": {"t_end": 1.0}, "output": {"every": 1.0}}, source="test")
        return build_scene(cfg.scene_spec()).fields  # the plugins' start() included

    f = start({"dimension": 1, "dx": 0.01, "fluid": [{"box": {"lower": [0.0], "upper": [0.5]}},
                                                     {"box": {"lower": [0.5], "upper": [1.0]}, "dx": 0.02}]})
    assert np.allclose(f["h_max"], 4.0 * 1.3 * 0.02, rtol=1e-12)
    f = start({"dimension": 2, "dx": 0.05, "fluid": [{"box": {"lower": [0.0, 0.0], "upper": [0.5, 0.5]}}]})
    assert np.allclose(f["h_max"], 2.0 * 1.3 * 0.05, rtol=1e-12)
    f = start({"dimension": 3, "dx": 0.1, "fluid": [{"box": {"lower": [0.0, 0.0, 0.0], "upper": [0.5, 0.5, 0.5]}}]})
    assert np.allclose(f["h_max"], 4.0 ** (1.0 / 3.0) * 1.3 * 0.1, rtol=1e-12)


def test_a_gas_tube_with_free_ends_keeps_its_search_radius() -> None:
    """Issue 35, item 6: Sod's tube (coarsened 4 times) to t = 0.2 s. Its free ends expand into
    vacuum; with h unbounded their h grew to 0.30 m, 7.5 times the coarser block's 0.04 m, and
    the neighbour search, which covers the largest h, with it (measured). Bounded, h stops at
    h_max = 4 x 0.04 m (1D), the search radius with it, and the result in the compared window
    0.1 < x < 0.9 is the same to round-off: the ends are far from it."""
    data = load_yaml(CONFIGS / "sod_shock_tube_1d.yaml")
    data["scene"]["dx"], data["scene"]["fluid"][1]["dx"] = 0.005, 0.04
    data["run"]["progress"] = False
    runs = []
    for h_max in (None, 1.0e9):  # the default bound, and none in effect
        if h_max is not None:  # unbounded, h leaves the start's range: the 'neighbours' check would stop it
            data["physics"]["smoothing_length"] = {"name": "benz_density", "h_max": h_max}
            data["run"]["health"] = {"neighbours": {"action": "off"}}
        sim = simulation(data)
        while sim.state.time < 0.2 - 1e-12:
            sim.advance(t_stop=0.2)
        runs.append(sim)
    bounded, free = runs
    h = bounded.state.fields["h"][bounded.state.fields["kind"] == FLUID]
    assert h.max() == pytest.approx(4.0 * 0.04, rel=1e-12)
    assert bounded.evaluate.support_radius(bounded.state.fields["h"]) == pytest.approx(3.0 * 0.16)  # quintic: 3 h
    assert free.state.fields["h"].max() > 1.5 * h.max()  # what the bound prevents
    fields = [{name: sim.state.fields[name][np.argsort(sim.state.fields["id"])] for name in ("x", "rho", "p")}
              for sim in runs]
    window = (fields[0]["x"][:, 0] > 0.1) & (fields[0]["x"][:, 0] < 0.9)
    for name in ("x", "rho", "p"):
        assert np.abs(fields[0][name][window] - fields[1][name][window]).max() < 1e-9, name
