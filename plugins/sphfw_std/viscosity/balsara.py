"""Monaghan's artificial viscosity with the shear limiter of Balsara (1995, J. Comput. Phys. 121,
357-372): Pi_ij of ``monaghan_artificial`` multiplied by f_ij = (f_i + f_j) / 2,

f_i = |div v_i| / (|div v_i| + |curl v_i| + 1e-4 c_i / h_i),

which is near 1 in compression (a shock: |div v| >> |curl v|) and near 0 in shear, where the
artificial viscosity would only damp the flow. div v and curl v come from the velocity gradient
dv^b/dx^a = sum_j V_j (v_j - v_i)^b d_a W_ij of a neighbour pass before the force pass (the same
field as ``newtonian_stress``'s). In 1D there is no curl: f_i = |div v| / (|div v| + 1e-4 c / h),
near 1 in any expansion or compression, so the limiter acts only in two and three dimensions.
"""
from __future__ import annotations

import math

from numba import njit

from sphfw.sdk import FLUID, FieldSpec, Term, dot

from .monaghan_artificial import MonaghanArtificial, viscous_pressure
from .newtonian_stress import velocity_gradient


@njit(inline="always")
def limiter(i, velocity_gradient, c, h, params):  # type: ignore[no-untyped-def]
    """Balsara's f_i from the velocity gradient tensor of particle i (a particle term, once per
    particle rather than in every pair)."""
    dim = velocity_gradient.shape[1]
    divergence = 0.0
    curl2 = 0.0
    for a in range(dim):
        divergence += velocity_gradient[i, a, a]
        for b in range(a + 1, dim):
            rotation = velocity_gradient[i, a, b] - velocity_gradient[i, b, a]
            curl2 += rotation * rotation
    return (abs(divergence) / (abs(divergence) + math.sqrt(curl2) + 1e-4 * c[i] / h[i]),)


@njit(inline="always")
def _limited_pressure(r, xij, vij, rho, c, h, i, j, balsara_limiter, params):  # type: ignore[no-untyped-def]
    return 0.5 * (balsara_limiter[i] + balsara_limiter[j]) * viscous_pressure(r, xij, vij, rho, c, h, i, j,
                                                                              params.alpha, params.beta)


@njit(inline="always")
def acceleration(i, j, r, w, xij, vij, gradw, rho, c, h, m, balsara_limiter, params):  # type: ignore[no-untyped-def]
    return -m[j] * _limited_pressure(r, xij, vij, rho, c, h, i, j, balsara_limiter, params), 0.0, 0.0


@njit(inline="always")
def heating(i, j, r, w, xij, vij, gradw, rho, c, h, m, kind, balsara_limiter, params):  # type: ignore[no-untyped-def]
    if kind[i] != FLUID:
        return 0.0
    return 0.5 * m[j] * _limited_pressure(r, xij, vij, rho, c, h, i, j, balsara_limiter, params) * dot(vij, gradw)


class Balsara(MonaghanArtificial):
    __doc__ = __doc__

    def terms(self) -> list[Term]:
        av = ("rho", "c", "h", "m")
        return [
            Term(stage="sum", func=velocity_gradient, reads=("rho", "m"), target="velocity_gradient"),
            Term(stage="particle", func=limiter, reads=("velocity_gradient", "c", "h"), writes=("balsara_limiter",)),
            Term(stage="force", func=acceleration, reads=(*av, "balsara_limiter"), target="dv", directions=("gradw",)),
            Term(stage="force", func=heating, reads=(*av, "kind", "balsara_limiter"), target="de", requires=("e",)),
        ]

    def auxiliary_fields(self) -> list[FieldSpec]:
        return [FieldSpec("velocity_gradient", ("dim", "dim"), "dv^b/dx^a = sum_j V_j (v_j - v_i)^b d_a W_ij"),
                FieldSpec("balsara_limiter", (), "f_i")]
