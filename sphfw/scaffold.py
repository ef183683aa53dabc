"""``sphfw new-plugin``: write a ready plugin package from the templates in ``sphfw/templates``.

Every family has a scaffold. The package has a ``pyproject.toml`` with the family's entry point
(hatchling build), the plugin module ``src/<name>/<family>.py`` (a small, literature-cited plugin
of the family, importing only ``sphfw.sdk``), a test running the family's shared checks
(``sphfw.sdk.testing``) and one of the plugin's own behaviour, a test of the entry point, a README
and an example config using the plugin. The pyproject, README, ``__init__``, entry-point test and
config are one set of templates (``sphfw/templates/common/``) filled in per family from
``sphfw/templates/<family>/scaffold.toml``; the plugin module and its test are the family's own.
``plugins/sphfw_example_kernel/`` in the repository is this output for the name
``sphfw_example_kernel`` (tests/test_new_plugin.py holds the two equal).

Only the standard library is imported at module level: the command line reads
:data:`SCAFFOLD_FAMILIES` when it starts.
"""
from __future__ import annotations

import importlib.util
import keyword
import re
import string
import textwrap
import tomllib
from importlib import resources
from pathlib import Path

from .errors import ConfigError

SCAFFOLD_FAMILIES: tuple[str, ...] = (
    "kernel", "density", "density_diffusion", "density_reinitialisation", "smoothing_length", "eos", "boundary",
    "kernel_correction", "energy", "heat_conduction", "pressure_gradient", "tensile_correction", "viscosity",
    "position_correction", "integrator", "timestep", "neighbour_search", "initial_condition", "absorption",
    "metric", "wall_motion",
)
"""The families ``--family`` offers: every standard family, in their rank order (the order of the
example config's physics section)."""
COMMON: dict[str, str] = {
    "pyproject.toml": "common/pyproject.toml.tmpl",
    "README.md": "common/README.md.tmpl",
    "src/{name}/__init__.py": "common/__init__.py.tmpl",
    "tests/test_entry_point.py": "common/test_entry_point.py.tmpl",
    "{name}.yaml": "common/config.yaml.tmpl",
}
"""The files every plugin package has, from ``sphfw/templates/common/``, filled in from the
family's ``scaffold.toml``."""
EXTRA_FILES: dict[str, dict[str, str]] = {"metric": {"{name}_study.yaml": "metric/study.yaml.tmpl"}}
"""Files of one family's package only: the study that records a metric."""


def _family_files(family: str) -> dict[str, str]:
    """The common files, the plugin module ``src/<name>/<family>.py`` and its test, and the
    family's extra files."""
    return {**COMMON, f"src/{{name}}/{family}.py": f"{family}/plugin.py.tmpl",
            "tests/test_{name}.py": f"{family}/test_plugin.py.tmpl", **EXTRA_FILES.get(family, {})}


SCAFFOLDS: dict[str, dict[str, str]] = {family: _family_files(family) for family in SCAFFOLD_FAMILIES}
"""Per family: each file written (its path in the package, ``{name}`` the plugin's name) and its
template, relative to ``sphfw/templates/``. ``sphfw/templates/<family>/scaffold.toml`` says what
the common files say of the family's plugin (its base class, what it is and checks, how the
example config chooses it)."""
TANK_PHYSICS: dict[str, str] = {
    "density": "continuity",
    "eos": "{name: tait, gamma: 7.0}",
    "boundary": "dynamic_particles",
    "viscosity": "{name: monaghan_artificial, alpha: 0.1}",
    "integrator": "symplectic",
}
"""The physics of the example config (water at rest in a small tank) around the plugin: each
family's ``scaffold.toml`` replaces or adds entries."""
NEW_FAMILY: dict[str, str] = {
    "pyproject.toml": "pyproject.toml.tmpl",
    "README.md": "README.md.tmpl",
    "src/{name}/__init__.py": "__init__.py.tmpl",
    "src/{name}/family.py": "family.py.tmpl",
    "src/{name}/{name}.py": "plugin.py.tmpl",
    "tests/test_{name}.py": "test_plugin.py.tmpl",
    "{name}.yaml": "config.yaml.tmpl",
}
"""The package of a new family and its first plugin (``sphfw/templates/new_family/``)."""
NAME_PATTERN = re.compile(r"[a-z][a-z0-9_]*")


def check_name(name: str) -> None:
    """A ConfigError unless ``name`` can be the plugin's name, its import package and its
    module: a lower-case Python identifier, not a keyword."""
    if not NAME_PATTERN.fullmatch(name) or keyword.iskeyword(name):
        raise ConfigError(f"plugin name {name!r}: use a lower-case Python identifier (letters, digits and "
                          "underscores, starting with a letter), e.g. my_kernel")


def class_name(name: str) -> str:
    """The plugin class's name: ``my_kernel`` -> ``MyKernel``."""
    return "".join(part[:1].upper() + part[1:] for part in name.split("_"))


def render(family: str, name: str) -> dict[str, str]:
    """The package's files for plugin ``name`` of ``family``: path in the package -> text."""
    check_name(name)
    if family not in SCAFFOLDS:
        raise ConfigError(f"new-plugin: no template for family {family!r}; families: {', '.join(SCAFFOLD_FAMILIES)}")
    values = {"name": name, "distribution": name.replace("_", "-"), "class_name": class_name(name), "family": family}
    return _filled(SCAFFOLDS[family], name, values | _family_values(family, values))


