"""Pair quantities shared by Monaghan's artificial viscosity, the acoustic time-step condition
and XSPH (a helper module, not a plugin)."""
from __future__ import annotations

from numba import njit

from sphfw.sdk import dot


@njit(inline="always")
def mu(r, xij, vij, hij):  # type: ignore[no-untyped-def]
    """mu_ij = h_ij v_ij . x_ij / (r_ij^2 + 0.01 h_ij^2) (Monaghan 1992, eq 4.2)."""
    return hij * dot(vij, xij) / (r * r + 0.01 * hij * hij)


@njit(inline="always")
def inverse_mean_density(i, j, rho):  # type: ignore[no-untyped-def]
    """1 / rho_ij with rho_ij = (rho_i + rho_j) / 2 (Monaghan 1992, eqs 4.1 and 4.3). The
    viscosity and XSPH multiply by it: fused into one pair loop, the two calls compile to one
    division."""
    return 2.0 / (rho[i] + rho[j])
