"""The capability that pairs a pressure gradient with the energy equation's pressure work (a
helper module, not a plugin): the pressure work of a form conserves kinetic plus internal energy
only beside the pressure gradient of the same form, its conjugate (``energy/thermal.py``: Monaghan
1992, eq 2.23; Colagrossi & Landrini 2003, eqs 2.5 and 2.6)."""
from __future__ import annotations


def conjugate_work(form: str) -> str:
    """The capability a pressure gradient of ``form`` declares, and ``energy: thermal`` of that form requires."""
    return f"pressure work: {form}"
