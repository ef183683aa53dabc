"""Pictures of a run folder: a snapshot's particles coloured by a field, an animation of every
snapshot, the diagnostics over time. ``sphfw plot`` and ``sphfw animate`` call these. One
module because the three pictures share the reading of a run folder and the disc scaling.

matplotlib (the ``plot`` extra) is imported only when a picture is drawn, with the Agg backend
(no display needed). Bad input raises :class:`sphfw.export.RunInputError` (exit 2 on the command
line); a missing matplotlib raises :class:`MissingPlotDependency` (exit 1).

What a snapshot picture shows: the fluid particles as discs coloured by the field (a vector
field such as ``v`` by its magnitude, ``v_x`` ... by a component), each disc twice as wide
as the particle's own spacing (m/rho)^(1/D), in data units, so that the discs close up
into a continuum at any resolution and figure size; wall particles (kind 1) in grey; particles
that left the domain (kind 2) not at all. 1D runs: the field against x. 3D runs: a slice, x
against z, of the particles within half their own spacing of the plane y = ``slice_y`` (by
default the particle row nearest the middle of the scene's y-range), so that a closed tank's
front wall does not hide the fluid as it would in a projection.
"""
from __future__ import annotations

import difflib
import re
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .errors import SphfwError
from .export import RunInputError, read_fields, snapshot_files, snapshot_times
from .particles import BOUNDARY, FLUID, OUTSIDE

_NAMES = {"p": "pressure", "rho": "density", "v": "speed", "e": "specific internal energy",
          "h": "smoothing length", "m": "mass", "id": "particle id"}
_UNITS = {"p": "Pa", "rho": "kg/m^3", "v": "m/s", "e": "J/kg", "h": "m", "id": ""}
_AXES = "xyz"
_DISC = 2.0
"""Disc diameter over the particle spacing. sqrt(2) covers a square lattice, but a flowing
fluid's particles line up in rows up to about 2 spacings apart (a dam break's spreading sheet),
which sqrt(2) leaves as white streaks; 2 closes them, at the cost of a surface drawn half a
spacing outside the outermost particles' centres (the fluid's own edge is half a spacing out)."""
_ROBUST = (1.0, 99.0)
"""Default colour range in 2D and 3D: these percentiles of the fluid's values (a pressure spike at
an impact would otherwise wash out the rest); the colour bar shows arrows where values lie beyond.
1D plots show every value (the y range is the field's full range)."""
_SAMPLES = 400_000
"""Values an animation keeps, over all its frames, to take the percentiles of (a random sample of
each frame's when there are more), so that its memory does not grow with the run."""


class MissingPlotDependency(SphfwError):
    """matplotlib (or Pillow for GIFs) is not installed (exit 1)."""


def _pyplot() -> Any:
    try:
        import matplotlib
    except ImportError:
        raise MissingPlotDependency("plotting needs matplotlib: install sphfw[plot] "
                                    "(pip install 'sphfw[plot]', or pip install -e '.[plot]' in a clone)") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


@dataclass
class _Frame:
    """What one snapshot gives a picture: positions, values, kinds and disc sizes."""

    time: float
    dim: int
    slice_y: float | None
    x: np.ndarray
    values: np.ndarray
    kind: np.ndarray
    size: np.ndarray


def available_fields(fields: dict[str, np.ndarray]) -> list[str]:
    """The names ``plot`` accepts for a snapshot: every dataset but x and kind, and the
    components (``v_x``, ``v_y``, ...) of the vector datasets."""
    names = [n for n in fields if n not in ("x", "kind")]
    order = {n: i for i, n in enumerate(("p", "rho", "v", "e", "h", "m", "id"))}
    names.sort(key=lambda n: (order.get(n, len(order)), n))
    comps = [f"{n}_{_AXES[a]}" for n in names if fields[n].ndim == 2 for a in range(fields[n].shape[1])]
    return names + comps


