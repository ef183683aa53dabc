"""``sphfw new-plugin``: write a ready plugin package from the templates in ``sphfw/templates``.

The package has a ``pyproject.toml`` with the family's entry point (hatchling build), the plugin
module under ``src/<name>/``, a test running the family's shared checks (``sphfw.sdk.testing``), a
README and an example config using the plugin. ``plugins/sphfw_example_kernel/`` in the
repository is this output for the name ``sphfw_example_kernel`` (tests/test_new_plugin.py
holds the two equal).

Only the standard library is imported at module level: the command line reads
:data:`SCAFFOLD_FAMILIES` when it starts.
"""
from __future__ import annotations

import importlib.util
import keyword
import re
import string
from importlib import resources
from pathlib import Path

from .errors import ConfigError

SCAFFOLDS: dict[str, dict[str, str]] = {
    "kernel": {
        "pyproject.toml": "pyproject.toml.tmpl",
        "README.md": "README.md.tmpl",
        "src/{name}/__init__.py": "__init__.py.tmpl",
        "src/{name}/kernel.py": "kernel.py.tmpl",
        "tests/test_{name}.py": "test_kernel.py.tmpl",
        "{name}.yaml": "config.yaml.tmpl",
    },
}
"""Per family: each file written (its path in the package, ``{name}`` the plugin's name) and
the template of ``sphfw/templates/<family>/`` it comes from."""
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
SCAFFOLD_FAMILIES: tuple[str, ...] = tuple(SCAFFOLDS)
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
    values = {"name": name, "distribution": name.replace("_", "-"), "class_name": class_name(name)}
    return _filled(family, SCAFFOLDS[family], name, values)


def render_new_family(family: str, name: str) -> dict[str, str]:
    """The files of a package declaring the new family ``family`` with its first plugin ``name``."""
    check_name(name)
    if not NAME_PATTERN.fullmatch(family) or keyword.iskeyword(family):
        raise ConfigError(f"family name {family!r}: use a lower-case Python identifier, e.g. body_forces")
    values = {"name": name, "distribution": name.replace("_", "-"), "class_name": class_name(name), "family": family,
              "family_class": class_name(family) + "Plugin", "family_constant": family.upper()}
    return _filled("new_family", NEW_FAMILY, name, values)


def _filled(folder_name: str, files: dict[str, str], name: str, values: dict[str, str]) -> dict[str, str]:
    folder = resources.files("sphfw") / "templates" / folder_name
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
