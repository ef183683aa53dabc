"""Parameter studies: one base config, axes over dotted keys, every point run in its own process.

One module because the study file's schema, the grid of points, the worker pool and the report
are one command's pipeline, and no other module uses a part of it.

A study file names a base config (relative to the study file), overrides for every point, and
axes: each a dotted key (``scene.dx``, ``physics.kernel.name``, ``physics.viscosity.alpha``) with
its list of values, or a name without a dot whose values are mappings of dotted keys, for
settings that change together (a resolution and the box lengths that must stay multiples of
it). The points are the grid product of the axes, or, with ``combine: zip``, the
axes taken in step. Each point runs as ``sphfw.run`` in a worker process of its own, a fresh one per point (numba's
compiled-code cache is on disk and shared, so a numeric parameter compiles once, and the peak
memory is the point's own); several run at once, up to the cores available, each with its share
of numba's threads.

Every point records its cost (``COST``: wall, compile and stepping seconds, steps, particles,
particle-steps per second, end time, peak memory) and the study's ``metrics``, plugins of the ``metric``
family (an error against the scene's reference, a conservation error), each a name or a mapping
of ``name`` and parameters. The results are one xarray Dataset, dims = the axes (and
``repeat``), one variable per cost figure and metric plus ``status`` (``ok``, ``unstable``,
``failed``) and ``message``; it is rewritten atomically to
``study.nc`` in the study folder as each point finishes, so a killed study keeps what finished
and, run again, runs only the missing points. A point that fails is recorded with its message and
does not stop the others.
"""
from __future__ import annotations

import itertools
import multiprocessing
import os
import time as wallclock
from collections.abc import Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import yaml
from pydantic import Field, ValidationError

from .config import Strict, read_yaml
from .errors import ConfigError
from .io import atomic_path, netcdf_bytes, write_bytes
from .validation_messages import format_validation_error

COST = ("wall_seconds", "compile_seconds", "step_seconds", "steps", "particles", "particle_steps_per_second", "end_time",
        "threads", "peak_memory_mb")
"""What every point records of its cost (seconds of the whole run in its worker, of set-up and
compilation, of stepping; the numba threads it ran on; the worker process's peak resident
memory, in MiB)."""
STATUSES = ("ok", "unstable", "failed")


class StudySpec(Strict):
    """A study file."""

    base: str = Field(description="the config every point starts from, relative to the study file")
    set: list[str] = Field(default_factory=list, description="overrides (dotted.key=value) applied to every point")
    axes: dict[str, list[Any]] = Field(min_length=1, description="dotted key -> the values it takes; or a name "
                                       "without a dot -> mappings of dotted keys set together")
    combine: Literal["grid", "zip"] = Field("grid", description="grid: every combination; zip: the axes in step")
    repeats: int = Field(1, ge=1, le=100, description="runs of each point (timing noise)")
    workers: int | None = Field(None, ge=1, description="points run at once; default the cores available")
    metrics: list[str | dict[str, Any]] = Field(default_factory=list, description="metric plugins to record "
                                                "(a name, or name, parameters and an optional label naming "
                                                "its variable), besides the cost")

    def metric_sections(self, source: str) -> dict[str, dict[str, Any]]:
        """Each metric's resolved section by its variable's name: its ``label`` if given (the same
        metric recorded with other parameters), else its name (checked: installed, valid
        parameters, unique)."""
        from .config import plugin_from_section
        from .registry import get_registry

        sections: dict[str, dict[str, Any]] = {}
        for k, section in enumerate(self.metrics):
            label = section.get("label") if isinstance(section, dict) else None
            if isinstance(section, dict):
                section = {key: value for key, value in section.items() if key != "label"}
            _, resolved = plugin_from_section(get_registry(), "metric", section, source, ("metrics", k))
            variable = str(label or resolved["name"])
            if variable in sections or variable in COST or variable in ("status", "message"):
                raise ConfigError(f"{source}: metrics.{k}: {variable!r} is recorded already; give this one a label")
            sections[variable] = resolved
        return sections


