"""What the equations of state p(rho, e) share (a helper module, not a plugin): the specific
internal energy e is evolved by the energy equation, and every such law here is of the
Mie-Grueneisen form p = p_ref(rho) + Gamma(rho) rho e (Menikoff & Plohr 1989, section 2.2): the
ideal and stiffened gases, JWL, the shock Hugoniot of water.

A law gives a ``@njit`` particle function ``state(i, rho, e, params) -> (p, c)`` and, for the
initial state, the two parts ``p_ref(rho)`` and ``Gamma(rho) rho`` at numpy arrays. The sound
speed follows from c^2 = (dp/drho)_e + (p / rho^2) (dp/de)_rho (Menikoff & Plohr 1989, eq 2.4),
which tests/test_eos_energy.py checks against finite differences of p.
"""
from __future__ import annotations

from collections.abc import Callable

import numpy as np

from sphfw.sdk import ConfigError, EOSPlugin, Requirement, SceneContext, Term


class EnergyEOS(EOSPlugin):
    """Base of the EOS plugins p(rho, e): ``state`` is the particle function, ``reference_parts``
    the split p = p_ref + (Gamma rho) e."""

    weakly_compressible = False
    state: Callable[..., tuple[float, float]]

    def reference_parts(self, rho: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(p_ref(rho), Gamma(rho) rho) at the densities ``rho``."""
        raise NotImplementedError

    def terms(self) -> list[Term]:
        return [Term(stage="particle", func=self.state, reads=("rho", "e"), writes=("p", "c"))]

    def requirements(self) -> list[Requirement]:
        return [Requirement("evolved", "e", family="energy", why="is an equation of state p(rho, e)",
                            suggestion="thermal")]

    @property
    def needs_initial_pressure(self) -> bool:
        """Whether each fluid block's initial state takes its pressure (to set e)."""
        return True

    def sound_speed(self, ctx: SceneContext) -> float:
        """The largest initial sound speed of the fluid blocks, from their density and pressure."""
        states = [(rho, p if p is not None else 0.0) for rho, p in ctx.block_states
                  if p is not None or not self.needs_initial_pressure]
        if not states:
            raise ConfigError("scene.fluid: an equation of state p(rho, e) needs the initial pressure of "
                              "each fluid block (scene.fluid.N.pressure)")
        rho = np.array([rho for rho, _ in states], dtype=float)
        _, e = self.initial_state(rho, np.array([p for _, p in states], dtype=float), ctx)
        params = self.runtime_parameters(ctx)
        return max(float(self.state.py_func(i, rho, e, params)[1]) for i in range(len(rho)))  # type: ignore[attr-defined]

    def initial_state(self, rho: np.ndarray, p: np.ndarray, ctx: SceneContext) -> tuple[np.ndarray, np.ndarray]:
        """e = (p - p_ref(rho)) / (Gamma(rho) rho): the energy at which the law gives ``p``."""
        reference, gruneisen_rho = self.reference_parts(rho)
        return rho, (p - reference) / gruneisen_rho

    def density_for_pressure(self, p: np.ndarray, ctx: SceneContext) -> np.ndarray:
        raise ConfigError("scene.hydrostatic_start: needs a barotropic equation of state (tait, linear); "
                          "give each block's density and pressure instead")
