"""A linear drag: dv_i/dt += -k v_i (Stokes drag per unit mass, a porous medium's Darcy term
with k = nu / K; a falling body's speed tends to |a| / k under a constant force a)."""
from __future__ import annotations

from typing import NamedTuple

from numba import njit
from pydantic import Field

from sphfw.sdk import Parameters, SceneContext, Term, padded_row, scaled

from .family import ExtraForcePlugin


@njit
def drag(i, v, params):  # type: ignore[no-untyped-def]
    """-k v_i, padded to three entries."""
    return scaled(padded_row(v, i), -params.coefficient)


class LinearDragParameters(Parameters):
    coefficient: float = Field(ge=0.0, json_schema_extra={"unit": "1/s"}, description="k, the drag per unit velocity (1/s)")


class LinearDragRuntime(NamedTuple):
    coefficient: float
    """k (1/s)"""


class LinearDrag(ExtraForcePlugin):
    __doc__ = __doc__
    Parameters = LinearDragParameters

    def terms(self) -> list[Term]:
        return [Term(stage="body", func=drag, reads=("v",), target="dv")]

    def runtime_parameters(self, ctx: SceneContext) -> LinearDragRuntime:
        return LinearDragRuntime(self.params.coefficient)  # type: ignore[attr-defined]
