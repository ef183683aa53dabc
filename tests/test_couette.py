"""Couette flow started from rest (Morris, Fox & Zhu 1997, section 5.1): plates L = 1 mm apart,
the upper one moving at U, nu = 1e-6 m^2/s, periodic along x. With U = 1.25e-5 m/s,
Re = U L / nu = 0.0125. The series solution (Morris et al. 1997, eq 22) is

u(y, t) = U y / L + sum_n 2 U / (n pi) (-1)^n sin(n pi y / L) exp(-nu n^2 pi^2 t / L^2).

As in tests/test_poiseuille.py, dynamic boundary particles hold no slip where their first row
sits, dx/2 outside the walls' surfaces: the series is evaluated with the gap L + dx and y + dx/2.
The upper plate is a wall with ``velocity: [U, 0]``: its particles carry U into the pair terms
and keep their positions (translation along the periodic axis changes nothing).
"""
from __future__ import annotations

import numpy as np
import pytest
from helpers import simulation

from sphfw.particles import BOUNDARY, FLUID

L, NU, U = 1e-3, 1e-6, 1.25e-5
DECAY = L**2 / (np.pi**2 * NU)
"""Decay time of the slowest transient mode: 0.101 s."""
TIMES = (0.01, 0.05, 0.1, 0.6)
"""Transient times (0.1, 0.5 and 1 decay time) and the steady state (six decay times)."""


def series(y: np.ndarray, t: float, gap: float, terms: int = 200) -> np.ndarray:
    n = np.arange(1, terms + 1)[:, None]
    modes = 2 * U / (n * np.pi) * (-1.0) ** n * np.sin(n * np.pi * y / gap) * np.exp(-NU * (n * np.pi / gap) ** 2 * t)
    return U * y / gap + modes.sum(axis=0)


def couette(across: int, viscosity: str | dict = "morris_laminar") -> dict:
    dx = L / across
    length = 10 * dx
    channel = {"lower": [0.0, 0.0], "upper": [length, L]}
    return {
        "scene": {
            "dimension": 2, "dx": dx, "rho0": 1000.0, "hydrostatic_start": False,
            "fluid": [{"box": channel}],
            "walls": [{"inner": channel, "layers": 4, "open": ["left", "right", "top"]},
                      {"inner": channel, "layers": 4, "open": ["left", "right", "bottom"], "velocity": [U, 0.0]}],
            "domain": {"lower": [0.0, -5 * dx], "upper": [length, L + 5 * dx], "periodic": [True, False]},
        },
        "physics": {"kernel": {"name": "quintic_spline", "h_factor": 1.0}, "density": "continuity",
                    "viscosity": {"name": viscosity, "nu": NU} if isinstance(viscosity, str) else {**viscosity, "nu": NU},
                    # c0 = 100 U: Mach 0.01
                    "eos": {"name": "linear", "c0": 100 * U}},
        "run": {"t_end": 1.0, "progress": False},
        "output": {"every": 1.0},
    }


def wall_positions(f: dict[str, np.ndarray]) -> np.ndarray:
    """Wall particle positions in id order (the particles are re-sorted by cell as they run)."""
    walls = f["kind"] == BOUNDARY
    return f["x"][walls][np.argsort(f["id"][walls])]


def profile_errors(across: int, viscosity: str | dict = "morris_laminar") -> dict[float, float]:
    """L2 error of u over the fluid particles at each of TIMES, as a fraction of U."""
    sim = simulation(couette(across, viscosity))
    f = sim.state.fields
    walls_at_start = wall_positions(f)
    dx = L / across
    errors = {}
    for t in TIMES:
        while sim.state.time < t - 1e-12:
            sim.advance(t_stop=t)
        fluid = f["kind"] == FLUID
        y, u = f["x"][fluid, 1], f["v"][fluid, 0]
        exact = series(y + 0.5 * dx, t, L + dx)
        errors[t] = float(np.sqrt(np.mean((u - exact) ** 2)) / U)
        assert np.abs(f["v"][fluid, 1]).max() < 1e-3 * U  # the flow stays parallel
    assert np.array_equal(wall_positions(f), walls_at_start)  # the moving wall too stays in place
    return errors


def test_series_solution_starts_at_rest_and_ends_linear() -> None:
    """The reference itself: 0 at t = 0 inside the gap (Gibbs aside), U y / L at large t."""
    y = np.linspace(0.05, 0.95, 19) * L
    assert np.abs(series(y, 0.0, L, terms=4000)).max() < 0.01 * U
    assert np.allclose(series(y, 20 * DECAY, L), U * y / L, atol=1e-9 * U)


@pytest.mark.slow
def test_couette_profile_against_the_series_solution() -> None:
    errors = profile_errors(40)
    print(f"\nCouette, 40 particles across, L2 error / U at t = {TIMES}: {[round(100 * e, 3) for e in errors.values()]} %")
    # Acceptance (issue 5): at steady state within 2 % of u_max = U; the transient profiles, whose
    # shape changes by O(U) over a decay time, within the same bound.
    for t, error in errors.items():
        assert error < 0.02, (t, error)


def steady_profile(across: int, viscosity: str | dict) -> tuple[np.ndarray, np.ndarray]:
    """(y, u) of the fluid particles at the steady state (t = 0.6 s), in id order."""
    sim = simulation(couette(across, viscosity))
    while sim.state.time < TIMES[-1] - 1e-12:
        sim.advance(t_stop=TIMES[-1])
    f = sim.state.fields
    order = np.argsort(f["id"])
    fluid = (f["kind"] == FLUID)[order]
    return f["x"][order][fluid, 1], f["v"][order][fluid, 0]


STRESS_ZIGZAG = pytest.mark.xfail(
    strict=True, reason="known defect, measured 5.8 % of U: with the Laplacian part through the particle stress, "
    "the odd-even (zig-zag) velocity mode is not damped")


@pytest.mark.slow
@pytest.mark.parametrize("laplacian", ["morris", pytest.param("stress", marks=STRESS_ZIGZAG)])
def test_newtonian_stress_gives_the_laminar_steady_profile(laplacian: str) -> None:
    """Issue 5, acceptance 4: the full stress tensor and Morris' Laplacian give the same steady
    Couette profile to 2 % of U, at 20 particles across.

    ``laplacian: morris`` (the default) takes the Laplacian half of div tau from Morris' pair form
    and the rest from the stress; in shear flow the rest vanishes (measured difference 0 to
    round-off). ``laplacian: stress``, everything through the particle stress, leaves a zig-zag of
    about +-4 % of U between neighbouring particle rows on a mean profile 2.5 % off at the plates
    (measured 5.8 %): a mode alternating row by row has a zero SPH gradient, so the stress
    divergence cannot damp what the start-up excites. That case is a strict expected failure."""
    _, u_stress = steady_profile(20, {"name": "newtonian_stress", "laplacian": laplacian})
    _, u_laminar = steady_profile(20, "morris_laminar")
    difference = np.abs(u_stress - u_laminar).max() / U
    print(f"\nCouette steady state, 20 across, laplacian {laplacian}: max |u_newtonian - u_morris| = "
          f"{100 * difference:.3g} % of U")
    assert difference < 0.02, difference
