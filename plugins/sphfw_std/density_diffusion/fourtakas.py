"""Density diffusion of Fourtakas et al. (2019, Computers & Fluids 190, 346-361), the
Molteni & Colagrossi term with the hydrostatic density difference taken out:

D rho_i / Dt += delta h_ij c0 sum_j psi_ij . grad_i W_ij V_j,
psi_ij = 2 (rho^T_ji - rho^H_ji) x_ji / |x_ji|^2, V_j = m_j / rho_j, x_ji = x_j - x_i,
rho^T_ji = rho_j - rho_i, rho^H_ji = rho0 g . x_ji / c0^2,

with g the gravity vector. rho^H_ji is the difference of the hydrostatic density between j and i:
the pressure at rest differs by p_j - p_i = rho0 g . x_ji, which the EOS maps to a density
difference. Fourtakas et al. take that difference through the Tait EOS; DualSPHysics computes
it as rho0 ((1 + rho0 g . x_ji / B)^(1/gamma) - 1), B = c0^2 rho0 / gamma, the Tait EOS inverted
at a pressure rho0 g . x_ji above p = 0. This plugin
uses its linearisation in rho0 g . x_ji / B, rho0 g . x_ji / c0^2, which

* is exact for the linear EOS p = c0^2 (rho - rho0): a hydrostatic column, rho = rho0 + rho0 |g|
  depth / c0^2, makes every pair's psi_ij vanish, so the term does not diffuse the hydrostatic
  gradient at a free surface or next to a wall where the stencil is truncated (the flaw of the
  Molteni & Colagrossi term that this form fixes);
* is, unlike the power form, antisymmetric in i and j, so sum_i V_i D_i still vanishes and the
  term keeps the volume integral of rho;
* for Tait differs from the exact hydrostatic difference rho^H_j - rho^H_i by a relative
  (1 - 1/gamma) p_i / B to leading order, as the power form does (that form is exact only for a
  pair with p_i = 0): 3 % at the bottom of a column with the default c0 = 10 sqrt(2 g H), where
  p / B = gamma / 200. The two forms differ from each other by a relative O(rho0 |g| r_ij / B).

Without gravity it is the Molteni & Colagrossi term. delta is dimensionless (0.1 usual); c0 is the
EOS reference sound speed, h_ij the pair mean. As for ``molteni_colagrossi``, only fluid-fluid
pairs of one material diffuse (wall particles neither give nor receive a flux; DualSPHysics' "Fourtakas (full)"
option also leaves wall pairs out, its plain "Fourtakas" option switches the term off for fluid
particles with a wall neighbour). In a scene of several materials rho0 and c0 are the scene's
(``scene.rho0``, the fastest material's c0) for every material's hydrostatic part. Needs
``density: continuity``.
"""
from __future__ import annotations

from typing import ClassVar, NamedTuple

from numba import njit

from sphfw.sdk import FLUID, SceneContext, Term, dot

from .molteni_colagrossi import MolteniColagrossi


@njit(inline="always")
def density_diffusion(i, j, r, w, xij, vij, gradw, rho, m, h, kind, params):  # type: ignore[no-untyped-def]
    delta, c0, rho0 = params.delta, params.c0, params.rho0
    gravity = (params.gx, params.gy, params.gz)
    if kind[i] != FLUID or kind[j] != FLUID or r <= 0.0:  # coincident particles: gradw = 0
        return 0.0
    g_dot_xij = 0.0
    for k in range(len(xij)):
        g_dot_xij += gravity[k] * xij[k]
    # rho^T_ji - rho^H_ji with x_ji = -x_ij, times -1 from x_ji . gradw = -x_ij . gradw
    excess_ij = (rho[i] - rho[j]) - rho0 * g_dot_xij / (c0 * c0)
    psi_dot_gradw = 2.0 * excess_ij * dot(xij, gradw) / (r * r)
    return delta * 0.5 * (h[i] + h[j]) * c0 * psi_dot_gradw * m[j] / rho[j]


class FourtakasRuntime(NamedTuple):
    delta: float
    c0: float
    rho0: float
    gx: float
    gy: float
    gz: float
    """The body acceleration g, padded with zeros to three components"""


class Fourtakas(MolteniColagrossi):
    __doc__ = __doc__
    name: ClassVar[str] = "fourtakas"

    def terms(self) -> list[Term]:
        return [Term(stage="force", func=density_diffusion, reads=("rho", "m", "h", "kind"), target="drho", within_material=True)]

    def runtime_parameters(self, ctx: SceneContext) -> FourtakasRuntime:
        return FourtakasRuntime(self.params.delta, ctx.sound_speed, ctx.rho0, *ctx.gravity_xyz)  # type: ignore[attr-defined]
