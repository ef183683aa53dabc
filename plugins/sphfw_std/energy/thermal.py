"""Thermal energy equation: the pressure work conjugate to the chosen pressure gradient, so that
kinetic plus internal energy is conserved by the pair interactions.

``form: symmetric`` (review eq 18; Monaghan 1992, eq 2.23), with ``pressure_gradient: symmetric``:

de_i/dt = 1/2 sum_j m_j (p_i / rho_i^2 + p_j / rho_j^2) v_ij . grad_i W_ij;

``form: pressure_sum``, with ``pressure_gradient: pressure_sum`` (whose force is
-sum_j m_i m_j (p_i + p_j) / (rho_i rho_j) grad_i W_ij, Colagrossi & Landrini 2003, eq 2.6):

de_i/dt = sum_j m_j p_i / (rho_i rho_j) v_ij . grad_i W_ij = (p_i / rho_i) sum_j V_j v_ij . grad_i W_ij,

the first law de = (p / rho^2) drho with the density rate rho_i sum_j V_j v_ij . grad_i W_ij of the
same paper (eq 2.5): a pair's work on i and on j, m_i m_j p_i / (rho_i rho_j) and its mirror, adds
up to minus the pair force's power. Viscous heating is added by the viscosity plugin (for
artificial viscosity 1/2 sum_j m_j Pi_ij v_ij . grad_i W_ij, Monaghan 1992, eq 4.1) as a term that
exists only when e does. Wall particles keep their e.
"""
from __future__ import annotations

from typing import Literal

from numba import njit
from pydantic import Field

from sphfw.sdk import FLUID, EnergyPlugin, Parameters, Requirement, Term, dot

from .._pressure_work import conjugate_work


@njit(inline="always")
def pressure_work(i, j, r, w, xij, vij, gradw, rho, p, m, kind, params):  # type: ignore[no-untyped-def]
    if kind[i] != FLUID:
        return 0.0
    return 0.5 * m[j] * (p[i] / (rho[i] * rho[i]) + p[j] / (rho[j] * rho[j])) * dot(vij, gradw)


@njit(inline="always")
def pressure_sum_work(i, j, r, w, xij, vij, gradw, rho, p, m, kind, params):  # type: ignore[no-untyped-def]
    if kind[i] != FLUID:
        return 0.0
    return m[j] * p[i] / (rho[i] * rho[j]) * dot(vij, gradw)


class ThermalParameters(Parameters):
    form: Literal["symmetric", "pressure_sum"] = Field(
        "symmetric", json_schema_extra={"unit": "-"},
        description="the pressure work's form: the conjugate of this physics.pressure_gradient")


class Thermal(EnergyPlugin):
    __doc__ = __doc__
    Parameters = ThermalParameters

    def terms(self) -> list[Term]:
        work = pressure_work if self.params.form == "symmetric" else pressure_sum_work  # type: ignore[attr-defined]
        return [Term(stage="force", func=work, reads=("rho", "p", "m", "kind"), target="de", rate_of="e")]

    def requirements(self) -> list[Requirement]:
        form = self.params.form  # type: ignore[attr-defined]
        other = "pressure_sum" if form == "symmetric" else "symmetric"
        return [Requirement("capability", conjugate_work(form), family="pressure_gradient", suggestion=form,
                            why=f"takes the pressure work of form {form}, which conserves energy with the pressure "
                                f"gradient of that form only (with pressure_gradient: {other}, set physics.energy: "
                                f"{{name: thermal, form: {other}}})")]
