"""Small numba helpers on the D-tuples (xij, vij, gradw) that pair terms receive.

``outer`` and ``scaled`` return tuples whose length follows the arguments' lengths, fixed when
numba compiles a pass for one dimension; they let a sum term return a vector or a flattened
matrix contribution without allocating.
"""
from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit, types
from numba.extending import overload


@njit(inline="always")
def dot(a, b):  # type: ignore[no-untyped-def]
    """Euclidean inner product of two equal-length tuples."""
    s = 0.0
    for k in range(len(a)):
        s += a[k] * b[k]
    return s


def outer(a: tuple[float, ...], b: tuple[float, ...]) -> tuple[float, ...]:
    """a ⊗ b flattened in C order: (a0 b0, a0 b1, ..., a1 b0, ...)."""
    return tuple(x * y for x in a for y in b)


def scaled(a: tuple[float, ...], s: float) -> tuple[float, ...]:
    """The tuple a with every entry multiplied by s."""
    return tuple(x * s for x in a)


def _compiled_tuple_function(args: str, entries: list[str]) -> Any:
    """A function returning a tuple of the given entry expressions (its length is static)."""
    namespace: dict[str, Any] = {}
    exec(f"def impl({args}):\n    return ({', '.join(entries)},)", namespace)  # noqa: S102 - fixed templates
    return namespace["impl"]


@overload(outer, inline="always")
def _outer(a, b):  # type: ignore[no-untyped-def]
    if isinstance(a, types.BaseTuple) and isinstance(b, types.BaseTuple):
        return _compiled_tuple_function("a, b", [f"a[{i}] * b[{j}]" for i in range(len(a)) for j in range(len(b))])
    return None


@overload(scaled, inline="always")
def _scaled(a, s):  # type: ignore[no-untyped-def]
    if isinstance(a, types.BaseTuple):
        return _compiled_tuple_function("a, s", [f"a[{i}] * s" for i in range(len(a))])
    return None


@njit
def solve_small(a, b, tolerance):  # type: ignore[no-untyped-def]
    """(ok, x) with a x = b, by Gaussian elimination with partial pivoting (a is n x n, small).

    ``ok`` is False, and x is b unchanged, when a pivot falls below ``tolerance`` times the
    largest |a_kl|: the matrix is singular or nearly so (e.g. a kernel moment matrix of a
    particle whose neighbours lie on one line). ``a`` and ``b`` are not modified.
    """
    n = b.shape[0]
    m = a.copy()
    x = b.copy()
    scale = np.max(np.abs(m))
    if not scale > 0.0:
        return False, b.copy()
    for col in range(n):
        pivot = col
        for row in range(col + 1, n):
            if abs(m[row, col]) > abs(m[pivot, col]):
                pivot = row
        if abs(m[pivot, col]) < tolerance * scale:
            return False, b.copy()
        if pivot != col:
            for k in range(n):
                m[col, k], m[pivot, k] = m[pivot, k], m[col, k]
            x[col], x[pivot] = x[pivot], x[col]
        for row in range(col + 1, n):
            factor = m[row, col] / m[col, col]
            for k in range(col, n):
                m[row, k] -= factor * m[col, k]
            x[row] -= factor * x[col]
    for row in range(n - 1, -1, -1):
        s = x[row]
        for k in range(row + 1, n):
            s -= m[row, k] * x[k]
        x[row] = s / m[row, row]
    return True, x
