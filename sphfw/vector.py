"""Small numba helpers on the D-tuples (xij, vij, gradw) that pair terms receive."""
from __future__ import annotations

from numba import njit


@njit(inline="always")
def dot(a, b):  # type: ignore[no-untyped-def]
    """Euclidean inner product of two equal-length tuples."""
    s = 0.0
    for k in range(len(a)):
        s += a[k] * b[k]
    return s
