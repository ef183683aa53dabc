"""Plugin registry: the declared families (``sphfw.families``) and their plugins, discovered from
entry-point groups ``sphfw.<family>``.

Modelled on xarray's backend entry points: every installed distribution may add plugins to a
family. Discovery is lazy: the registry reads the entry points' metadata once (cheap: nothing is
imported) and imports a plugin's module on the first lookup of its family and name, so a
command imports only the plugins it uses (``sphfw validate`` those its config names or defaults
to; ``sphfw plugins`` and ``sphfw schema`` all). A plugin that fails to import (``broken``) and
a name that two distributions register in one family (``duplicates``) stop only the configs
that name them, with an error naming the import error or both distributions; the other plugins
and families work.
"""
from __future__ import annotations

import difflib
import sys
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from importlib.metadata import EntryPoint, entry_points

from pydantic import BaseModel

from .errors import ConfigError
from .families import Family, read_families
from .plugin import Plugin


@dataclass(frozen=True)
class PluginInfo:
    name: str
    family: str
    package: str
    value: str
    cls: type[Plugin]


@dataclass(frozen=True)
class Registration:
    """One entry point as its distribution's metadata declares it (nothing imported)."""

    family: str
    name: str
    package: str
    value: str
    entry_point: EntryPoint | None = field(default=None, compare=False, repr=False)


class Registry:
    """The installed plugins: entry-point metadata read on first use, each plugin imported on
    the first lookup of its family and name. ``Registry(plugins)`` holds a fixed set of loaded
    plugins instead (tests, documentation tools) and discovers nothing."""

    def __init__(self, plugins: Mapping[str, Mapping[str, PluginInfo]] | None = None,
                 families: Mapping[str, Family] | None = None) -> None:
        self._registrations: dict[str, dict[str, list[Registration]]] | None = None
        self._loaded: dict[tuple[str, str], PluginInfo | str] = {}
        """Each plugin imported so far, or the error it failed with."""
        self._families = dict(families) if families is not None else None
        if plugins is not None:
            self._registrations = {family: {} for family in self.families}
            for family, found in plugins.items():
                for name, info in found.items():
                    self._registrations.setdefault(family, {})[name] = [Registration(family, name, info.package,
                                                                                     info.value)]
                    self._loaded[family, name] = info
        self.plugins: Mapping[str, Mapping[str, PluginInfo]] = _Families(self)
        """The usable plugins by family and name, each imported when first read (iterating a
        family imports all of it); broken and doubly registered names are not in it."""

    @property
    def families(self) -> dict[str, Family]:
        """Every declared family by key (``sphfw.families`` entry points), scheme families in
        rank order; the declarations are imported on first use."""
        if self._families is None:
            self._families = read_families()
        return self._families

    def section_families(self, section: str) -> dict[str, Family]:
        """The families of one section: ``physics`` (a scheme's), ``scene`` or ``study``."""
        return {key: family for key, family in self.families.items() if family.section == section}

    @property
    def scheme_families(self) -> dict[str, Family]:
        """The families a config's ``physics`` section chooses from, in rank order."""
        return self.section_families("physics")

    def registrations(self, family: str) -> dict[str, list[Registration]]:
        """The entry points of a family by name (more than one where distributions collide),
        from metadata alone: nothing is imported."""
        if self._registrations is None:
            self._registrations = _read_registrations(list(self.families))
        return self._registrations.get(family, {})

    def names(self, family: str) -> list[str]:
        """The usable plugins of a family, sorted; imports every plugin of the family (those that
        fail to load, or that two distributions register, are left out: see ``broken`` and
        ``duplicates``)."""
        return [name for name in sorted(self.registrations(family))
                if isinstance(self._lookup(family, name), PluginInfo)]

    @property
    def broken(self) -> list[tuple[str, str, str, str]]:
        """(family, name, package, error) of every entry point that fails to load; imports every
        plugin of every family."""
        for family in self.families:
            self.names(family)
        return [(family, name, self.registrations(family)[name][0].package, found)
                for (family, name), found in self._loaded.items() if isinstance(found, str)]

    @property
    def duplicates(self) -> list[tuple[str, str, list[Registration]]]:
        """(family, name, registrations) of every name two distributions register in one family
        with different objects; from metadata alone."""
        return [(family, name, regs) for family in self.families
                for name, regs in sorted(self.registrations(family).items()) if _is_duplicate(regs)]

    def info_of(self, family: str, cls: type) -> PluginInfo | None:
        """The registered plugin whose class is ``cls``, or None. Imports nothing new: it looks
        among the plugins loaded so far and the entry points whose module is imported already."""
        for (f, _), found in list(self._loaded.items()):
            if f == family and isinstance(found, PluginInfo) and found.cls is cls:
                return found
        for name, regs in self.registrations(family).items():
            if (family, name) not in self._loaded and regs[0].value.split(":")[0] in sys.modules:
                found = self._lookup(family, name)
                if isinstance(found, PluginInfo) and found.cls is cls:
                    return found
        return None

    def get(self, family: str, name: str, key_path: str = "", allow_import: bool = False) -> PluginInfo:
        """Look a plugin up among the installed entry points, importing it; an unknown name is a
        ConfigError listing what is installed, a broken or doubly registered one a ConfigError
        saying why. An import path (``module:Class``) is refused without being imported, unless
        ``allow_import`` (the command line's ``--allow-import``)."""
        if family not in self.families:
            raise ConfigError(f"unknown plugin family {family!r}; families: {', '.join(self.families)}")
        where = f"{key_path}: " if key_path else ""
        found = self._lookup(family, name)
        if isinstance(found, PluginInfo):
            return found
        if found is not None:
            raise ConfigError(f"{where}{found}")
        if ":" in name:
            if not allow_import:
                raise ConfigError(f"{where}{name!r} is an import path; a config names installed plugins only (entry "
                                  f"points), so nothing it names is imported. Pass --allow-import to load a plugin "
                                  f"by import path from a config you trust")
            return _imported(family, name, where)
        registered = sorted(self.registrations(family))
        message = f"{where}unknown {family} plugin {name!r}; installed: {', '.join(registered) or 'none'}."
        close = difflib.get_close_matches(str(name), registered, n=1, cutoff=0.5)
        if close:
            message += f" Did you mean {close[0]!r}?"
        raise ConfigError(message)

    def _lookup(self, family: str, name: str) -> PluginInfo | str | None:
        """The plugin ``name`` of ``family`` (imported on first lookup), the reason it cannot be
        used (it fails to load, or two distributions register it), or None if nothing registers it."""
        regs = self.registrations(family).get(name)
        if not regs:
            return None
        if _is_duplicate(regs):
            by = " and by ".join(f"{r.package} ({r.value})" for r in regs)
            return f"{family} plugin {name!r} is registered twice: by {by}; uninstall one of them"
        if (family, name) not in self._loaded:
            declared = self.families.get(family)
            self._loaded[family, name] = _load(regs[0], declared.base if declared else Plugin)
        found = self._loaded[family, name]
        if isinstance(found, str):
            return f"{family} plugin {name!r} from {regs[0].package} is installed but failed to load: {found}"
        return found


