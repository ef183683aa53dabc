"""XSPH velocity smoothing of the particle motion (Monaghan 1989, J. Comput. Phys. 82, 1-15, eq 2.4;
Monaghan 1992, eq 4.3):

dx_i/dt = v_i + eps sum_j (m_j / rho_ij) (v_j - v_i) W_ij,  rho_ij = (rho_i + rho_j) / 2,

so a particle moves with a velocity close to the average of its neighbours', which keeps
particles from interpenetrating in fast flows. Only the positions move with the smoothed
velocity; v itself is integrated from the momentum equation unchanged. The correction is
antisymmetric in i and j, so sum_i m_i dx_i/dt = sum_i m_i v_i: the centre of mass moves with the
total momentum. eps = 0.5 (Monaghan 1989). Walls that take part in the sums enter with their
velocity (zero, or a lid's).
"""
from __future__ import annotations

from typing import NamedTuple

from numba import njit
from pydantic import Field

from sphfw.sdk import Parameters, PositionCorrectionPlugin, SceneContext, Term

from .._monaghan import inverse_mean_density


class XSPHParameters(Parameters):
    epsilon: float = Field(0.5, ge=0.0, le=1.0, json_schema_extra={"unit": "1"},
                           description="weight of the neighbours' average velocity")


@njit(inline="always")
def position_rate(i, j, r, w, xij, vij, gradw, rho, m, params):  # type: ignore[no-untyped-def]
    # eps m_j / rho_ij (v_j - v_i) W_ij with v_j - v_i = -v_ij: the c coefficient of v_ij
    return 0.0, 0.0, -params.epsilon * m[j] * w * inverse_mean_density(i, j, rho)


class XSPHRuntime(NamedTuple):
    epsilon: float


class XSPH(PositionCorrectionPlugin):
    __doc__ = __doc__
    Parameters = XSPHParameters

    def terms(self) -> list[Term]:
        return [Term(stage="force", func=position_rate, reads=("rho", "m"), target="dx", directions=("vij",))]

    def runtime_parameters(self, ctx: SceneContext) -> XSPHRuntime:
        return XSPHRuntime(float(self.params.epsilon))  # type: ignore[attr-defined]
