"""Newtonian viscous stress, the review's full stress tensor (eq 12 and the viscous part of eq 17):

(grad v)_i^ab = d v^b / d x^a = sum_j V_j (v_j^b - v_i^b) d W_ij / d x_i^a,  V_j = m_j / rho_j,
tau_i^ab = mu_i eps_i^ab,  eps^ab = (grad v)^ab + (grad v)^ba - (2/3) (div v) delta^ab  (eq 12),
dv_i^a/dt += sum_j m_j (tau_i^ab / rho_i^2 + tau_j^ab / rho_j^2) d W_ij / d x_i^b  (eq 17),

mu = rho nu. The velocity gradient is a neighbour pass before the force pass and the stress a
particle pass; walls take part like fluid (dynamic boundary particles: their velocity, zero or a
lid's, enters the gradient; their stress enters the sum), which gives no slip at the walls.
The 2/3 is the review's (three-dimensional) trace factor; for the nearly incompressible flows this
model is meant for, div v is small either way. The pair force is antisymmetric: momentum is kept.

``laplacian`` chooses how the part of div tau that is the Laplacian, mu lap v (from the
d v^a / d x^b half of eps), is discretised:

* ``"stress"``: as above, through the particle stress (the review's form). A velocity mode
  alternating from one particle row to the next has a zero SPH gradient, so this form cannot damp
  it: in steady Couette flow it leaves a zig-zag of about +-4 % of U (tests/test_couette.py).
* ``"morris"`` (default): with Morris, Fox & Zhu's pair Laplacian (``morris_laminar``), which damps
  that mode, and the stress tensor only for the rest, mu (d v^b / d x^a - 2/3 div v delta^ab),
  whose divergence is mu/3 grad div v. The continuum operator is the same; in a shear flow the
  second part vanishes and the model equals ``morris_laminar``.

Both are one compiled scheme: the choice weights the terms at run time. With an energy equation,
the viscous heating is the conjugate of each momentum term (the viscous part of eq 18 in the
symmetric form of Monaghan 1992, eq 3.6 with sigma for -p),
de_i/dt += -1/2 sum_j m_j (tau_i^ab / rho_i^2 + tau_j^ab / rho_j^2) v_ij^a d W_ij / d x_i^b, and
Morris' heating for his term, so the work the stress does on the kinetic energy returns as heat
exactly. nu enters the diffusive time-step condition.
"""
from __future__ import annotations

from typing import Literal, NamedTuple

from numba import njit
from pydantic import Field

from sphfw.sdk import (
    FLUID,
    FieldSpec,
    Parameters,
    SceneContext,
    Term,
    ViscosityPlugin,
    dot,
    outer,
    scaled,
)

from .morris_laminar import velocity_factor


@njit(inline="always")
def velocity_gradient(i, j, r, w, xij, vij, gradw, rho, m, params):  # type: ignore[no-untyped-def]
    # entry (a, b): gradw^a (v_j - v_i)^b V_j, with v_j - v_i = -v_ij
    return scaled(outer(gradw, vij), -m[j] / rho[j])


@njit(inline="always")
def _strain_entry(grad, i, k, d, laplacian_weight):  # type: ignore[no-untyped-def]
    """Entry k (flattened, row-major over d x d) of eps_i with its Laplacian half d v^a / d x^b
    weighted; 0 beyond d x d."""
    if k >= d * d:
        return 0.0
    a, b = k // d, k % d
    value = grad[i, a, b] + laplacian_weight * grad[i, b, a]
    if a == b:
        divergence = 0.0
        for c in range(d):
            divergence += grad[i, c, c]
        value -= 2.0 / 3.0 * divergence
    return value


@njit
def stress(i, rho, velocity_gradient, params):  # type: ignore[no-untyped-def]
    mu, s = rho[i] * params.nu, params.stress_weight
    d = velocity_gradient.shape[1]
    g = velocity_gradient
    tau = (mu * _strain_entry(g, i, 0, d, s), mu * _strain_entry(g, i, 1, d, s), mu * _strain_entry(g, i, 2, d, s),
           mu * _strain_entry(g, i, 3, d, s), mu * _strain_entry(g, i, 4, d, s), mu * _strain_entry(g, i, 5, d, s),
           mu * _strain_entry(g, i, 6, d, s), mu * _strain_entry(g, i, 7, d, s), mu * _strain_entry(g, i, 8, d, s))
    return (tau,)  # 9 entries: enough for 3D, read up to d x d