def _family_values(family: str, values: dict[str, str]) -> dict[str, str]:
    """What the common templates say of the family's plugin, from its ``scaffold.toml`` (whose
    strings may use ``$name``, ``$class_name``, ...): the ``sphfw.sdk`` base class, what the plugin
    is (``summary``), holds (``contents``) and its tests check (``checks``), and the example config:
    its comment (``example``), its physics section (the tank's, with the family's ``physics``
    entries and, for a physics family, ``choice``: the plugin's own), extra ``scene`` lines, where
    a config names the plugin (``named_as``, default ``physics.<family>: <name>``), the YAML that
    chooses it (``usage``, default ``physics: {<family>: <choice>}``), the commands that run the
    example (``commands``) and the README's lines on files of the family's own (``extra_files``)."""
    text = (resources.files("sphfw") / "templates" / family / "scaffold.toml").read_text(encoding="utf-8")
    spec = tomllib.loads(string.Template(text).substitute(values))
    physics = TANK_PHYSICS | spec.get("physics", {})
    if "choice" in spec:  # a physics family: the example config chooses the plugin there
        physics[family] = spec["choice"]
    order = sorted(physics, key=SCAFFOLD_FAMILIES.index)
    return {
        "base_class": spec["base_class"],
        "summary": _wrapped(spec["summary"], ""),
        "contents": _wrapped(spec["contents"], "  "),
        "checks": _wrapped(spec["checks"], "  "),
        "named_as": spec.get("named_as", f"`physics.{family}: {values['name']}`"),
        "example_comment": "".join(f"# {line}\n" for line in _wrapped(spec["example"], "").splitlines()),
        "example": _wrapped(spec["example"], "  "),
        "extra_files": spec.get("extra_files", ""),
        "physics": "".join(f"  {key}: {physics[key]}\n" for key in order),
        "scene": spec.get("scene", ""),
        "usage": (spec["usage"] if "usage" in spec else f"physics:\n  {family}: {spec['choice']}").strip(),
        "commands": spec.get("commands", f"# the example\nsphfw run {values['name']}.yaml -o runs/{values['name']}").strip(),
    }


def render_new_family(family: str, name: str) -> dict[str, str]:
    """The files of a package declaring the new family ``family`` with its first plugin ``name``."""
    check_name(name)
    if not NAME_PATTERN.fullmatch(family) or keyword.iskeyword(family):
        raise ConfigError(f"family name {family!r}: use a lower-case Python identifier, e.g. body_forces")
    values = {"name": name, "distribution": name.replace("_", "-"), "class_name": class_name(name), "family": family,
              "family_class": class_name(family) + "Plugin", "family_constant": family.upper()}
    return _filled({path: f"new_family/{template}" for path, template in NEW_FAMILY.items()}, name, values)


def _wrapped(text: str, indent: str) -> str:
    """``text`` as lines of at most 98 characters (a comment's fit in 100), the lines after the
    first indented by ``indent`` (a README list item's continuation)."""
    return textwrap.fill(" ".join(text.split()), 98, initial_indent=indent, subsequent_indent=indent,
                         break_long_words=False, break_on_hyphens=False)[len(indent):]


def _filled(files: dict[str, str], name: str, values: dict[str, str]) -> dict[str, str]:
    folder = resources.files("sphfw") / "templates"
    return {path.format(name=name): string.Template((folder / template).read_text(encoding="utf-8")).substitute(values)
            for path, template in files.items()}


def check_available(family: str, name: str) -> None:
    """A ConfigError if installing the package would clash: a module of that name is already
    importable (the package would shadow it or be shadowed), or an installed distribution
    registers a plugin of that name in the family (a config naming it would then be refused)."""
    spec = importlib.util.find_spec(name)
    if spec is not None and spec.origin not in (None, "namespace"):
        raise ConfigError(f"plugin name {name!r}: a module of that name is already importable ({spec.origin}); "
                          "choose another name")
    from .registry import get_registry

    registered = get_registry().registrations(family).get(name)
    if registered:
        raise ConfigError(f"plugin name {name!r}: the {family} plugin of that name is installed already, "
                          f"from {', '.join(r.package for r in registered)}; choose another name")


def new_plugin(family: str, name: str, parent: Path, new_family: bool = False) -> tuple[Path, list[str]]:
    """Write the package of plugin ``name`` into ``parent/name`` (parent made if missing);
    return the folder and the files written. ``new_family``: the package declares ``family``,
    which must not exist yet, and its first plugin. Refuses an existing folder and a clashing name."""
    files = render_new_family(family, name) if new_family else render(family, name)
    target = parent / name
    if target.exists():
        raise ConfigError(f"{target} exists already; new-plugin writes a new folder (remove it or choose -o)")
    if new_family:
        from .registry import get_registry

        if family in get_registry().families:
            raise ConfigError(f"family {family!r} is declared already; choose another name, or write a plugin of it")
    check_available(family, name)
    try:
        target.mkdir(parents=True)
    except OSError as exc:  # -o names a file, or a folder one may not write in: bad input, not a bug
        raise ConfigError(f"cannot create {target}: {exc.strerror}") from exc
    for path, text in files.items():
        (target / path).parent.mkdir(parents=True, exist_ok=True)
        (target / path).write_text(text, encoding="utf-8")
    return target, list(files)
