"""SPHERIC Test 2 (Kleefsman et al. 2005, J. Comput. Phys. 206, 363): the measured pressure at
the obstacle's probes, and the time of first impact. Used by docs/scripts/spheric_test2_report.py
and tests/test_spheric_test2.py."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import sphfw_std

DATA = Path(sphfw_std.__file__).resolve().parent / "data"
DEPTH = 0.55
"""The column's height H (m), the data's scale."""
GRAVITY = 9.81
RHO0 = 1000.0
IMPACT_LEVEL = 0.2
"""First impact: the first time a probe's pressure exceeds 0.2 rho g H (1.08 kPa). The measured
P1 rises from 0.03 to 0.45 rho g H between two samples 0.023 s apart; any level in between gives
the same time to within that."""


def kleefsman(probe: str) -> tuple[np.ndarray, np.ndarray]:
    """(t (s), p (Pa)) of probe ``P1`` or ``P3``: the digitised data scaled as PySPH plots it,
    T = t sqrt(g / H) and p / (rho g H) (its header), converted back."""
    T, p = np.loadtxt(DATA / f"kleefsman_2005_spheric2_pressure_{probe}.csv", delimiter=",", skiprows=3, unpack=True)
    return T / math.sqrt(GRAVITY / DEPTH), p * RHO0 * GRAVITY * DEPTH


def first_impact(t: np.ndarray, p: np.ndarray) -> float:
    """The first time p exceeds IMPACT_LEVEL rho g H, linearly interpolated between samples (nan
    if it never does; the sample itself where the one before is NaN, a probe with no fluid in reach)."""
    level = IMPACT_LEVEL * RHO0 * GRAVITY * DEPTH
    above = np.flatnonzero(p > level)
    if not len(above):
        return math.nan
    k = int(above[0])
    if k == 0 or not np.isfinite(p[k - 1]):
        return float(t[k])
    return float(t[k - 1] + (level - p[k - 1]) / (p[k] - p[k - 1]) * (t[k] - t[k - 1]))