class _Family(Mapping[str, PluginInfo]):
    """The usable plugins of one family by name (``Registry.plugins[family]``)."""

    def __init__(self, registry: Registry, family: str) -> None:
        self._registry, self._family = registry, family

    def __getitem__(self, name: str) -> PluginInfo:
        found = self._registry._lookup(self._family, name)
        if not isinstance(found, PluginInfo):
            raise KeyError(name)
        return found

    def __iter__(self) -> Iterator[str]:
        return iter(self._registry.names(self._family))

    def __len__(self) -> int:
        return len(self._registry.names(self._family))


class _Families(Mapping[str, Mapping[str, PluginInfo]]):
    """Every family's usable plugins (``Registry.plugins``), filled as they are read."""

    def __init__(self, registry: Registry) -> None:
        self._registry = registry

    def __getitem__(self, family: str) -> Mapping[str, PluginInfo]:
        if family not in self._registry.families:
            raise KeyError(family)
        return _Family(self._registry, family)

    def __iter__(self) -> Iterator[str]:
        return iter(self._registry.families)

    def __len__(self) -> int:
        return len(self._registry.families)


def _is_duplicate(regs: list[Registration]) -> bool:
    """Whether distributions register one name with different objects (the same object twice,
    e.g. one package seen on two paths, is no conflict)."""
    return len({r.value for r in regs}) > 1


def _load(reg: Registration, base: type[Plugin]) -> PluginInfo | str:
    """Import an entry point's plugin class and check it against its family's base class; the
    error as a string if that fails."""
    try:
        assert reg.entry_point is not None
        cls = reg.entry_point.load()
        if not (isinstance(cls, type) and issubclass(cls, base) and cls.family == reg.family
                and isinstance(cls.Parameters, type) and issubclass(cls.Parameters, BaseModel)):
            raise TypeError(f"{reg.value} is not a sphfw {reg.family} plugin class")
    except Exception as exc:  # noqa: BLE001 - a broken third-party plugin must not take the others down
        return f"{type(exc).__name__}: {exc}"
    return PluginInfo(reg.name, reg.family, reg.package, reg.value, cls)


def _imported(family: str, path: str, where: str) -> PluginInfo:
    """The plugin class at ``module:attribute`` (``--allow-import`` only), checked like an entry point's."""
    try:
        cls = EntryPoint(path, path, f"sphfw.{family}").load()
    except Exception as exc:  # noqa: BLE001 - whatever the module raises is the user's to see
        raise ConfigError(f"{where}cannot import {path!r}: {type(exc).__name__}: {exc}") from None
    if not (isinstance(cls, type) and issubclass(cls, Plugin) and cls.family == family):
        raise ConfigError(f"{where}{path!r} is not a sphfw {family} plugin class")
    return PluginInfo(path, family, "<imported by --allow-import>", path, cls)


def _distribution_name(ep: EntryPoint) -> str:
    dist = getattr(ep, "dist", None)
    return dist.name if dist is not None else "<unknown distribution>"


def _read_registrations(families: list[str]) -> dict[str, dict[str, list[Registration]]]:
    """Every family's entry points by name, read once from the installed distributions' metadata."""
    installed = entry_points()
    found: dict[str, dict[str, list[Registration]]] = {}
    for family in families:
        by_name = found[family] = {}
        for ep in installed.select(group=f"sphfw.{family}"):
            by_name.setdefault(ep.name, []).append(Registration(family, ep.name, _distribution_name(ep), ep.value, ep))
    return found


@lru_cache(maxsize=1)
def get_registry() -> Registry:
    """The registry of every installed plugin, one per process (plugins imported as looked up)."""
    return Registry()


def registered_name(family: str, cls: type) -> str:
    """The name ``cls`` is chosen by in a config's ``physics.<family>`` (its class name if no
    entry point registers it), for messages that name a plugin."""
    info = get_registry().info_of(family, cls)
    return info.name if info is not None else cls.__name__
