"""The ``sphfw`` command line: run, study, validate, plugins, schema.

Exit codes (DESIGN.md public contract): 0 success, 2 config or usage error, 3 numerically
unstable run, 1 any other failure. Errors print one message on stderr, never a traceback.
"""
from __future__ import annotations

import contextlib
import functools
import json
import os
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import click

from .errors import RUN_LOG_NOTE, SphfwError


def _reported(func: Callable[..., Any]) -> Callable[..., Any]:
    """Turn sphfw errors into a message and the contract's exit code."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return func(*args, **kwargs)
        except SphfwError as exc:
            click.echo(f"sphfw: error: {exc}", err=True)
            sys.exit(exc.exit_code)
        except click.ClickException:
            raise  # a usage error: the group prints it and exits 2
        except KeyboardInterrupt:
            click.echo("sphfw: interrupted: the snapshots written so far are kept, and the run's last "
                       "checkpoint if it wrote one", err=True)
            sys.exit(130)
        except Exception as exc:  # a bug, not bad input: one line here, the traceback in run.log if a run wrote one
            if os.environ.get("SPHFW_TRACEBACK"):
                raise
            logged = [note[len(RUN_LOG_NOTE):] for note in getattr(exc, "__notes__", []) if note.startswith(RUN_LOG_NOTE)]
            where = f"the traceback is in {logged[0]}; " if logged else ""
            click.echo(f"sphfw: internal error: {type(exc).__name__}: {exc} ({where}SPHFW_TRACEBACK=1 prints it)",
                       err=True)
            sys.exit(1)

    return wrapper


class _Group(click.Group):
    def main(self, *args: Any, **kwargs: Any) -> Any:
        try:
            return super().main(*args, standalone_mode=False, **kwargs)
        except click.exceptions.Exit as exc:
            sys.exit(exc.exit_code)
        except click.ClickException as exc:  # usage errors exit 2 as the contract says
            exc.show()
            sys.exit(2)
        except click.exceptions.Abort:
            click.echo("sphfw: aborted", err=True)
            sys.exit(130)


@click.group(cls=_Group)
@click.version_option(package_name="sphfw")
def main() -> None:
    """sphfw: Smoothed Particle Hydrodynamics from one YAML file."""


overrides_option = click.option(
    "--set", "overrides", multiple=True, metavar="KEY=VALUE", help="override a config value, e.g. --set physics.eos.c0=40"
)
max_particles_option = click.option(
    "--max-particles", type=click.IntRange(min=1), metavar="N",
    help="the most particles a config may ask for (default $SPHFW_MAX_PARTICLES or 10^7; a config's "
         "scene.max_particles can lower it, never raise it)")


@contextlib.contextmanager
def _particle_limit(max_particles: int | None) -> Iterator[None]:
    """SPHFW_MAX_PARTICLES set to ``--max-particles`` for the command (restored after it: the
    command may run inside a longer process, a test or a notebook)."""
    if max_particles is None:
        yield
        return
    # imported here, not at start-up: the command reads the config next, which imports it anyway
    from .scene.limits import PARTICLE_LIMIT_VARIABLE

    before = os.environ.get(PARTICLE_LIMIT_VARIABLE)
    os.environ[PARTICLE_LIMIT_VARIABLE] = str(max_particles)
    try:
        yield
    finally:
        if before is None:
            del os.environ[PARTICLE_LIMIT_VARIABLE]
        else:
            os.environ[PARTICLE_LIMIT_VARIABLE] = before


allow_import_option = click.option(
    "--allow-import", is_flag=True,
    help="let the config name plugins by import path (module:Class), importing that code; only for configs you trust"
)


@main.command()
@click.argument("config", type=click.Path(dir_okay=False, path_type=Path))
@click.option("-o", "--outdir", type=click.Path(file_okay=False, path_type=Path), help="output folder")
@overrides_option
@click.option("--progress/--no-progress", default=None, help="show the progress bar (default: run.progress)")
@click.option("--resume", type=click.Path(file_okay=False, path_type=Path), metavar="OUTDIR",
              help="continue the stopped run in OUTDIR from its checkpoint, bit for bit as if it had not stopped")
@click.option("--overwrite", is_flag=True,
              help="replace an earlier run in the output folder (default: it is kept, renamed OUTDIR.previous-N)")
@allow_import_option
@max_particles_option
@_reported
def run(config: Path, outdir: Path | None, overrides: tuple[str, ...], progress: bool | None,
        resume: Path | None, overwrite: bool, allow_import: bool, max_particles: int | None) -> None:
    """Run the scene described by CONFIG.

    SIGINT (Ctrl-C) or SIGTERM writes a checkpoint within 20 steps and stops; a second Ctrl-C
    stops at once.
    """
    from .config import load_config
    from .runner import run as run_config

    if resume is not None and outdir is not None and outdir != resume:
        raise click.UsageError("--resume OUTDIR continues the run in OUTDIR; leave out -o or give the same folder")
    if resume is not None and overwrite:
        raise click.UsageError("--resume continues the run in OUTDIR; --overwrite would delete it")
    with _particle_limit(max_particles):
        cfg = load_config(config, list(overrides), allow_import)
        result = run_config(cfg, resume or outdir, progress, resume=resume is not None, handle_signals=True,
                            overwrite=overwrite)
    click.echo(
        f"sphfw: {result.steps} steps to t = {result.time:.4g} s, {result.particles} particles, "
        f"{result.particle_steps_per_second / 1e6:.2f} M particle-steps/s "
        f"(set-up and compilation {result.compile_seconds:.1f} s); output in {result.outdir}",
        err=True,
    )
    if result.health_warnings:  # the run's last line: what it warned about, counted
        click.echo(f"sphfw: {result.health_warnings}", err=True)


@main.command()
@click.argument("study", type=click.Path(dir_okay=False, path_type=Path))
@click.option("-o", "--outdir", type=click.Path(file_okay=False, path_type=Path),
              help="study folder (default runs/studies/<study name>); a study there is resumed")
@click.option("--workers", type=click.IntRange(min=1), help="points run at once (default: the cores available)")
@click.option("--scheduler", metavar="ADDRESS", help="run the points on this Dask distributed scheduler (dask://host:port)")
@click.option("--report", "draw_report", is_flag=True, help="draw error against cost of the finished points instead")
@click.option("--error", help="--report: the metric on the error axis (default the study's first)")
@click.option("--cost", default="wall_seconds", show_default=True, help="--report: the cost axis")
@click.option("--map", "map_axis", metavar="AXIS", help="map where the finished points stop being stable along "
              "the numeric axis AXIS (e.g. physics.timestep.cfl) instead")
@_reported
def study(study: Path, outdir: Path | None, workers: int | None, scheduler: str | None, draw_report: bool,
          error: str | None, cost: str, map_axis: str | None) -> None:
    """Run the parameter study STUDY: every point of its axes not yet in its dataset."""
    from .study import default_study_dir, map_report, report, run_study

    if map_axis:
        figure, table = map_report(outdir or default_study_dir(study), map_axis)
        click.echo(f"sphfw study: {figure} and {table}", err=True)
        return
    if draw_report:
        figure, table = report(outdir or default_study_dir(study), error, cost)
        click.echo(f"sphfw study: {figure} and {table}", err=True)
        return
    dataset = run_study(study, outdir, workers, echo=lambda line: click.echo(line, err=True), scheduler=scheduler)
    counts = {status: int((dataset["status"].values == status).sum()) for status in ("ok", "unstable", "failed")}
    click.echo(f"sphfw study: {counts['ok']} ok, {counts['unstable']} unstable, {counts['failed']} failed", err=True)


@main.command()
@click.argument("config", type=click.Path(dir_okay=False, path_type=Path))
@overrides_option
@allow_import_option
@max_particles_option
@_reported
def validate(config: Path, overrides: tuple[str, ...], allow_import: bool, max_particles: int | None) -> None:
    """Check CONFIG and print it resolved, every default filled in."""
    from .config import load_config

    with _particle_limit(max_particles):
        cfg = load_config(config, list(overrides), allow_import)
    text = cfg.to_yaml()
    click.echo(text, nl=not text.endswith("\n"))
    click.echo(f"sphfw: {config} is valid", err=True)


@main.command()
@_reported
def plugins() -> None:
    """List every installed plugin with its family, package and parameters, then those that fail
    to load and names two distributions register (configs naming those are refused)."""
    from .registry import get_registry

    registry = get_registry()
    for family, declared in registry.families.items():
        many = " (a list: any number of them)" if declared.cardinality == "many" else ""
        click.echo(f"{family}: {declared.description}{many}")
        for name in registry.names(family):  # imports the family's plugins: the listing shows their parameters
            info = registry.plugins[family][name]
            fields = info.cls.Parameters.model_fields
            params = ", ".join(
                f"{k}=<required>" if v.is_required() else f"{k}={v.get_default(call_default_factory=True)!r}"
                for k, v in fields.items()
            ) or "no parameters"
            click.echo(f"  {name:<22} [{info.package}] {params}")
    for family, name, package, error in registry.broken:
        click.echo(f"broken: {family} plugin {name!r} from {package}: {error}")
    for family, name, registrations in registry.duplicates:
        by = " and by ".join(f"{r.package} ({r.value})" for r in registrations)
        click.echo(f"duplicate: {family} plugin {name!r} is registered by {by}; a config naming it is refused "
                   "until one is uninstalled")


@main.command()
@_reported
def schema() -> None:
    """Print the JSON Schema of configs, built from the installed plugins."""
    from .config import json_schema

    click.echo(json.dumps(json_schema(), indent=2))


@main.command()
@click.argument("run_dir", metavar="RUN", type=click.Path(path_type=Path))
@click.option("--field", default="p", show_default=True,
              help="field to colour by: p, rho, v (magnitude), v_x, e, h, m, ... (an unknown name lists them)")
@click.option("--time", "time", type=float, help="draw the snapshot nearest this time (s) (default: the last)")
@click.option("--diagnostics", is_flag=True, help="draw the diagnostics over time instead (energies, dt, mass)")
@click.option("-o", "--output", type=click.Path(dir_okay=False, path_type=Path),
              help="image file: .png, .pdf, .svg, .jpg (default RUN/plot_<field>_<time>.png, RUN/diagnostics.png)")
@click.option("--vmin", type=float, help="lower end of the colour range (default: the fluid's 1st percentile)")
@click.option("--vmax", type=float, help="upper end of the colour range (default: the fluid's 99th percentile)")
@click.option("--dpi", type=click.FloatRange(min=10), default=150, show_default=True, help="resolution of the image")
@_reported
def plot(run_dir: Path, field: str, time: float | None, diagnostics: bool, output: Path | None, vmin: float | None,
         vmax: float | None, dpi: float) -> None:
    """Draw a snapshot of the run folder RUN: fluid particles coloured by a field, walls in grey."""
    from .plotting import plot_diagnostics, plot_field

    if diagnostics:
        written = plot_diagnostics(run_dir, output, dpi=dpi)
        click.echo(f"sphfw plot: wrote the diagnostics of {run_dir} to {written}", err=True)
        return
    written = plot_field(run_dir, field, time, output, vmin=vmin, vmax=vmax, dpi=dpi)
    click.echo(f"sphfw plot: wrote {field} of {run_dir} to {written}", err=True)


@main.command()
@click.argument("run_dir", metavar="RUN", type=click.Path(path_type=Path))
@click.option("--field", default="p", show_default=True, help="field to colour by (as for sphfw plot)")
@click.option("-o", "--output", type=click.Path(dir_okay=False, path_type=Path),
              help=".mp4 (needs ffmpeg: on PATH or from imageio-ffmpeg, else a .gif is written beside it) or .gif "
                   "(default RUN/animation_<field>.mp4)")
@click.option("--fps", type=click.FloatRange(min=0, min_open=True), default=10, show_default=True,
              help="frames (snapshots) per second")
@click.option("--vmin", type=float, help="lower end of the colour range (default: the 1st percentile over the run)")
@click.option("--vmax", type=float, help="upper end of the colour range (default: the 99th percentile over the run)")
@click.option("--dpi", type=click.FloatRange(min=10), default=100, show_default=True, help="resolution of the frames")
@_reported
def animate(run_dir: Path, field: str, output: Path | None, fps: float, vmin: float | None, vmax: float | None,
            dpi: float) -> None:
    """Animate every snapshot of the run folder RUN, one frame each, with a colour range fixed over the run."""
    from .plotting import animate as animate_run

    written = animate_run(run_dir, field, output, fps, vmin=vmin, vmax=vmax, dpi=dpi)
    click.echo(f"sphfw animate: wrote {field} of {run_dir} to {written}", err=True)


@main.command()
@click.argument("run_dir", metavar="RUN", type=click.Path(path_type=Path))
@click.option("--vtk", is_flag=True, help="VTK XML PolyData: a .vtp per snapshot and a .pvd with the times")
@click.option("-o", "--outdir", type=click.Path(file_okay=False, path_type=Path), help="output folder (default RUN/vtk)")
@_reported
def export(run_dir: Path, vtk: bool, outdir: Path | None) -> None:
    """Export the snapshots of the run folder RUN for other tools (ParaView: --vtk)."""
    from .errors import ConfigError
    from .export import export_vtk, snapshot_files

    if not vtk:
        raise ConfigError("sphfw export: choose a format: --vtk (the only one so far)")
    pvd = export_vtk(run_dir, outdir)
    count = len(snapshot_files(run_dir))
    click.echo(f"sphfw export: wrote {count} VTK files and {pvd} (open it in ParaView)", err=True)


def _scaffold_families() -> list[str]:
    from .scaffold import SCAFFOLD_FAMILIES  # standard library only: cheap at start-up

    return list(SCAFFOLD_FAMILIES)


@main.command("new-plugin")
@click.argument("name")
@click.option("--family", type=click.Choice(_scaffold_families()), help="the family of the plugin")
@click.option("--new-family", metavar="KEY", help="declare a new family KEY (cardinality many) with NAME its first plugin")
@click.option("-o", "--outdir", type=click.Path(file_okay=False, path_type=Path), default=Path("."),
              show_default=True, help="parent folder of the package folder NAME")
@_reported
def new_plugin(name: str, family: str | None, new_family: str | None, outdir: Path) -> None:
    """Write a ready plugin package NAME/: pyproject.toml with the entry points, the plugin module
    (and with --new-family the family's declaration), tests that pass as written (the family's
    shared checks, sphfw.sdk.testing), a README and an example config."""
    from .scaffold import new_plugin as write_package

    if (family is None) == (new_family is None):
        raise click.UsageError("give one of --family (a plugin of an existing family) and --new-family KEY")
    chosen = family or new_family
    assert chosen is not None
    folder, files = write_package(chosen, name, outdir, new_family=new_family is not None)
    for path in files:
        click.echo(folder / path)
    what = f"the family {chosen!r} and its plugin {name!r}" if new_family else f"the {chosen} plugin {name!r}"
    click.echo(f"sphfw new-plugin: wrote {what} in {folder}; next: pip install -e {folder}, "
               f"python -m pytest {folder / 'tests'}, sphfw run {folder / (name + '.yaml')}", err=True)