@njit(inline="always")
def stress_row(tau, i, j, a, wi, wj, gradw):  # type: ignore[no-untyped-def]
    """sum_b (tau_i^ab wi + tau_j^ab wj) gradw^b; 0 beyond the dimension."""
    d = len(gradw)
    if a >= d:
        return 0.0
    s = 0.0
    for b in range(d):
        s += (tau[i, a, b] * wi + tau[j, a, b] * wj) * gradw[b]
    return s


@njit(inline="always")
def acceleration(i, j, r, w, xij, vij, gradw, rho, m, viscous_stress, params):  # type: ignore[no-untyped-def]
    wi, wj = m[j] / (rho[i] * rho[i]), m[j] / (rho[j] * rho[j])
    return (stress_row(viscous_stress, i, j, 0, wi, wj, gradw), stress_row(viscous_stress, i, j, 1, wi, wj, gradw),
            stress_row(viscous_stress, i, j, 2, wi, wj, gradw))  # read up to the dimension


@njit(inline="always")
def heating(i, j, r, w, xij, vij, gradw, rho, m, kind, viscous_stress, params):  # type: ignore[no-untyped-def]
    if kind[i] != FLUID:
        return 0.0
    wi, wj = m[j] / (rho[i] * rho[i]), m[j] / (rho[j] * rho[j])
    work = 0.0
    for a in range(len(vij)):
        work += vij[a] * stress_row(viscous_stress, i, j, a, wi, wj, gradw)
    return -0.5 * work


@njit(inline="always")
def laplacian_acceleration(i, j, r, w, xij, vij, gradw, rho, h, m, params):  # type: ignore[no-untyped-def]
    return 0.0, 0.0, velocity_factor(r, xij, gradw, rho, h, m, i, j, params.nu * (1.0 - params.stress_weight))


@njit(inline="always")
def laplacian_heating(i, j, r, w, xij, vij, gradw, rho, h, m, kind, params):  # type: ignore[no-untyped-def]
    if kind[i] != FLUID:
        return 0.0
    return -0.5 * velocity_factor(r, xij, gradw, rho, h, m, i, j, params.nu * (1.0 - params.stress_weight)) * dot(vij, vij)


class NewtonianStressParameters(Parameters):
    nu: float = Field(1.0e-6, gt=0.0, json_schema_extra={"unit": "m^2/s"},
                      description="kinematic viscosity (m^2/s); default water at 20 C")
    laplacian: Literal["morris", "stress"] = Field(
        "morris", json_schema_extra={"unit": "-"},
        description="discretisation of the mu lap v part: Morris' pair Laplacian or the particle stress"
    )


class NewtonianStressRuntime(NamedTuple):
    nu: float
    stress_weight: float
    """The weight of the Laplacian half in the stress: 1 for "stress", 0 for "morris"."""


class NewtonianStress(ViscosityPlugin):
    __doc__ = __doc__
    Parameters = NewtonianStressParameters

    def terms(self) -> list[Term]:
        return [
            Term(stage="sum", func=velocity_gradient, reads=("rho", "m"), target="velocity_gradient"),
            Term(stage="particle", func=stress, reads=("rho", "velocity_gradient"), writes=("viscous_stress",)),
            Term(stage="force", func=acceleration, reads=("rho", "m", "viscous_stress"), target="dv", dv_form="vector"),
            Term(stage="force", func=heating, reads=("rho", "m", "kind", "viscous_stress"), target="de", requires=("e",)),
            Term(stage="force", func=laplacian_acceleration, reads=("rho", "h", "m"), target="dv", directions=("vij",)),
            Term(stage="force", func=laplacian_heating, reads=("rho", "h", "m", "kind"), target="de", requires=("e",)),
        ]

    def auxiliary_fields(self) -> list[FieldSpec]:
        return [
            FieldSpec("velocity_gradient", ("dim", "dim"), "(grad v)^ab = d v^b / d x^a"),
            FieldSpec("viscous_stress", ("dim", "dim"), "tau = mu eps (Pa)"),
        ]

    def runtime_parameters(self, ctx: SceneContext) -> NewtonianStressRuntime:
        return NewtonianStressRuntime(float(self.params.nu), 1.0 if self.params.laplacian == "stress" else 0.0)  # type: ignore[attr-defined]

    def kinematic_viscosity(self, ctx: SceneContext) -> float:
        return float(self.params.nu)  # type: ignore[attr-defined]
