"""What every variable smoothing length shares: how a pair combines h_i and h_j, and the bound
h <= h_max with its per-particle field."""
from __future__ import annotations

from typing import Literal

import numpy as np
from numba import njit
from pydantic import Field

from sphfw.sdk import FLUID, FieldSpec, Parameters, SceneContext

H_MAX_FIELD = "h_max"
"""The per-particle bound of h (m), set at the start: the field name sphfw's health checks watch
(``sphfw.health.H_MAX_FIELD``) to warn once when h reaches it."""
H_MAX_EXPANSION = 4.0
"""Default ``h_max_expansion``: h_max = 4^(1/D) times the largest fluid h at the start."""


class VariableSmoothingParameters(Parameters):
    pair_average: Literal["mean_h", "mean_kernel"] = Field(
        "mean_h",
        json_schema_extra={"unit": "-"},
        description="mean_h: W(r, (h_i + h_j)/2); mean_kernel: (W(r, h_i) + W(r, h_j))/2 "
        "(Hernquist & Katz 1989); both keep the pair forces antisymmetric",
    )
    h_max: float | None = Field(
        None, gt=0, json_schema_extra={"unit": "m"},
        description="largest smoothing length a fluid particle may take (m): h = min(h, h_max); default "
        "h_max_expansion^(1/D) times the largest fluid h at the start. The neighbour search covers the "
        "largest h of all particles, so a few particles expanding into vacuum (the free ends of a gas) "
        "would otherwise slow every particle's pair loops; a warning is logged when the bound first binds",
    )
    h_max_expansion: float = Field(
        H_MAX_EXPANSION, ge=1, json_schema_extra={"unit": "1"},
        description="sets the default h_max = h_max_expansion^(1/D) times the largest fluid h at the start: h "
        "follows an expansion until a particle's volume (m / rho) has grown h_max_expansion times that of the "
        "coarsest block at the start, and the neighbour search's ball is at most h_max_expansion times the "
        "start's, in any dimension",
    )


def h_max_field() -> FieldSpec:
    return FieldSpec(H_MAX_FIELD, (), "largest h this particle may take (m): h_max of the smoothing-length plugin")


def set_h_max(params: VariableSmoothingParameters, fields: dict[str, np.ndarray], ctx: SceneContext) -> None:
    """Fill the h_max field: the parameter, or h_max_expansion^(1/D) times the largest fluid h at
    the start (each block's own h_factor dx: simulation's ``_set_block_states``). With the volume
    per particle ~ h^D, a bound on h is a bound on the expansion h follows and on the search
    ball's volume (the pair loops' cost), both by h_max_expansion whatever D."""
    fluid = fields["kind"] == FLUID
    largest = float(fields["h"][fluid].max(initial=0.0)) or ctx.h
    default = params.h_max_expansion ** (1.0 / ctx.dimension) * largest
    fields[H_MAX_FIELD][:] = params.h_max if params.h_max is not None else default


@njit(inline="always")
def bounded_h(i, h, h_max, kind, params):  # type: ignore[no-untyped-def]
    """h = min(h, h_max) for a fluid particle; a wall particle keeps its h."""
    if kind[i] != FLUID:
        return (h[i],)
    return (min(h[i], h_max[i]),)
