"""Pair quantity shared by Monaghan's artificial viscosity and the acoustic time-step condition
(a helper module, not a plugin)."""
from __future__ import annotations

from numba import njit

from sphfw.vector import dot


@njit(inline="always")
def mu(r, xij, vij, hij):  # type: ignore[no-untyped-def]
    """mu_ij = h_ij v_ij . x_ij / (r_ij^2 + 0.01 h_ij^2) (Monaghan 1992, eq 4.2)."""
    return hij * dot(vij, xij) / (r * r + 0.01 * hij * hij)
