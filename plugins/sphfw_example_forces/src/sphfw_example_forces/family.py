"""The ``extra_forces`` family: body forces added to the momentum equation, any number per scheme."""
from __future__ import annotations

from sphfw.sdk import Family, Plugin


class ExtraForcePlugin(Plugin):
    """An acceleration acting on each fluid particle by itself (no neighbours): ``body`` terms on ``dv``."""

    family = "extra_forces"


EXTRA_FORCES = Family("extra_forces", "body forces per unit mass added to the momentum equation (any number)",
                      ExtraForcePlugin, default=(), cardinality="many")
