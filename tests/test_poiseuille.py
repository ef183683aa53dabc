"""Morris, Fox & Zhu (1997) laminar viscosity: plane Poiseuille flow in a periodic channel.

The channel of Morris et al. (1997, section 5.1): width L = 1 mm, nu = 1e-6 m^2/s, body force
F = 2e-4 m/s^2 along the periodic x axis, so u_max = F L^2 / (8 nu) = 2.5e-5 m/s and Re = 0.0125;
the steady profile is u(y) = F / (2 nu) (y - y0) (y1 - y) between the no-slip lines y0, y1.
Dynamic boundary particles hold no slip where the first row of wall particles sits, dx/2
outside the walls' inner surface, so y0 = -dx/2 and y1 = L + dx/2 (against the geometric walls
the error is first order in dx: measured 23 % of u_max at 10 particles across, 11 % at 20).
"""
from __future__ import annotations

import numpy as np
import pytest
from helpers import simulation

from sphfw.particles import FLUID

L, NU, F = 1e-3, 1e-6, 2e-4


def channel(across: int) -> dict:
    dx = L / across
    length = 10 * dx
    return {
        "scene": {
            "dimension": 2, "dx": dx, "rho0": 1000.0, "gravity": [F, 0.0], "hydrostatic_start": False,
            "fluid": [{"box": {"lower": [0.0, 0.0], "upper": [length, L]}}],
            "walls": [{"inner": {"lower": [0.0, 0.0], "upper": [length, L]}, "layers": 4, "open": ["left", "right"]}],
            "domain": {"lower": [0.0, -5 * dx], "upper": [length, L + 5 * dx], "periodic": [True, False]},
        },
        "physics": {"kernel": {"name": "quintic_spline", "h_factor": 1.0}, "density": "continuity",
                    "viscosity": {"name": "morris_laminar", "nu": NU},
                    # c0 = 50 u_max: Mach 0.02, density variations ~ 4e-4
                    "eos": {"name": "linear", "c0": 1.25e-3}},
        "run": {"t_end": 1.0, "progress": False},
        "output": {"every": 1.0},
    }


def steady_error(across: int, norm: str = "max") -> float:
    """Largest (``norm="max"``) or RMS (``"l2"``) |u - u_exact| over the fluid at t = 0.6 s (six
    decay times L^2 / (pi^2 nu)), as a fraction of u_max."""
    sim = simulation(channel(across))
    while sim.state.time < 0.6 - 1e-12:
        sim.advance(t_stop=0.6)
    f = sim.state.fields
    fluid = f["kind"] == FLUID
    dx = L / across
    y, u = f["x"][fluid, 1], f["v"][fluid, 0]
    width = L + dx
    exact = F / (2 * NU) * (y + 0.5 * dx) * (L + 0.5 * dx - y)
    # The flow stays parallel: measured 1.1e-5 of u_max across the channel (weak compressibility).
    assert np.abs(f["v"][fluid, 1]).max() < 1e-4 * F * width**2 / (8 * NU)
    deviation = np.abs(u - exact)
    size = deviation.max() if norm == "max" else np.sqrt(np.mean(deviation**2))
    return float(size / (F * width**2 / (8 * NU)))


@pytest.mark.slow
def test_poiseuille_profile_converges_to_the_analytic_one() -> None:
    coarse, fine = steady_error(10), steady_error(20)
    # Measured 1.57 % (10 across) and 0.87 % (20 across) of u_max; a viscosity off by a factor 2
    # doubles or halves u_max (errors of 50 % or more).
    assert fine < 0.02, fine
    assert fine < 0.7 * coarse, (coarse, fine)


@pytest.mark.slow
def test_poiseuille_l2_error_at_40_particles_across() -> None:
    """Issue 5, acceptance 1: L2 error at most 2 % of u_max at steady state, 40 particles across."""
    error = steady_error(40, norm="l2")
    print(f"\nPoiseuille, 40 particles across: L2 error {100 * error:.3f} % of u_max")
    assert error < 0.02, error
