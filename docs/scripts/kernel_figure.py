"""Shape and derivative of every registered kernel, and its lattice errors at its default width.

For every kernel installed in the ``sphfw.kernel`` entry-point group, at its default h_factor
(h = h_factor dx), plots W dx^2 and dW/dr dx^3 in the 2D normalisation against r/dx, and prints
the table of ``docs/theory.md``: support, default h_factor, the kernel's standard deviation per
coordinate in 2D, the number of 2D lattice points within the support (the particle itself
included), and the zeroth-moment lattice error |sum_j dx^D W(x_i - x_j) - 1| at a point of an
infinite regular lattice of spacing dx in 1D, 2D and 3D.

    python docs/scripts/kernel_figure.py                       # writes docs/figures/kernels.png

Needs matplotlib (``pip install -e ".[plot]"`` or ``".[dev]"``).
"""
from __future__ import annotations

import argparse
import itertools
import math
from pathlib import Path

import numpy as np
from report_run import save_figure

from sphfw.registry import get_registry

FIGURE = Path(__file__).resolve().parent.parent / "figures" / "kernels.png"


def lattice_sum(kernel, dim: int) -> tuple[float, int]:  # type: ignore[no-untyped-def]
    """(sum_j dx^D W(x_j) - 1, number of lattice points with r < support h) around a lattice point,
    in units of dx, at the kernel's default h_factor."""
    hf = kernel.h_factor
    n = math.ceil(kernel.support * hf) + 1
    idx = np.array(list(itertools.product(range(-n, n + 1), repeat=dim)), dtype=float)
    r = np.sqrt((idx**2).sum(axis=1))
    w = np.array([kernel.shape(float(q), dim) for q in r / hf])
    total = kernel.normalisation(dim) / hf**dim * float(w.sum())
    return total - 1.0, int((r < kernel.support * hf).sum())


def standard_deviation(kernel, dim: int) -> float:  # type: ignore[no-untyped-def]
    """sqrt(int x_1^2 W dV) in units of dx at the default h_factor (per coordinate)."""
    from scipy import integrate

    sphere = {1: 2.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}[dim]
    knots = [float(k) for k in range(1, math.ceil(kernel.support))]
    m2, _ = integrate.quad(lambda q: sphere * q ** (dim - 1) * q * q * kernel.shape(q, dim), 0.0, kernel.support,
                           points=knots or None, limit=200)
    return kernel.h_factor * math.sqrt(kernel.normalisation(dim) * m2 / dim)


def error_cell(error: float) -> str:
    return "0 (exact)" if abs(error) < 1e-15 else f"{abs(error):.1e}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--figure", type=Path, default=FIGURE, help=f"output image (default {FIGURE})")
    args = parser.parse_args()

    registry = get_registry()
    kernels = []
    for name in registry.names("kernel"):
        cls = registry.get("kernel", name).cls
        kernels.append((name, cls(cls.Parameters())))

    print("| kernel | support | default h_factor | std. dev. 2D | neighbours 2D | zeroth-moment error 1D | 2D | 3D |")
    print("|---|---|---|---|---|---|---|---|")
    for name, kernel in kernels:
        errors = [lattice_sum(kernel, dim) for dim in (1, 2, 3)]
        cells = " | ".join(error_cell(e) for e, _ in errors)
        print(f"| `{name}` | {kernel.support:g}h | {kernel.h_factor:g} | {standard_deviation(kernel, 2):.2f} dx "
              f"| {errors[1][1]} | {cells} |")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_w, ax_d) = plt.subplots(1, 2, figsize=(10.0, 4.0))
    for k, (name, kernel) in enumerate(kernels):
        hf = kernel.h_factor
        sigma = kernel.normalisation(2)
        rdx = np.linspace(0.0, kernel.support * hf * 1.02, 600)  # r / dx
        q = rdx / hf
        w = np.array([kernel.shape(float(v), 2) for v in q]) * sigma / hf**2
        dw = np.array([kernel.dshape(float(v), 2) for v in q]) * sigma / hf**3
        style = "-" if k < 10 else "--"
        label = f"{name} (h = {hf:g} dx)"
        ax_w.plot(rdx, w, style, color=f"C{k % 10}", lw=1.3, label=label)
        ax_d.plot(rdx, dw, style, color=f"C{k % 10}", lw=1.3, label=label)
    ax_w.set_ylabel(r"$W\,\Delta x^2$ (2D)")
    ax_d.set_ylabel(r"$\partial W/\partial r\,\Delta x^3$ (2D)")
    ax_w.set_title("kernel")
    ax_d.set_title("derivative")
    for ax in (ax_w, ax_d):
        ax.set_xlabel(r"$r/\Delta x$")
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.grid(alpha=0.3)
    ax_w.legend(fontsize=8)
    fig.suptitle("sphfw kernels at their default h = h_factor dx, 2D normalisation")
    save_figure(fig, args.figure)


if __name__ == "__main__":
    main()
