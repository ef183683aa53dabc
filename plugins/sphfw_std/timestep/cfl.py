"""Time step from the acoustic, force and diffusive conditions.

dt = cfl * min(dt_cv, dt_f), limited further by dt_visc, with
dt_cv = min_i h_i / (c_i + max_j |h_ij v_ij . x_ij / (r_ij^2 + 0.01 h_ij^2)|) (Monaghan 1992, eq 7.6),
dt_f = min_i sqrt(h_i / |a_i|) (Monaghan 1992; Monaghan & Kos 1999),
dt_diff = 0.125 h^2 / D (Morris, Fox & Zhu 1997, eq 23, for a kinematic viscosity; Cleary &
Monaghan 1999 for a thermal diffusivity), D the largest diffusion coefficient of the chosen
plugins, when there is one,
dt_e = C_e min_i (|e_i| + e_s) / |de_i/dt| when the internal energy is evolved (compressible
runs): no particle's internal energy changes by more than the fraction C_e in one step, the
value-to-derivative criterion of compressible and impact codes (e.g. OpenSPH's `derivative`
criterion, Sevecek et al. 2019), which keeps e positive where a gas expands towards vacuum and
resolves the heating at a shock in cold gas. The scale e_s = energy_floor * mean_i |e_i| keeps a
particle at e = 0 from stopping the run.
"""
from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit
from pydantic import Field

from sphfw.sdk import FLUID, Parameters, SceneContext, Term, TimestepPlugin

from .._monaghan import mu


@njit(inline="always")
def signal_speed(i, j, r, w, xij, vij, gradw, h, params):  # type: ignore[no-untyped-def]
    return abs(mu(r, xij, vij, 0.5 * (h[i] + h[j])))


@njit(cache=True, error_model="numpy")  # h/0 is inf, as in numpy: a cold gas at rest has c = 0
def fluid_limits(kind, h, c, vsig, dv):  # type: ignore[no-untyped-def]
    """Over the fluid: min h/(c + vsig) (dt_cv), min h/|a| (dt_f squared) and min h. One serial
    pass instead of numpy's masked copies and temporaries, which cost more than the force pass's
    per-particle work at a few thousand particles (and than a parallel launch: at 10^6 particles
    the pass takes under 1 % of a step)."""
    acoustic, force, smallest = np.inf, np.inf, np.inf
    for i in range(kind.shape[0]):
        if kind[i] != FLUID:
            continue
        accel2 = 0.0
        for a in range(dv.shape[1]):
            accel2 += dv[i, a] * dv[i, a]
        acoustic = min(acoustic, h[i] / (c[i] + vsig[i]))
        force = min(force, h[i] / max(np.sqrt(accel2), 1e-300))
        smallest = min(smallest, h[i])
    return acoustic, force, smallest


class CFLParameters(Parameters):
    cfl: float | None = Field(
        None, gt=0.0, le=4.0, json_schema_extra={"unit": "1"},
        description="Courant number applied to the acoustic and force conditions; default the "
                    "integrator's (0.25; euler 0.075)")
    diffusive_coefficient: float = Field(0.125, gt=0.0, le=1.0, json_schema_extra={"unit": "1"},
                                         description="coefficient of h^2/D (D: viscosity or diffusivity)")
    energy_coefficient: float | None = Field(0.3, gt=0.0, le=1.0, json_schema_extra={"unit": "1"},
                                             description="largest fraction by which a particle's "
                                             "internal energy may change in one step, when the energy is evolved; "
                                             "null: no energy condition")
    energy_floor: float = Field(0.1, gt=0.0, le=1.0, json_schema_extra={"unit": "1"},
                                description="energy scale added to |e| in the energy condition, as a "
                                "fraction of the mean |e| of the fluid")


class CFL(TimestepPlugin):
    __doc__ = __doc__
    Parameters = CFLParameters

    def terms(self) -> list[Term]:
        return [Term(stage="force", func=signal_speed, reads=("h",), target="vsig", reduction="max")]

    def time_step(self, state: Any, ctx: SceneContext, diffusivity: float) -> tuple[float, str]:
        f = state.fields
        acoustic, force_squared, smallest_h = fluid_limits(f["kind"], f["h"], f["c"], state.rates["vsig"], state.rates["dv"])
        cfl = self.params.cfl or ctx.courant_number  # type: ignore[attr-defined]
        candidates = {"acoustic": cfl * float(acoustic), "force": cfl * float(np.sqrt(force_squared))}
        if diffusivity > 0.0:
            candidates["diffusive"] = self.params.diffusive_coefficient * float(smallest_h) ** 2 / diffusivity  # type: ignore[attr-defined]
        if "de" in state.rates and self.params.energy_coefficient is not None:  # type: ignore[attr-defined]
            fluid = f["kind"] == FLUID
            candidates["energy"] = self.energy_condition(np.abs(f["e"][fluid]), np.abs(state.rates["de"][fluid]))
        limit = min(candidates, key=candidates.__getitem__)
        return candidates[limit], limit

    def energy_condition(self, energy: np.ndarray, energy_rate: np.ndarray) -> float:
        """dt_e of the module docstring; infinite for a fluid with no internal energy at all."""
        scale = self.params.energy_floor * (float(energy.mean()) if energy.size else 0.0)  # type: ignore[attr-defined]
        if scale == 0.0:
            return np.inf
        changing = energy_rate > 0.0
        with np.errstate(over="ignore"):  # a rate of 1e-300 gives an infinite time: no limit
            relative_time = (energy[changing] + scale) / energy_rate[changing]
        return self.params.energy_coefficient * float(relative_time.min(initial=np.inf))  # type: ignore[attr-defined]
