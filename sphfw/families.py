"""Plugin families as data: each is declared, through an entry point of group ``sphfw.families``,
by the package that defines it (the standard plugins declare theirs in
``sphfw_std/families.py``; a third-party package may declare a new one the same way).

A declaration gives the family's config key, what it is for, the base class its plugins
subclass, its default and its cardinality: ``one`` (a config section naming one plugin, such as
the kernel) or ``many`` (a list of add-on plugins whose terms all join the scheme, such as body
forces; a single name or mapping is read as a list of one). The core iterates the declared
families to resolve a config, write the JSON Schema, list plugins and write the docs; it names
none of them (``sphfw.roles`` finds the few plugins the engine itself calls by their base class).
"""
from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass
from importlib.metadata import EntryPoint, entry_points
from typing import Any, Literal

from .plugin import Plugin

FAMILY_GROUP = "sphfw.families"
Cardinality = Literal["one", "many"]
Section = Literal["physics", "scene", "study"]


@dataclass(frozen=True)
class Family:
    """A family of plugins: config key ``physics.<key>`` (for a scheme family), entry-point group
    ``sphfw.<key>`` of its plugins."""

    key: str
    description: str
    base: type[Plugin]
    """The class its plugins subclass (``base.family`` must be ``key``)."""
    default: str | tuple[str, ...] | None = None
    """The plugin a config that leaves the family out gets: a name (``one``), a tuple of names
    (``many``, usually empty), or None: the section is then required (``one``) or empty."""
    cardinality: Cardinality = "one"
    section: Section = "physics"
    """``physics``: part of a scheme (``physics.<key>``); ``scene``: chosen by scene entries
    (``scene.walls[k].motion``); ``study``: used by the tools around runs (metrics)."""
    rank: int = 1000
    """Where the family's terms go among terms the data flow leaves unordered (the order their
    contributions are added to one sum, which floating point makes part of the result): lower
    first. The standard families are ranked 10, 20, ... in the order of sphfw 0.x's fixed list;
    a family that does not say is ranked after them."""
    combine: Callable[[list[Plugin], list[str], list[float]], Plugin] | None = None
    """For a family a scene's materials may each choose their own of (``scene.materials.<name>.<key>``,
    default the ``physics`` one): makes the one plugin the slot holds from the members (material 0,
    the scene's own fluid, first), the materials' names and reference densities."""

    def __post_init__(self) -> None:
        if not (isinstance(self.base, type) and issubclass(self.base, Plugin)):
            raise TypeError(f"family {self.key!r}: base must be a sphfw Plugin subclass")
        if self.base.family != self.key:
            raise TypeError(f"family {self.key!r}: {self.base.__name__}.family is {self.base.family!r}")
        if self.cardinality == "many" and isinstance(self.default, str):
            raise TypeError(f"family {self.key!r}: the default of a 'many' family is a tuple of names")
        if self.cardinality == "one" and isinstance(self.default, tuple):
            raise TypeError(f"family {self.key!r}: the default of a 'one' family is a name")

    @property
    def default_text(self) -> str:
        """The default as the docs and the schema show it."""
        if self.cardinality == "many":
            return "[" + ", ".join(self.default or ()) + "]"
        return self.default if self.default is not None else "none (required)"


def read_families() -> dict[str, Family]:
    """Every declared family by key, scheme families ordered by rank then key. A declaration that
    fails to load, or a key declared twice, is warned about and left out: the other families work."""
    found: dict[str, Family] = {}
    sources: dict[str, str] = {}
    for ep in entry_points().select(group=FAMILY_GROUP):
        family = _load_declaration(ep)
        if family is None:
            continue
        if family.key in found and sources[family.key] != ep.value:
            warnings.warn(f"sphfw family {family.key!r} is declared twice ({sources[family.key]} and {ep.value}); "
                          "the first is used", stacklevel=2)
            continue
        found[family.key], sources[family.key] = family, ep.value
    return dict(sorted(found.items(), key=lambda item: (item[1].rank, item[0])))


def _load_declaration(ep: EntryPoint) -> Family | None:
    try:
        family: Any = ep.load()
        if not isinstance(family, Family):
            raise TypeError(f"{ep.value} is not a sphfw.families.Family")
        if family.key != ep.name:
            raise TypeError(f"{ep.value} declares {family.key!r} under the entry-point name {ep.name!r}")
    except Exception as exc:  # noqa: BLE001 - a broken third-party declaration must not take the others down
        warnings.warn(f"sphfw family {ep.name!r} ({ep.value}) failed to load and is left out: "
                      f"{type(exc).__name__}: {exc}", stacklevel=3)
        return None
    return family