@dataclass(frozen=True)
class Point:
    """One run of the study: its position on the axes and its overrides."""

    index: tuple[int, ...]
    """Indices into the axes' values (and the repeat, last)."""
    overrides: tuple[str, ...]

    @property
    def name(self) -> str:
        return "point_" + "_".join(str(k) for k in self.index)


def load_study(path: Path) -> StudySpec:
    data = read_yaml(path)
    try:
        spec = StudySpec.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(format_validation_error(exc, StudySpec, (), str(path))) from None
    lengths = {key: len(values) for key, values in spec.axes.items()}
    for key, n in lengths.items():
        if n == 0:
            raise ConfigError(f"{path}: axes.{key}: needs at least one value")
        if _is_named(key):
            for k, value in enumerate(spec.axes[key]):
                if not isinstance(value, dict) or not value or not all(isinstance(d, str) and "." in d for d in value):
                    raise ConfigError(f"{path}: axes.{key}.{k}: an axis named without a dot takes mappings of "
                                      "dotted keys to values (e.g. {scene.dx: 0.01, scene.fluid.1.dx: 0.08})")
    if spec.combine == "zip" and len(set(lengths.values())) > 1:
        raise ConfigError(f"{path}: axes: combine: zip needs axes of one length, got {lengths}")
    spec.metric_sections(str(path))
    return spec


def points(spec: StudySpec) -> list[Point]:
    keys = list(spec.axes)
    if spec.combine == "grid":
        positions = list(itertools.product(*(range(len(spec.axes[k])) for k in keys)))
    else:
        positions = [(k,) * len(keys) for k in range(len(spec.axes[keys[0]]))]
    result = []
    for position in positions:
        overrides = [override for key, k in zip(keys, position) for override in _overrides(key, spec.axes[key][k])]
        for repeat in range(spec.repeats):
            result.append(Point((*position, repeat), (*spec.set, *overrides)))
    return result


def _is_named(key: str) -> bool:
    """An axis named without a dot sets several dotted keys at each of its values."""
    return "." not in key


def _overrides(key: str, value: Any) -> list[str]:
    settings = value if _is_named(key) else {key: value}
    return [f"{dotted}={_yaml_text(v)}" for dotted, v in settings.items()]


def _yaml_text(value: Any) -> str:
    """A value as one line of flow YAML (what ``--set`` parses back)."""
    return yaml.safe_dump(value, default_flow_style=True).strip().removesuffix("...").strip()


def run_point(config: str, overrides: tuple[str, ...], outdir: str, metrics: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """Run one point (in a worker process): its cost, metrics, status and message."""
    from .api import open_run
    from .config import load_config, plugin_from_section
    from .errors import InstabilityError, SphfwError
    from .registry import get_registry
    from .runner import run

    start = wallclock.perf_counter()

    def stopped(status: str, message: str) -> dict[str, Any]:
        return {"status": status, "message": message, "wall_seconds": wallclock.perf_counter() - start,
                "peak_memory_mb": _peak_memory_mb()}

    try:
        cfg = load_config(config, list(overrides) + ["run.progress=false"])
        result = run(cfg, Path(outdir), progress=False)
        measured = {name: plugin_from_section(get_registry(), "metric", section, config, ("metrics", name))[0]
                    .measure(open_run(outdir), cfg) for name, section in metrics.items()}  # type: ignore[attr-defined]
    except InstabilityError as exc:
        return stopped("unstable", str(exc))
    except SphfwError as exc:
        return stopped("failed", str(exc))
    # a bug at one point must not take the study down
    except Exception as exc:  # noqa: BLE001
        return stopped("failed", f"internal error: {type(exc).__name__}: {exc}")
    import numba

    return {
        "status": "ok", "message": "", "threads": numba.get_num_threads(), "peak_memory_mb": _peak_memory_mb(),
        "wall_seconds": wallclock.perf_counter() - start, "compile_seconds": result.compile_seconds,
        "step_seconds": result.step_seconds, "steps": result.steps, "particles": result.particles,
        "particle_steps_per_second": result.particle_steps_per_second, "end_time": result.time, **measured,
    }


def _peak_memory_mb() -> float:
    """This process's peak resident memory (MiB; ``ru_maxrss`` is KiB on Linux, bytes on macOS)."""
    import resource
    import sys

    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak / 2**20 if sys.platform == "darwin" else peak / 2**10


def _share_threads(threads: int) -> None:
    """Worker initialiser: this worker's share of numba's threads. (numba is imported by the
    time it runs, with the unpickling of this function's module, so the environment variable
    would come too late.) Two workers of two threads each on two cores run several times slower
    than one after the other: numba's idle threads spin."""
    import numba

    numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))