def _check_field(field: str, fields: dict[str, np.ndarray]) -> None:
    names = available_fields(fields)
    if field not in names:
        close = difflib.get_close_matches(field, names, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise RunInputError(f"unknown field {field!r}{hint} (available: {', '.join(names)})")


def _values(fields: dict[str, np.ndarray], field: str) -> np.ndarray:
    match = re.fullmatch(r"(\w+)_([xyz])", field)
    if field not in fields and match:
        return fields[match.group(1)][:, _AXES.index(match.group(2))].astype(float)
    arr = fields[field]
    return np.linalg.norm(arr, axis=1) if arr.ndim == 2 else arr.astype(float)


def field_label(field: str, dim: int) -> str:
    """The colour bar's label: name, symbol and SI unit, e.g. ``pressure p (Pa)``."""
    match = re.fullmatch(r"(\w+)_([xyz])", field)
    base = match.group(1) if match and field not in _NAMES else field
    if base == "m":  # per unit depth in 2D, per unit area in 1D
        unit = {3: "kg", 2: "kg/m", 1: "kg/m^2"}.get(dim, "kg")
    else:
        unit = _UNITS.get(base, "")
    if base == "v" and field != "v":
        name, symbol = "velocity", field
    else:
        name, symbol = _NAMES.get(base, ""), ("|v|" if field == "v" else field)
    text = f"{name} {symbol}".strip()
    return f"{text} ({unit})" if unit else text


def time_stamp(time: float) -> str:
    """``t = 0.500 s``; short times keep three significant digits."""
    return f"t = {time:.3f} s" if time == 0 or abs(time) >= 0.01 else f"t = {time:.3g} s"


def _default_slice_y(path: Path) -> float:
    """The y of the particle nearest the middle of the snapshot's y-range (leavers aside)."""
    fields, _ = read_fields(path)
    y = fields["x"][:, 1]
    if "kind" in fields:
        y = y[fields["kind"] != OUTSIDE]
    if not y.size:
        return 0.0
    middle = 0.5 * (y.min() + y.max())
    return float(y[np.argmin(np.abs(y - middle))])


def _frame(path: Path, field: str, slice_y: float | None = None) -> _Frame:
    fields, attrs = read_fields(path)
    _check_field(field, fields)
    x = fields["x"].reshape(len(fields["x"]), -1)
    dim = int(attrs.get("dimension", x.shape[1]))
    n = len(x)
    kind = fields["kind"] if "kind" in fields else np.full(n, FLUID)
    values = _values(fields, field)
    if "m" in fields and "rho" in fields:
        with np.errstate(divide="ignore", invalid="ignore"):
            size = (fields["m"] / fields["rho"]) ** (1.0 / dim)
    else:
        size = np.full(n, np.nan)
    bad = ~np.isfinite(size) | (size <= 0)
    if bad.any():  # no usable volume: the typical spacing of the others, else the box over sqrt(N)
        good = size[~bad]
        extent = float(np.ptp(x, axis=0).max()) if n > 1 else 1.0
        size = np.where(bad, np.median(good) if good.size else extent / max(n, 1) ** (1.0 / dim), size)
    keep = kind != OUTSIDE
    if dim == 3:
        if slice_y is None:
            slice_y = _default_slice_y(path)
        keep &= np.abs(x[:, 1] - slice_y) <= 0.5 * size
    else:
        slice_y = None
    return _Frame(float(attrs["time"]), dim, slice_y, x[keep], values[keep], kind[keep], size[keep])


def _pick(files: list[Path], time: float | None) -> int:
    if time is None:
        return len(files) - 1
    times = snapshot_times(files)
    span = max(float(times[-1] - times[0]), 1.0)
    tol = 1e-9 * span
    if not (times[0] - tol <= time <= times[-1] + tol):
        raise RunInputError(f"t = {time:g} s is outside the run: its snapshots span {times[0]:g} to {times[-1]:g} s "
                            f"({len(times)} snapshots)")
    return int(np.argmin(np.abs(times - time)))


def _colour_range(values: np.ndarray, vmin: float | None, vmax: float | None, robust: bool) -> tuple[float, float]:
    finite = values[np.isfinite(values)]
    if not finite.size:
        lo, hi = 0.0, 1.0
    else:
        lo, hi = np.percentile(finite, _ROBUST) if robust else (finite.min(), finite.max())
    lo = float(lo) if vmin is None else vmin
    hi = float(hi) if vmax is None else vmax
    if hi <= lo:
        if vmin is not None and vmax is not None:
            raise RunInputError(f"colour range: vmax ({vmax:g}) must exceed vmin ({vmin:g})")
        pad = max(abs(lo), abs(hi)) * 1e-3 or 1e-12  # a uniform field: a narrow band around it
        if vmin is None and vmax is None:
            lo, hi = lo - pad, hi + pad
        elif vmin is None:
            lo = hi - pad
        else:
            hi = lo + pad
    return lo, hi


def _plane(frame: _Frame) -> np.ndarray:
    """The drawn coordinates: x in 1D, x, y in 2D, x, z of the slice in 3D."""
    return frame.x[:, [0, 2]] if frame.dim == 3 else frame.x[:, : min(frame.dim, 2)]


class _Extent:
    """What the frames of a picture share, gathered one frame at a time: the box every frame's
    discs fit in, the fluid's value range and a sample of its values for the colour range."""

    def __init__(self, frames: int) -> None:
        self.dim = 0
        self.low = np.full(2, np.inf)
        self.high = np.full(2, -np.inf)
        self.vmin, self.vmax = np.inf, -np.inf
        self.samples: list[np.ndarray] = []
        self.per_frame = max(1, _SAMPLES // max(frames, 1))
        self.rng = np.random.default_rng(0)

    def add(self, frame: _Frame) -> None:
        self.dim = frame.dim
        xy = _plane(frame)
        if len(xy):
            r = frame.size[:, None] * (_DISC / 2) if frame.dim > 1 else 0.0
            self.low[: xy.shape[1]] = np.minimum(self.low[: xy.shape[1]], (xy - r).min(axis=0))
            self.high[: xy.shape[1]] = np.maximum(self.high[: xy.shape[1]], (xy + r).max(axis=0))
        values = frame.values[(frame.kind == FLUID) & np.isfinite(frame.values)]
        if values.size:
            self.vmin, self.vmax = min(self.vmin, float(values.min())), max(self.vmax, float(values.max()))
            if values.size > self.per_frame:
                values = self.rng.choice(values, self.per_frame, replace=False)
            self.samples.append(values)

    def colour_range(self, vmin: float | None, vmax: float | None) -> tuple[float, float]:
        values = np.concatenate(self.samples) if self.samples else np.zeros(0)
        return _colour_range(values, vmin, vmax, robust=self.dim > 1)

    def extend(self, lo: float, hi: float) -> str:
        below, above = self.vmin < lo, self.vmax > hi
        return "both" if below and above else "min" if below else "max" if above else "neither"

    def limits(self) -> tuple[tuple[float, float], tuple[float, float]]:
        if not np.all(np.isfinite(self.low[: min(self.dim, 2)])):
            return (0.0, 1.0), (0.0, 1.0)
        return (float(self.low[0]), float(self.high[0])), (float(self.low[1]), float(self.high[1]))

    def figsize(self, width: float) -> tuple[float, float]:
        if self.dim == 1:
            return width, width * 0.5
        (x0, x1), (y0, y1) = self.limits()
        aspect = (y1 - y0) / max(x1 - x0, 1e-300)
        # the axes take about 75 % of the width (the colour bar the rest), the title ~0.9 in
        return width, float(np.clip(width * 0.75 * aspect + 0.9, 2.5, 2.0 * width))


class _Picture:
    """A figure that draws frames of one run with a fixed colour range and fixed axes limits."""

    def __init__(self, extent: _Extent, field: str, lo: float, hi: float, figsize: tuple[float, float] | None,
                 dpi: float, cmap: str) -> None:
        plt = _pyplot()
        from matplotlib.cm import ScalarMappable
        from matplotlib.colors import Normalize

        self.plt, self.dim, self.field = plt, extent.dim, field
        self.norm = Normalize(lo, hi)
        self.cmap = plt.get_cmap(cmap)
        self.fig, self.ax = plt.subplots(figsize=figsize or extent.figsize(8.0), dpi=dpi, layout="constrained")
        ax = self.ax
        label = field_label(field, self.dim)
        (x0, x1), (y0, y1) = extent.limits()
        if self.dim == 1:
            ax.set_xlabel("x (m)")
            ax.set_ylabel(label)
            pad = 0.02 * max(x1 - x0, 1e-12)
            ax.set_xlim(x0 - pad, x1 + pad)
            span = hi - lo
            ax.set_ylim(lo - 0.05 * span, hi + 0.05 * span)
            ax.grid(True, alpha=0.3)
        else:
            ax.set_xlim(x0, x1)
            ax.set_ylim(y0, y1)
            ax.set_aspect("equal")
            ax.set_xlabel("x (m)")
            ax.set_ylabel("z (m)" if self.dim == 3 else "y (m)")
            mappable = ScalarMappable(self.norm, self.cmap)
            self.fig.colorbar(mappable, ax=ax, label=label, extend=extent.extend(lo, hi),
                              shrink=1.0 if y1 - y0 > 0.5 * (x1 - x0) else 0.9)
        self.artists: list[Any] = []

    def draw(self, frame: _Frame) -> None:
        from matplotlib.collections import EllipseCollection

        for artist in self.artists:
            artist.remove()
        self.artists = []
        ax = self.ax
        fluid, wall = frame.kind == FLUID, frame.kind == BOUNDARY
        suffix = f" (slice at y = {frame.slice_y:.4g} m)" if frame.slice_y is not None else ""
        ax.set_title(time_stamp(frame.time) + suffix, fontsize=10)
        if self.dim == 1:
            if wall.any():
                self.artists += ax.plot(frame.x[wall, 0], frame.values[wall], "s", color="0.6", ms=3, label="walls")
            self.artists += ax.plot(frame.x[fluid, 0], frame.values[fluid], ".", color="C0", ms=3)
            return
        xy = _plane(frame)
        for mask, coloured in ((wall, False), (fluid, True)):
            idx = np.flatnonzero(mask)
            if not idx.size:
                continue
            d = frame.size[idx] * _DISC
            coll = EllipseCollection(d, d, np.zeros_like(d), units="xy", offsets=xy[idx],
                                     offset_transform=ax.transData, linewidths=0, antialiaseds=True)
            if coloured:
                coll.set_array(frame.values[idx])
                coll.set_cmap(self.cmap)
                coll.set_norm(self.norm)
            else:
                coll.set_facecolor("0.62")
            ax.add_collection(coll)
            self.artists.append(coll)

    def close(self) -> None:
        self.plt.close(self.fig)


_IMAGE_EXTENSIONS = (".png", ".pdf", ".svg", ".jpg", ".jpeg")


def _image_format(output: Path, allowed: tuple[str, ...]) -> str:
    ext = output.suffix.lower()
    if ext not in allowed:
        shown = ext or "no extension"
        raise RunInputError(f"{output}: unknown output extension ({shown}); write one of {', '.join(allowed)}")
    return "jpeg" if ext == ".jpg" else ext[1:]


def _save(fig: Any, output: Path, fmt: str) -> None:
    from .io import atomic_path

    with atomic_path(output) as tmp:
        fig.savefig(tmp, format=fmt)


def default_plot_name(field: str, time: float) -> str:
    return f"plot_{field}_{time:.6g}.png"


def plot_field(run_path: str | Path, field: str = "p", time: float | None = None, output: str | Path | None = None,
               *, vmin: float | None = None, vmax: float | None = None, figsize: tuple[float, float] | None = None,
               dpi: float = 150, cmap: str = "viridis", slice_y: float | None = None) -> Path:
    """Draw the snapshot nearest to ``time`` (default the last) coloured by ``field`` and save it
    to ``output`` (default ``RUN/plot_<field>_<time>.png``; .png, .pdf, .svg or .jpg); return the path.

    The colour range is [vmin, vmax], by default the 1st to 99th percentile of the fluid's
    values. ``figsize`` (inches) and ``dpi`` fix the image size; by default 8 inches wide and as
    tall as the scene's aspect needs. 3D runs: the slice at y = ``slice_y`` (module docstring)."""
    files = snapshot_files(run_path)
    index = _pick(files, time)
    frame = _frame(files[index], field, slice_y)
    out = Path(output) if output is not None else Path(run_path) / default_plot_name(field, frame.time)
    fmt = _image_format(out, _IMAGE_EXTENSIONS)
    extent = _Extent(1)
    extent.add(frame)
    lo, hi = extent.colour_range(vmin, vmax)
    picture = _Picture(extent, field, lo, hi, figsize, dpi, cmap)
    try:
        picture.draw(frame)
        _save(picture.fig, out, fmt)
    finally:
        picture.close()
    return out


def mp4_encoder() -> bool:
    """Whether matplotlib can write .mp4: a system ffmpeg, else the one imageio-ffmpeg ships
    (then matplotlib's ``animation.ffmpeg_path`` is pointed at it)."""
    import matplotlib
    from matplotlib.animation import writers

    if writers.is_available("ffmpeg"):
        return True
    try:
        import imageio_ffmpeg

        exe = imageio_ffmpeg.get_ffmpeg_exe()
    except (ImportError, RuntimeError, OSError):  # not installed, or no binary for this platform
        return False
    if not shutil.which(exe):
        return False
    matplotlib.rcParams["animation.ffmpeg_path"] = exe
    return writers.is_available("ffmpeg")


def animate(run_path: str | Path, field: str = "p", output: str | Path | None = None, fps: float = 10.0, *,
            vmin: float | None = None, vmax: float | None = None, figsize: tuple[float, float] | None = None,
            dpi: float = 100, cmap: str = "viridis", slice_y: float | None = None) -> Path:
    """Every snapshot of the run as a frame, coloured by ``field`` over a colour range fixed for the
    whole run (by default the 1st to 99th percentile of the fluid's values over every
    snapshot), axes fixed to the box every frame fits in. ``output`` .mp4 (default
    ``RUN/animation_<field>.mp4``) needs an ffmpeg encoder; without one the animation is written
    as .gif beside it and a note goes to stderr. Return the path written.

    The snapshots are read twice (once for the ranges, once to draw), one at a time."""
    files = snapshot_files(run_path)
    out = Path(output) if output is not None else Path(run_path) / f"animation_{field}.mp4"
    ext = out.suffix.lower()
    if ext not in (".mp4", ".gif"):
        raise RunInputError(f"{out}: unknown output extension ({ext or 'no extension'}); write .mp4 or .gif")
    if fps <= 0:
        raise RunInputError(f"fps must be positive (got {fps:g})")
    if slice_y is None and _dimension(files[0]) == 3:
        slice_y = _default_slice_y(files[0])  # one plane for every frame
    extent = _Extent(len(files))
    for path in files:
        extent.add(_frame(path, field, slice_y))
    lo, hi = extent.colour_range(vmin, vmax)
    _pyplot()
    from matplotlib.animation import FFMpegWriter, PillowWriter

    if ext == ".mp4" and not mp4_encoder():
        gif = out.with_suffix(".gif")
        print(f"sphfw: no mp4 encoder (no ffmpeg on PATH and imageio-ffmpeg not installed: pip install "
              f"'sphfw[plot]'); writing {gif} instead of {out}", file=sys.stderr)
        out, ext = gif, ".gif"
    if ext == ".gif":
        try:
            import PIL  # noqa: F401  (matplotlib's pillow writer)
        except ImportError:
            raise MissingPlotDependency("writing a GIF needs Pillow: install sphfw[plot]") from None
    picture = _Picture(extent, field, lo, hi, figsize, dpi, cmap)
    if ext == ".mp4":
        w, h = picture.fig.get_size_inches() * dpi  # yuv420p needs even pixel dimensions
        picture.fig.set_size_inches(2 * np.ceil(w / 2) / dpi, 2 * np.ceil(h / 2) / dpi)
        writer: Any = FFMpegWriter(fps=fps, codec="h264", extra_args=["-pix_fmt", "yuv420p"])
    else:
        writer = PillowWriter(fps=fps)
    from .io import atomic_path

    try:
        with atomic_path(out) as tmp:
            # the temporary name keeps the extension last: ffmpeg picks the container from it
            target = tmp.with_name(tmp.name + ext)
            try:
                with writer.saving(picture.fig, str(target), dpi):
                    for path in files:
                        picture.draw(_frame(path, field, slice_y))
                        writer.grab_frame()
                target.replace(tmp)
            finally:
                target.unlink(missing_ok=True)
    finally:
        picture.close()
    return out


_ENERGIES = ("kinetic_energy", "potential_energy", "mechanical_energy", "internal_energy", "total_energy")


def plot_diagnostics(run_path: str | Path, output: str | Path | None = None, *, dpi: float = 120) -> Path:
    """Stacked panels over time from ``diagnostics.nc``: the energies present, the largest fluid
    speed, the time step, and the mass change relative to the start (with the counts of leaked
    particles and particles outside the domain when any). ``output`` default
    ``RUN/diagnostics.png``. Return the path written."""
    import xarray as xr

    run = Path(run_path)
    path = run / "diagnostics.nc"
    if not run.is_dir():
        raise RunInputError(f"{run}: no such run folder")
    if not path.exists():
        raise RunInputError(f"{run}: not a sphfw run folder (no diagnostics.nc); `sphfw run CONFIG -o {run}` writes one")
    out = Path(output) if output is not None else run / "diagnostics.png"
    fmt = _image_format(out, _IMAGE_EXTENSIONS)
    plt = _pyplot()
    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            ds = ds.load()
    except (OSError, ValueError) as exc:
        raise RunInputError(f"{path}: not readable as a netCDF dataset ({exc})") from None
    if "time" not in ds.coords or ds.sizes.get("time", 0) == 0:
        raise RunInputError(f"{path}: holds no time series")
    t = ds["time"].values
    dim = _run_dimension(run)
    depth = {3: "", 2: "/m", 1: "/m^2"}.get(dim, "")
    panels: list[tuple[str, list[tuple[str, np.ndarray]], bool]] = []
    energies = [(n.replace("_", " "), ds[n].values) for n in _ENERGIES if n in ds]
    if energies:
        panels.append((f"energy (J{depth})", energies, False))
    if "max_speed" in ds:
        panels.append(("max speed (m/s)", [("max |v| of the fluid", ds["max_speed"].values)], False))
    if "dt" in ds:
        panels.append(("dt (s)", [("time step", ds["dt"].values)], True))
    if "mass" in ds:
        m = ds["mass"].values.astype(float)
        panels.append(("m/m(0) - 1", [("mass change", m / m[0] - 1.0 if m[0] else m - m[0])], False))
    if not panels:
        raise RunInputError(f"{path}: none of the variables plot_diagnostics draws (energies, max_speed, dt, mass)")
    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(7.0, 1.9 * len(panels) + 0.6), dpi=dpi,
                             layout="constrained", squeeze=False)
    for ax, (ylabel, lines, log) in zip(axes[:, 0], panels):
        for label, values in lines:
            ax.plot(t, values, label=label)
        if log and np.all(np.concatenate([v for _, v in lines]) > 0):
            ax.set_yscale("log")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        if len(lines) > 1:
            ax.legend(fontsize=8)
    notes = []
    for name, what in (("leaked_particles", "leaked"), ("particles_outside", "outside the domain")):
        if name in ds and ds[name].values.max() > 0:
            count = int(ds[name].values.max())
            notes.append(f"up to {count} particle{'s' if count > 1 else ''} {what}")
    axes[-1, 0].set_xlabel("t (s)")
    fig.suptitle(f"{run.name}: diagnostics" + (f" ({'; '.join(notes)})" if notes else ""), fontsize=10)
    try:
        _save(fig, out, fmt)
    finally:
        plt.close(fig)
    return out


def _dimension(path: Path) -> int | None:
    import h5py

    try:
        with h5py.File(path, "r") as fh:
            return int(fh.attrs["dimension"])
    except (OSError, KeyError):
        return None


def _run_dimension(run: Path) -> int | None:
    try:
        return _dimension(snapshot_files(run)[0])
    except RunInputError:
        return None
