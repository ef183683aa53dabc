"""Small numba helpers on the D-tuples (xij, vij, gradw) that pair terms receive.

``outer``, ``scaled``, ``combined``, ``row`` and ``pair_matrix_product`` return tuples whose length follows the arguments' lengths, fixed when
numba compiles a pass for one dimension; they let a sum term return a vector or a flattened
matrix contribution without allocating.

They are plain ``@njit`` functions and overloads, not ``inline="always"``: LLVM inlines these
few float operations into the pair loop anyway (the shipped configs' states are the same to the
last bit either way, benchmarks/state_regression.py), while numba's own IR inlining re-typed
them at every call and made a 3D scheme with kernel gradient correction and SPS compile in 75 s
instead of 12 s (serial build, measured). Terms that take arrays keep ``inline="always"``.
"""
from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit, types
from numba.extending import overload


@njit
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


@overload(outer)
def _outer(a, b):  # type: ignore[no-untyped-def]
    if isinstance(a, types.BaseTuple) and isinstance(b, types.BaseTuple):
        return _compiled_tuple_function("a, b", [f"a[{i}] * b[{j}]" for i in range(len(a)) for j in range(len(b))])
    return None


@overload(scaled)
def _scaled(a, s):  # type: ignore[no-untyped-def]
    if isinstance(a, types.BaseTuple):
        return _compiled_tuple_function("a, s", [f"a[{i}] * s" for i in range(len(a))])
    return None


def row(a: np.ndarray, j: int, like: tuple[float, ...]) -> tuple[float, ...]:
    """Row j of a 2D array as a tuple as long as ``like`` (e.g. v_j with the length of xij)."""
    return tuple(a[j, d] for d in range(len(like)))


@overload(row)
def _row(a, j, like):  # type: ignore[no-untyped-def]
    if isinstance(like, types.BaseTuple):
        return _compiled_tuple_function("a, j, like", [f"a[j, {d}]" for d in range(len(like))])
    return None


@njit
def padded_row(a, j):  # type: ignore[no-untyped-def]
    """Row j of an (N, D) array as a 3-tuple, zero beyond D: a vector for particle terms, which
    have no D-tuple to take the length from (the generated code writes the first D entries)."""
    d = a.shape[1]
    return (a[j, 0], a[j, 1] if d > 1 else 0.0, a[j, 2] if d > 2 else 0.0)


def combined(a: tuple[float, ...], b: tuple[float, ...], s: float) -> tuple[float, ...]:
    """a + s b, entry by entry."""
    return tuple(x + s * y for x, y in zip(a, b))


@overload(combined)
def _combined(a, b, s):  # type: ignore[no-untyped-def]
    if isinstance(a, types.BaseTuple) and isinstance(b, types.BaseTuple) and len(a) == len(b):
        return _compiled_tuple_function("a, b, s", [f"a[{i}] + s * b[{i}]" for i in range(len(a))])
    return None


def pair_matrix_product(a: np.ndarray, i: int, j: int, wi: float, wj: float, g: tuple[float, ...]) -> tuple[float, ...]:
    """(wi a_i + wj a_j) g for the (N, D, D) array a: a blend of two particles' matrices applied
    to a D-tuple (a corrected kernel gradient)."""
    d = len(g)
    return tuple(sum((wi * a[i, r, c] + wj * a[j, r, c]) * g[c] for c in range(d)) for r in range(d))


@overload(pair_matrix_product)
def _pair_matrix_product(a, i, j, wi, wj, g):  # type: ignore[no-untyped-def]
    if isinstance(g, types.BaseTuple):
        d = len(g)
        entries = [" + ".join(f"(wi * a[i, {r}, {c}] + wj * a[j, {r}, {c}]) * g[{c}]" for c in range(d)) for r in range(d)]
        return _compiled_tuple_function("a, i, j, wi, wj, g", entries)
    return None


@njit
def _padded(a, b, n, r, c):  # type: ignore[no-untyped-def]
    """Entry (r, c) of a embedded in the 4 x 4 identity (c == 4: entry r of b, padded with 0)."""
    if c == 4:
        return b[r] if r < n else 0.0
    if r < n and c < n:
        return a[r, c]
    return 1.0 if r == c else 0.0


@njit
def _det4(m00, m01, m02, m03, m10, m11, m12, m13, m20, m21, m22, m23, m30, m31, m32, m33):  # type: ignore[no-untyped-def]
    """Determinant of a 4 x 4 matrix by the Laplace expansion over the 2 x 2 minors of its
    first two and last two rows."""
    s0 = m00 * m11 - m10 * m01
    s1 = m00 * m12 - m10 * m02
    s2 = m00 * m13 - m10 * m03
    s3 = m01 * m12 - m11 * m02
    s4 = m01 * m13 - m11 * m03
    s5 = m02 * m13 - m12 * m03
    c5 = m22 * m33 - m32 * m23
    c4 = m21 * m33 - m31 * m23
    c3 = m21 * m32 - m31 * m22
    c2 = m20 * m33 - m30 * m23
    c1 = m20 * m32 - m30 * m22
    c0 = m20 * m31 - m30 * m21
    return s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0


@njit
def _det_with_column(a, b, n, k):  # type: ignore[no-untyped-def]
    """det of the padded 4 x 4 matrix with column k replaced by b (k = 4: none replaced)."""
    c0, c1, c2, c3 = (4 if k == 0 else 0), (4 if k == 1 else 1), (4 if k == 2 else 2), (4 if k == 3 else 3)
    return _det4(
        _padded(a, b, n, 0, c0), _padded(a, b, n, 0, c1), _padded(a, b, n, 0, c2), _padded(a, b, n, 0, c3),
        _padded(a, b, n, 1, c0), _padded(a, b, n, 1, c1), _padded(a, b, n, 1, c2), _padded(a, b, n, 1, c3),
        _padded(a, b, n, 2, c0), _padded(a, b, n, 2, c1), _padded(a, b, n, 2, c2), _padded(a, b, n, 2, c3),
        _padded(a, b, n, 3, c0), _padded(a, b, n, 3, c1), _padded(a, b, n, 3, c2), _padded(a, b, n, 3, c3),
    )


@njit
def solve_small(a, b, tolerance):  # type: ignore[no-untyped-def]
    """(ok, x) with a x = b for an n x n matrix a, n <= 4, by Cramer's rule; x is a 4-tuple,
    zero beyond n, and nothing is allocated (a particle pass calls it for every particle).

    ``ok`` is False, and x is b (padded), when |det a| falls below ``tolerance`` times the
    product of the row norms (Hadamard's bound, so the test does not depend on the rows' units):
    the matrix is singular or nearly so, e.g. a kernel moment matrix of a particle whose
    neighbours lie on one line. For the well-conditioned moment matrices of SPH (det / bound
    near 1) Cramer's rule is as accurate as elimination.
    """
    n = b.shape[0]
    bound = 1.0
    for r in range(n):
        norm2 = 0.0
        for c in range(n):
            norm2 += a[r, c] * a[r, c]
        bound *= np.sqrt(norm2)
    det = _det_with_column(a, b, n, 4)
    padded_b = (_padded(a, b, n, 0, 4), _padded(a, b, n, 1, 4), _padded(a, b, n, 2, 4), _padded(a, b, n, 3, 4))
    if not abs(det) > tolerance * bound:
        return False, padded_b
    x = (_det_with_column(a, b, n, 0) / det, _det_with_column(a, b, n, 1) / det,
         _det_with_column(a, b, n, 2) / det, _det_with_column(a, b, n, 3) / det)
    return True, x