class Results:
    """The study's dataset, kept in memory and rewritten to ``study.nc`` after every point."""

    def __init__(self, spec: StudySpec, path: Path, metrics: list[str]) -> None:
        self.path = path
        self.shape = (*(len(v) for v in spec.axes.values()), spec.repeats)
        self.dims = (*spec.axes, "repeat")
        self.coords = {key: _coordinate([next(iter(v.values())) for v in values] if _is_named(key) else values)
                       for key, values in spec.axes.items()}
        self.coords["repeat"] = np.arange(spec.repeats)
        self.values: dict[str, np.ndarray] = {name: np.full(self.shape, np.nan) for name in (*COST, *metrics)}
        self.values["status"] = np.full(self.shape, "", dtype=object)
        self.values["message"] = np.full(self.shape, "", dtype=object)
        self._resume()

    def _resume(self) -> None:
        if not self.path.exists():
            return
        import xarray as xr

        with xr.open_dataset(self.path, engine="h5netcdf") as old:
            if old["status"].shape != self.shape or tuple(old["status"].dims) != self.dims:
                raise ConfigError(f"{self.path} holds another study (dims {dict(old.sizes)}); choose another -o")
            for name in self.values:
                if name in old:  # a metric added since: recorded for the points that run now
                    self.values[name][...] = old[name].values

    def done(self, point: Point) -> bool:
        return self.values["status"][point.index] in STATUSES

    def record(self, point: Point, outcome: dict[str, Any]) -> None:
        for name, value in outcome.items():
            self.values[name][point.index] = value
        self.write()

    def dataset(self) -> Any:
        import xarray as xr

        variables = {name: (self.dims, values.astype(str) if values.dtype == object else values)
                     for name, values in self.values.items()}
        return xr.Dataset(variables, coords=self.coords)

    def write(self) -> None:
        write_bytes(self.path, netcdf_bytes(self.dataset()))


def _coordinate(values: list[Any]) -> np.ndarray:
    """Axis values as a coordinate: numbers as numbers, anything else as its YAML text (a named
    axis is labelled by the value of its first key)."""
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return np.asarray(values, dtype=float)
    return np.asarray([v if isinstance(v, str) else _yaml_text(v) for v in values])


def default_study_dir(path: Path) -> Path:
    return Path("runs") / "studies" / path.stem


