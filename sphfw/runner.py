"""The run loop: time stepping, output cadence, progress, diagnostics and the run folder."""
from __future__ import annotations

import contextlib
import json
import logging
import os
import platform
import shlex
import signal
import sys
import threading
import time as wallclock
from collections.abc import Iterator
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any, Self

from tqdm import tqdm

from . import __version__
from .checkpoint import (
    CHECKPOINT_FILE,
    RunBookkeeping,
    can_checkpoint,
    restore,
    write_checkpoint,
)
from .config import ResolvedConfig
from .errors import (
    RUN_LOG_NOTE,
    ConfigError,
    InstabilityError,
    OutputError,
    RunInterrupted,
    SphfwError,
)
from .health import Health
from .io import (
    remove_stale_temporaries,
    write_diagnostics,
    write_snapshot,
    write_text,
    write_xdmf,
)
from .particles import FLUID
from .probes import Probes
from .registry import get_registry
from .simulation import Simulation

log = logging.getLogger("sphfw")


@dataclass
class RunResult:
    outdir: Path
    steps: int
    time: float
    compile_seconds: float
    step_seconds: float
    """Wall time spent stepping, over every session of a resumed run."""
    particles: int
    snapshots: int
    health_warnings: str | None = None
    """The health checks that warned, counted in one line (``Health.summary_line``); None if none did."""

    @property
    def particle_steps_per_second(self) -> float:
        return self.particles * self.steps / self.step_seconds if self.step_seconds > 0 else 0.0


CORE_DISTRIBUTIONS = ("numpy", "numba", "llvmlite", "pydantic", "h5py", "h5netcdf", "xarray", "scipy", "PyYAML",
                      "click", "tqdm")


