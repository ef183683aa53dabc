"""The parameter every variable smoothing length shares: how a pair combines h_i and h_j."""
from __future__ import annotations

from typing import Literal

from pydantic import Field

from sphfw.plugin import Parameters


class VariableSmoothingParameters(Parameters):
    pair_average: Literal["mean_h", "mean_kernel"] = Field(
        "mean_h",
        json_schema_extra={"unit": "-"},
        description="mean_h: W(r, (h_i + h_j)/2); mean_kernel: (W(r, h_i) + W(r, h_j))/2 "
        "(Hernquist & Katz 1989); both keep the pair forces antisymmetric",
    )