def run_study(path: Path, outdir: Path | None = None, workers: int | None = None,
              echo: Any = print, scheduler: str | None = None) -> Any:
    """Run the points of a study file not yet in its dataset; return the dataset. ``scheduler``
    is the address of a Dask distributed scheduler (``tcp://host:port``, or ``dask://host:port``)
    to run the points on instead of local worker processes."""
    spec = load_study(path)
    outdir = (outdir or default_study_dir(path)).resolve()
    base = str((path.parent / spec.base).resolve())
    metrics = spec.metric_sections(str(path))
    results = Results(spec, outdir / "study.nc", list(metrics))
    todo = [p for p in points(spec) if not results.done(p)]
    tasks = [(base, p.overrides, str(outdir / p.name), metrics) for p in todo]
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    processes = max(1, min(workers or spec.workers or cores, len(tasks) or 1))
    where = f"on {scheduler}" if scheduler else f"{processes} at a time"
    echo(f"sphfw study: {len(todo)} of {results.values['status'].size} points to run, {where}")
    if not tasks:
        return results.dataset()
    outcomes = _on_dask(scheduler, tasks) if scheduler else _locally(tasks, processes, max(1, cores // processes))
    for k, outcome in outcomes:
        point = todo[k]
        results.record(point, outcome)
        echo(f"sphfw study: {point.name} {outcome['status']} ({outcome['wall_seconds']:.1f} s)"
             + (f": {outcome['message']}" if outcome["message"] else ""))
    return results.dataset()


def _locally(tasks: list[tuple[Any, ...]], processes: int, threads: int) -> Iterator[tuple[int, dict[str, Any]]]:
    """(task index, outcome) as the points finish in local worker processes."""
    context = multiprocessing.get_context("spawn")  # fresh interpreters: numba's threads set per worker
    with ProcessPoolExecutor(processes, mp_context=context, initializer=_share_threads, initargs=(threads,),
                             max_tasks_per_child=1) as pool:  # a process per point: its own peak memory
        running: dict[Future[dict[str, Any]], int] = {pool.submit(run_point, *task): k for k, task in enumerate(tasks)}
        while running:
            finished, _ = wait(running, return_when=FIRST_COMPLETED)
            for future in finished:
                yield running.pop(future), future.result()


def _on_dask(address: str, tasks: list[tuple[Any, ...]]) -> Iterator[tuple[int, dict[str, Any]]]:
    """(task index, outcome) as the points finish on a Dask distributed cluster (its workers
    must see the study folder and the configs at the same paths; a worker runs many points, so
    ``peak_memory_mb`` is its peak so far, an upper bound on the point's)."""
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise ConfigError("--scheduler needs Dask distributed: pip install 'sphfw[dask]'") from None
    address = "tcp://" + address.removeprefix("dask://") if address.startswith("dask://") else address
    try:
        client = Client(address, timeout=10)
    except OSError as exc:
        raise ConfigError(f"--scheduler {address}: cannot reach the Dask scheduler: {exc}") from None
    with client:
        futures = {client.submit(run_point, *task, pure=False): k for k, task in enumerate(tasks)}
        for future in as_completed(futures):
            yield futures[future], future.result()


def pareto_front(cost: np.ndarray, error: np.ndarray) -> np.ndarray:
    """Mask of the points no other point beats on both cost and error (lower is better)."""
    order = np.lexsort((error, cost))
    front = np.zeros(len(cost), dtype=bool)
    best = np.inf
    for k in order:
        if error[k] < best:
            front[k] = True
            best = error[k]
    return front


def report(outdir: Path, error: str | None = None, cost: str = "wall_seconds") -> tuple[Path, Path]:
    """Error against cost of a study's finished points, the Pareto front marked: ``report.png``
    and a Markdown table ``report.md`` (every ok point, cheapest first) in the study folder."""
    import xarray as xr

    path = outdir / "study.nc"
    if not path.exists():
        raise ConfigError(f"{outdir}: no study.nc (run the study first)")
    with xr.open_dataset(path, engine="h5netcdf") as data:
        data = data.load()
    metrics = [name for name in data.data_vars if name not in (*COST, "status", "message")]
    error = error or (metrics[0] if metrics else None)
    if error not in data or cost not in data:
        raise ConfigError(f"{path}: no metric {error!r} or cost {cost!r} to report; recorded: {', '.join(data.data_vars)}")
    table = data[[error, cost, "status"]].to_dataframe().reset_index()
    table = table[table["status"] == "ok"].drop(columns="status")
    table[error] = table[error].abs()
    table["pareto"] = pareto_front(table[cost].to_numpy(), table[error].to_numpy())
    table = table.sort_values(cost)
    markdown = outdir / "report.md"
    with atomic_path(markdown) as tmp:
        tmp.write_text(_cheapest(table, error, cost) + "\n" + _markdown(table), encoding="utf-8")
    figure = outdir / "report.png"
    _plot(table, error, cost, figure)
    return figure, markdown


THRESHOLDS = (0.10, 0.03, 0.01)
"""Error levels the report names the cheapest point for."""


def _cheapest(table: Any, error: str, cost: str) -> str:
    """The cheapest point whose |error| is at most each of ``THRESHOLDS``, as a Markdown table."""
    axes = [c for c in table.columns if c not in (error, cost, "pareto", "repeat")]
    lines = [f"| \\|{error}\\| at most | cheapest point | {error} | {cost} |", "|---|---|---|---|"]
    for threshold in THRESHOLDS:
        reached = table[table[error] <= threshold]
        if reached.empty:
            lines.append(f"| {threshold:.0%} | none reaches it | | |")
            continue
        row = reached.loc[reached[cost].idxmin()]
        point = ", ".join(f"{a} = {row[a]}" for a in axes)
        lines.append(f"| {threshold:.0%} | {point} | {row[error]:.4g} | {row[cost]:.4g} |")
    return "\n".join(lines) + "\n"


def _markdown(table: Any) -> str:
    columns = list(table.columns)
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    for row in table.itertuples(index=False):
        lines.append("| " + " | ".join(f"{v:.4g}" if isinstance(v, float) else str(v) for v in row) + " |")
    return "\n".join(lines) + "\n"


def _plot(table: Any, error: str, cost: str, figure: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    axes = [c for c in table.columns if c not in (error, cost, "pareto", "repeat")]
    short = {a: _short_labels(list(table[a].unique())) for a in axes}
    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    ax.loglog(table[cost], table[error], "o", color="0.6", label="points")
    front = table[table["pareto"]]
    ax.loglog(front[cost], front[error], "o-", color="C3", label="Pareto front")
    for row in front.to_dict("records"):
        label = ", ".join(short[a][row[a]] for a in axes)
        ax.annotate(label, (row[cost], row[error]), fontsize=6, xytext=(4, 2), textcoords="offset points",
                    annotation_clip=False)
    ax.set_xlabel(cost)
    ax.set_ylabel(f"|{error}|")
    ax.set_title(" · ".join(axes), fontsize=7)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    fig.subplots_adjust(left=0.11, right=0.72, bottom=0.11, top=0.93)  # room on the right for the labels
    with atomic_path(figure) as tmp:
        fig.savefig(tmp, format="png", dpi=120)
    plt.close(fig)


def _short_labels(values: list[Any]) -> dict[Any, str]:
    """Short names of an axis's values for the plot: a plugin section by its name, with the
    parameters that tell it apart from the axis's other sections of that name."""
    sections = {v: yaml.safe_load(v) if isinstance(v, str) and v.startswith("{") else v for v in values}
    labels = {}
    for value, section in sections.items():
        if not isinstance(section, dict):
            labels[value] = f"{value:g}" if isinstance(value, float) else str(value)
            continue
        name = section.get("name", "")
        twins = [s for v, s in sections.items() if v != value and isinstance(s, dict) and s.get("name", "") == name]
        differing = [f"{k}={section[k]}" for k in section if k != "name" and any(t.get(k) != section[k] for t in twins)]
        labels[value] = " ".join([str(name), *differing]).strip()
    return labels


def stability_map(data: Any, axis: str) -> Any:
    """Where a study's runs stop being stable along ``axis`` (a numeric axis: a Courant number,
    a Mach number), for every combination of its other axes: one row each, with the largest
    value of ``axis`` below which every point is ``ok`` (``largest_stable``; NaN when the first
    already is not), the value after it (``first_unstable``; NaN when all are ok), the check
    that stopped that point (``stopped_by``) and whether any larger value ran ``ok`` again
    (``stable_again``: the limit is not a sharp threshold there). Repeats count as one point that
    is ok only if all are."""
    import pandas as pd

    if axis not in data.dims or data[axis].dtype.kind not in "fi":
        numeric = [d for d in data.dims if d != "repeat" and data[d].dtype.kind in "fi"]
        raise ConfigError(f"no numeric axis {axis!r} in the study; its numeric axes: {', '.join(numeric) or 'none'}")
    data = data.sortby(axis)
    ok = (data["status"] == "ok").all("repeat")
    values = data[axis].values
    others = [d for d in ok.dims if d != axis]
    rows = []
    for position in itertools.product(*(range(ok.sizes[d]) for d in others)):
        selected = dict(zip(others, position))
        line = ok.isel(selected).transpose(axis).values
        first_bad = int(np.argmin(line)) if not line.all() else len(line)
        stopped_by = ""
        if first_bad < len(line):
            messages = data["message"].isel(selected).isel({axis: first_bad}).values.ravel()
            stopped_by = _stopping_check(next((m for m in messages if m), ""))
        rows.append({**{d: data[d].values[k] for d, k in selected.items()},
                     "largest_stable": values[first_bad - 1] if first_bad > 0 else np.nan,
                     "first_unstable": values[first_bad] if first_bad < len(line) else np.nan,
                     "stopped_by": stopped_by, "stable_again": bool(line[first_bad + 1:].any())})
    return pd.DataFrame(rows)


def _stopping_check(message: str) -> str:
    """The health check an instability message names (``check 'mach' failed ...``), else the
    message's start."""
    if message.startswith("check '"):
        return message.split("'")[1]
    return message[:40]


def map_report(outdir: Path, axis: str) -> tuple[Path, Path]:
    """``stability_map`` of a study's dataset as a Markdown table ``stability.md`` and a figure
    ``stability.png`` (each combination's points along ``axis``: ok or not) in the study folder."""
    import xarray as xr

    path = outdir / "study.nc"
    if not path.exists():
        raise ConfigError(f"{outdir}: no study.nc (run the study first)")
    with xr.open_dataset(path, engine="h5netcdf") as data:
        data = data.load()
    table = stability_map(data, axis)
    data = data.sortby(axis)  # the figure's columns in the order of the table's values
    markdown = outdir / "stability.md"
    with atomic_path(markdown) as tmp:
        tmp.write_text(map_markdown(table), encoding="utf-8")
    figure = outdir / "stability.png"
    _plot_map(data, axis, table, figure)
    return figure, markdown


def map_markdown(table: Any) -> str:
    """A stability map as a Markdown table, plugin sections by their short labels."""
    axes = [c for c in table.columns if c not in ("largest_stable", "first_unstable", "stopped_by", "stable_again")]
    short = {a: _short_labels(list(table[a].unique())) for a in axes}
    lines = ["| " + " | ".join([*axes, "largest stable", "first unstable", "stopped by"]) + " |",
             "|" + "---|" * (len(axes) + 3)]
    for row in table.to_dict("records"):
        largest = "none" if np.isnan(row["largest_stable"]) else f"{row['largest_stable']:g}"
        first = "none (all ok)" if np.isnan(row["first_unstable"]) else f"{row['first_unstable']:g}"
        if row["stable_again"]:
            first += " (ok again above)"
        cells = [short[a][row[a]] for a in axes] + [largest, first, row["stopped_by"]]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _plot_map(data: Any, axis: str, table: Any, figure: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap

    others = [d for d in data["status"].dims if d not in (axis, "repeat")]
    ok = (data["status"] == "ok").all("repeat").transpose(*others, axis).values.reshape(-1, data.sizes[axis])
    short = {d: _short_labels(list(data[d].values)) for d in others}
    labels = [", ".join(short[d][row[d]] for d in others) for row in table.to_dict("records")]
    fig, ax = plt.subplots(figsize=(7.5, 0.9 + 0.22 * len(labels)))
    ax.imshow(ok, cmap=ListedColormap(["#d7301f", "#4daf4a"]), vmin=0, vmax=1, aspect="auto", interpolation="none")
    ax.set_xticks(range(data.sizes[axis]), [f"{v:g}" for v in data[axis].values], fontsize=7)
    ax.set_yticks(range(len(labels)), labels, fontsize=7)
    ax.set_xlabel(f"{axis} (green: ran to the end; red: stopped)")
    fig.tight_layout()
    with atomic_path(figure) as tmp:
        fig.savefig(tmp, format="png", dpi=120)
    plt.close(fig)