def package_versions(cfg: ResolvedConfig) -> dict[str, str]:
    """Python's version and that of sphfw, the libraries it computes and writes with, and the
    distribution of every plugin the config chose: what a run's results depend on."""
    versions = {"python": platform.python_version(), "sphfw": __version__}
    registry = get_registry()
    chosen = {info.package for plugin in cfg.plugins.values()
              if (info := registry.info_of(plugin.family, type(plugin))) is not None}
    for dist in [*CORE_DISTRIBUTIONS, *sorted(chosen - {"sphfw"})]:
        try:
            versions[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            versions[dist] = "not installed"
    return versions


def default_outdir(cfg: ResolvedConfig) -> Path:
    return Path(cfg.output.dir) if cfg.output.dir else Path("runs") / Path(cfg.source).stem


RUN_MARKER = ".sphfw-run"
"""The file that makes a folder a sphfw run folder: written first, holding sphfw's version. Only a
folder with it is ever moved aside or cleaned for a new run."""
RUN_FILES = ("config.yaml", "run.log", "diagnostics.nc", "particles.xdmf", CHECKPOINT_FILE, "failure_state.h5")
"""What a run writes at the top of its folder besides the marker and its snapshots."""
SNAPSHOT_FILES = ("snap_*.h5", ".*.tmp")
"""What a run writes in its ``snapshots`` folder (snapshots and unfinished writes)."""


def _refuse(outdir: Path, reason: str) -> ConfigError:
    return ConfigError(f"output folder {outdir} {reason}")


def _is_run_folder(outdir: Path) -> bool:
    return (outdir / RUN_MARKER).is_file()


def _holds_working_directory(outdir: Path) -> bool:
    cwd = Path.cwd().resolve()
    return outdir.resolve() == cwd or outdir.resolve() in cwd.parents


def _clean_run_folder(outdir: Path, config: Path | None) -> None:
    """Delete what an earlier run wrote in ``outdir`` (RUN_FILES, its snapshots, the marker), and
    nothing else: the folder and whatever a user put there stay."""
    written = [outdir / name for name in RUN_FILES] + [outdir / RUN_MARKER]
    written += [p for pattern in SNAPSHOT_FILES for p in (outdir / "snapshots").glob(pattern)]
    written += list(outdir.glob(".*.tmp"))
    if config is not None and any(p.exists() and p.resolve() == config.resolve() for p in written):
        raise _refuse(outdir, f"holds the config being run ({config}), which --overwrite would delete; copy it "
                              "elsewhere and run the copy")
    for path in written:
        if path.is_file() or path.is_symlink():
            path.unlink()
    with contextlib.suppress(OSError):  # only if empty: a user's files in it stay
        (outdir / "snapshots").rmdir()


def _keep_aside(outdir: Path) -> Path:
    """Rename an earlier run folder OUTDIR.previous-N (the first N free); returns the new name."""
    if _holds_working_directory(outdir):
        raise _refuse(outdir, "holds an earlier run and is (or holds) the working directory, which cannot be "
                              "renamed to keep that run; choose another -o, or pass --overwrite to replace it")
    k = 1
    while (outdir.parent / f"{outdir.name}.previous-{k}").exists():
        k += 1
    kept = outdir.parent / f"{outdir.name}.previous-{k}"
    os.replace(outdir, kept)
    return kept


def _mark(outdir: Path) -> None:
    (outdir / "snapshots").mkdir(parents=True, exist_ok=True)
    if not _is_run_folder(outdir):
        write_text(outdir / RUN_MARKER, f"sphfw {__version__}\n")


def prepare_outdir(outdir: Path, overwrite: bool = False, config: Path | None = None) -> Path | None:
    """Make ``outdir`` a run folder, its marker written first. An earlier run there is moved aside
    (OUTDIR.previous-N) or, with ``overwrite``, has its files deleted; the folder itself, the
    ``config`` being run and anything sphfw did not write are never deleted. A non-empty folder
    without the marker is refused (exit 2), never moved nor emptied: ``-o ~`` or ``-o .`` must not
    touch a home or working directory. Returns where the earlier run went, if it was moved.
    """
    kept = None
    try:
        if outdir.exists() and any(outdir.iterdir()):
            if not _is_run_folder(outdir):
                raise _refuse(outdir, f"is not empty and holds no sphfw run (no {RUN_MARKER} file); choose another -o "
                                      "(a run folder from before sphfw marked its runs: move or delete it yourself)")
            if overwrite:
                _clean_run_folder(outdir, config)
            else:
                kept = _keep_aside(outdir)
        _mark(outdir)
    except OSError as exc:
        raise _refuse(outdir, f"cannot be used: {exc.strerror or exc}") from None
    return kept


class _RunLogHandler(logging.FileHandler):
    """The run's ``run.log``. A failed write (the disk is full) is dropped instead of printing
    logging's traceback: the run reports the failure of its output files itself."""

    def handleError(self, record: logging.LogRecord) -> None:
        pass


def _attach_log(outdir: Path) -> logging.Handler:
    handler = _RunLogHandler(outdir / "run.log", encoding="utf-8")
    handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(message)s"))
    log.addHandler(handler)
    log.setLevel(logging.INFO)
    return handler


@contextlib.contextmanager
def _writing(path: Path, books: RunBookkeeping | None = None) -> Iterator[None]:
    """Turn a failed write into an OutputError naming the file, the reason and what is kept."""
    try:
        yield
    except OSError as exc:
        kept = ""
        if books is not None and books.snapshots:
            kept = f"; the {len(books.snapshots)} snapshots written before (to t = {books.snapshots[-1][0]:.6g} s) are intact"
        raise OutputError(f"cannot write {path}: {exc.strerror or exc}{kept}") from None


class _Output:
    """Snapshots, the XDMF index and the diagnostics of one run folder, and the next output time."""

    def __init__(self, outdir: Path, attrs: dict[str, Any], books: RunBookkeeping, probes: Probes,
                 probe_every: float, health: Health | None) -> None:
        self.outdir = outdir
        self.books = books
        self.attrs = attrs
        self.probes = probes
        self.probe_every = probe_every
        self.health = health

    def sample_probes(self, sim: Simulation) -> None:
        """Sample the probes if a probe time has come (at or after it: the steps do not land on them)."""
        if self.probes.probes and sim.state.time >= self.books.next_probe * (1 - 1e-9):
            self.books.probe_rows.append(self.probes.sample(sim))
            self.books.next_probe += self.probe_every

    def snapshot(self, state: Any, row: dict[str, Any]) -> None:
        """Write a snapshot, the XDMF index and the diagnostics; a state with non-finite values
        stops the run (exit 3) instead, whatever run.health.finite.action says."""
        if self.health is not None:
            self.health.check_snapshot(state)
        snapshots = self.books.snapshots
        name = f"snapshots/snap_{len(snapshots):05d}.h5"
        with _writing(self.outdir / name, self.books):
            write_snapshot(self.outdir / name, state.fields, state.time, state.step)
        snapshots.append((state.time, name))
        self.books.rows.append(row)
        with _writing(self.outdir / "particles.xdmf", self.books):
            write_xdmf(self.outdir / "particles.xdmf", snapshots, state.fields)
        self.flush()

    def flush(self) -> None:
        probes = self.probes.dataset(self.books.probe_rows) if self.books.probe_rows else None
        with _writing(self.outdir / "diagnostics.nc", self.books):
            write_diagnostics(self.outdir / "diagnostics.nc", self.books.rows, self.attrs, probes)


class _ProgressBar:
    """tqdm's bar on a terminal."""

    def __init__(self, time: float, t_end: float) -> None:
        self.bar = tqdm(total=t_end, initial=time, unit="s", file=sys.stderr, dynamic_ncols=True,
                        bar_format="{l_bar}{bar}| t={n:.4f}/{total:.4g} s [{elapsed}<{remaining}{postfix}]")

    def show(self, time: float, step: int, steps_per_second: float) -> None:
        self.bar.update(time - self.bar.n)
        self.bar.set_postfix_str(f"step {step}, {steps_per_second:.0f} steps/s", refresh=False)

    def close(self) -> None:
        self.bar.close()


class _ProgressLines:
    """Progress where stderr is no terminal (a log file, a pipe, a batch job): one line every
    ``every`` seconds of wall time and one at the end, instead of a bar's carriage returns."""

    every = 10.0
    """Wall-clock seconds between two lines."""

    def __init__(self, t_end: float, silent: bool = False) -> None:
        self.t_end, self.silent = t_end, silent
        self.last = wallclock.monotonic()
        self.line = ""

    def show(self, time: float, step: int, steps_per_second: float) -> None:
        self.line = f"sphfw: t = {time:.4g} of {self.t_end:.4g} s, step {step}, {steps_per_second:.0f} steps/s"
        if not self.silent and wallclock.monotonic() - self.last >= self.every:
            self.last = wallclock.monotonic()
            print(self.line, file=sys.stderr, flush=True)

    def close(self) -> None:
        if not self.silent and self.line:
            print(self.line, file=sys.stderr, flush=True)


def _progress(show: bool, time: float, t_end: float) -> _ProgressBar | _ProgressLines:
    if show and sys.stderr.isatty():
        return _ProgressBar(time, t_end)
    return _ProgressLines(t_end, silent=not show)


class _StopSignals:
    """SIGINT and SIGTERM ask the run to stop at its next checkpoint instead of at once (a second
    SIGINT interrupts at once). Only the main thread can take signals; elsewhere this does nothing."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self) -> None:
        self.received: int | None = None
        self.previous: dict[int, Any] = {}

    def __enter__(self) -> Self:
        if threading.current_thread() is threading.main_thread():
            self.previous = {s: signal.signal(s, self._handle) for s in self.SIGNALS}
        return self

    def _handle(self, signum: int, frame: Any) -> None:
        self.received = signum
        signal.signal(signal.SIGINT, signal.default_int_handler)

    def __exit__(self, *exc: object) -> None:
        for signum, handler in self.previous.items():
            signal.signal(signum, handler)


class _Checkpoints:
    """Writes a checkpoint at the first re-sort step once ``minutes`` of wall time have passed
    since the last one, or a signal asked the run to stop."""

    def __init__(self, path: Path, minutes: float | None, config_yaml: str) -> None:
        self.path = path
        self.seconds = None if minutes is None else 60.0 * minutes
        self.config_yaml = config_yaml
        self.last = wallclock.monotonic()

    def maybe_write(self, sim: Simulation, books: RunBookkeeping, stop_requested: bool) -> bool:
        """Write one if it is due and possible; whether one was written."""
        due = stop_requested or (self.seconds is not None and wallclock.monotonic() - self.last >= self.seconds)
        if not (due and can_checkpoint(sim)):
            return False
        with _writing(self.path, books):
            write_checkpoint(self.path, sim, books, self.config_yaml)
        self.last = wallclock.monotonic()
        log.info("checkpoint at step %d, t = %.6g s", sim.state.step, sim.state.time)
        return True


def run(cfg: ResolvedConfig, outdir: Path | None = None, progress: bool | None = None, resume: bool = False,
        handle_signals: bool = False, overwrite: bool = False) -> RunResult:
    """Run a resolved config to its end time, writing the run folder of the public contract.

    ``resume`` continues the run in ``outdir`` from its checkpoint; ``handle_signals`` makes SIGINT
    and SIGTERM, from the first moment on, write a checkpoint at the first step it can and stop
    (``RunInterrupted``) instead of killing the run; ``overwrite`` deletes an earlier run's files
    in ``outdir`` instead of keeping it aside.
    """
    outdir = Path(outdir) if outdir is not None else default_outdir(cfg)
    with _StopSignals() if handle_signals else contextlib.nullcontext() as signals:
        t0 = wallclock.perf_counter()
        sim = Simulation.from_config(cfg)  # before touching the folder: a failure here loses nothing
        probes = Probes.of(cfg.output, sim.boundary, sim.state.fields, cfg.source)
        books = restore(outdir / CHECKPOINT_FILE, sim, cfg.to_yaml()) if resume else None
        compile_seconds = wallclock.perf_counter() - t0
        source = Path(cfg.source)
        if resume:
            _mark(outdir)  # a run of an older sphfw has no marker yet
        kept = None if resume else prepare_outdir(outdir, overwrite, source if source.is_file() else None)
        handler = _attach_log(outdir)
        try:
            if kept is not None:
                log.info("the earlier run in %s was kept as %s", outdir, kept)
                print(f"sphfw: the earlier run in {outdir} was kept as {kept}", file=sys.stderr)
            if books is not None:
                log.info("resumed from the checkpoint at step %d, t = %.6g s", sim.state.step, sim.state.time)
                for path in remove_stale_temporaries(outdir):
                    log.info("removed %s, left by a write the stopped run did not finish", path)
            with _writing(outdir / "config.yaml"):
                write_text(outdir / "config.yaml", cfg.to_yaml())
            return _run(sim, outdir, cfg.run.progress if progress is None else progress, compile_seconds, books,
                        probes, signals)
        except RunInterrupted:
            raise  # logged where it was raised
        except KeyboardInterrupt:
            log.info("interrupted at step %d, t = %.6g s, by a second Ctrl-C: no checkpoint written",
                     sim.state.step, sim.state.time)
            raise
        except OutputError as exc:
            raise OutputError(f"{exc}; {_after_output_error(cfg, outdir)}") from None
        except SphfwError as exc:
            log.error("run stopped: %s", exc)
            raise
        except Exception as exc:
            log.exception("run failed")
            exc.add_note(f"{RUN_LOG_NOTE}{outdir / 'run.log'}")
            raise
        finally:
            log.removeHandler(handler)
            handler.close()


def resume_command(cfg: ResolvedConfig, outdir: Path) -> str:
    """The command that continues this run from its checkpoint, with the run's --set overrides."""
    sets = "".join(f" --set {shlex.quote(item)}" for item in cfg.overrides)
    return f"sphfw run {shlex.quote(cfg.source)}{sets} --resume {shlex.quote(str(outdir))}"


def _after_output_error(cfg: ResolvedConfig, outdir: Path) -> str:
    """What to do after a failed write: resume from the checkpoint, if the run wrote one."""
    if (outdir / CHECKPOINT_FILE).is_file():
        return f"free space and continue from the last checkpoint with: {resume_command(cfg, outdir)}"
    return "no checkpoint was written yet (run.checkpoint_minutes); free space and run again"


def _run(sim: Simulation, outdir: Path, show_progress: bool, compile_seconds: float, books: RunBookkeeping | None,
         probes: Probes, signals: _StopSignals | None) -> RunResult:
    cfg, state, ctx = sim.cfg, sim.state, sim.ctx
    log.info("sphfw %s: %d particles (%d fluid), dimension %d, h = %.4g m, c0 = %.4g m/s",
             __version__, state.n, int((state.fields["kind"] == FLUID).sum()), ctx.dimension, ctx.h, ctx.sound_speed)
    log.info("compiled passes: %s", sim.evaluate.scheme.path)
    log.info("set-up and compilation took %.2f s", compile_seconds)
    for name, params in sim.evaluate.params.items():
        log.info("run-time parameters %s: %s", name, params)
    versions = package_versions(cfg)
    log.info("versions: %s", ", ".join(f"{k} {v}" for k, v in versions.items()))
    attrs = {"sphfw_version": __version__, "versions": json.dumps(versions), "config": cfg.to_yaml(),
             "compile_seconds": compile_seconds}
    t_end, every = cfg.run.t_end, cfg.output.every
    output = _Output(outdir, attrs, books or RunBookkeeping([], [], every), probes, cfg.output.probe_every or every,
                     sim.health)
    with _failure_dumped(outdir, state, output.books):  # whatever went unstable: the start, a step, the end
        if books is None:
            probes.warn_near_walls(sim)
            output.sample_probes(sim)
            output.snapshot(state, sim.diagnostics(0.0))
        checkpoints = _Checkpoints(outdir / CHECKPOINT_FILE, cfg.run.checkpoint_minutes, cfg.to_yaml())
        max_steps = cfg.run.max_steps or sys.maxsize
        start = wallclock.perf_counter() - output.books.wall_seconds
        bar = _progress(show_progress, state.time, t_end)
        try:
            while state.time < t_end * (1 - 1e-12) and state.step < max_steps:
                sim.advance(min(t_end, output.books.next_output))  # land on output times exactly
                if state.step % 50 == 0:
                    bar.show(state.time, state.step, state.step / (wallclock.perf_counter() - start))
                output.sample_probes(sim)
                if state.time >= output.books.next_output * (1 - 1e-9):
                    output.snapshot(state, sim.diagnostics(wallclock.perf_counter() - start))
                    output.books.next_output += every
                output.books.wall_seconds = wallclock.perf_counter() - start
                stop = signals is not None and signals.received is not None
                if checkpoints.maybe_write(sim, output.books, stop) and stop:
                    assert signals is not None and signals.received is not None
                    raise _interrupted(signals.received, sim, outdir)
            bar.show(state.time, state.step, state.step / (wallclock.perf_counter() - start))
        finally:
            bar.close()
            # diagnostics so far are kept whatever stopped the run; if their write fails too, the
            # first error is the one to report
            with contextlib.suppress(OutputError) if sys.exc_info()[0] is not None else contextlib.nullcontext():
                output.flush()
        step_seconds = wallclock.perf_counter() - start
        if sim.health is not None:
            sim.health.summary()
        if output.books.snapshots[-1][0] < state.time:
            output.snapshot(state, sim.diagnostics(step_seconds))
    result = RunResult(outdir, state.step, state.time, compile_seconds, step_seconds, state.n,
                       len(output.books.snapshots), sim.health.summary_line() if sim.health is not None else None)
    log.info("finished: %d steps to t = %.6g s in %.2f s (%.3g particle-steps/s), %d snapshots",
             result.steps, result.time, step_seconds, result.particle_steps_per_second, result.snapshots)
    return result


@contextlib.contextmanager
def _failure_dumped(outdir: Path, state: Any, books: RunBookkeeping) -> Iterator[None]:
    """On an InstabilityError, the state at which the run went unstable in ``failure_state.h5``."""
    try:
        yield
    except InstabilityError:
        with _writing(outdir / "failure_state.h5", books):
            write_snapshot(outdir / "failure_state.h5", state.fields, state.time, state.step)
        raise


def _interrupted(signum: int, sim: Simulation, outdir: Path) -> RunInterrupted:
    name = signal.Signals(signum).name
    log.info("interrupted by %s: stopped after the checkpoint at step %d, t = %.6g s", name, sim.state.step,
             sim.state.time)
    return RunInterrupted(f"interrupted by {name} at step {sim.state.step}, t = {sim.state.time:.6g} s; the checkpoint "
                          f"{outdir / CHECKPOINT_FILE} is written; continue with: {resume_command(sim.cfg, outdir)}",
                          signum)
