"""Configuration: YAML (safe loader only) validated by pydantic, with layered defaults.

A config names a scene (geometry, fluid, walls), one plugin per family under ``physics`` and
the run and output settings. Each plugin section is validated by that plugin's own parameter
model; unknown keys are errors everywhere. ``--set dotted.key=value`` overrides are applied to
the raw YAML before validation, so they are checked like the file itself.
"""
from __future__ import annotations

import copy
import difflib
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from pydantic import Field, ValidationError

from .errors import ConfigError
from .families import Family
from .models import StrictModel
from .plugin import (
    AbsorptionPlugin,
    BoundaryPlugin,
    Plugin,
    WallMotionPlugin,
)
from .probes import Probes
from .registry import Registry, get_registry
from .requirements import prepare_plugins
from .roles import role
from .scene.build import BuiltScene, SceneSpec, build_scene
from .scene.models import Scene
from .settings import OutputSettings, RunSettings, check_output_count, check_probes
from .validation_messages import format_validation_error


class Strict(StrictModel):
    pass


class TopLevel(Strict):
    scene: Scene
    physics: dict[str, Any] = Field(default_factory=dict, json_schema_extra={"unit": "-"},
                                    description="one plugin section per family")
    run: RunSettings
    output: OutputSettings


@dataclass
class ResolvedConfig:
    """A validated config: the resolved dict (every default filled in) and the plugin objects."""

    data: dict[str, Any]
    scene: Scene
    run: RunSettings
    output: OutputSettings
    plugins: dict[str, Plugin]
    source: str
    wall_motions: dict[int, WallMotionPlugin] = field(default_factory=dict)
    """The motion plugin of each moving ``scene.walls`` entry, by its index."""
    absorbers: list[AbsorptionPlugin] = field(default_factory=list)
    """The plugins of ``scene.absorption``, in their order."""
    overrides: list[str] = field(default_factory=list)
    """The ``--set`` overrides applied to the file (a resume command repeats them)."""
    built: BuiltScene | None = field(default=None, repr=False, compare=False)
    """The scene as validation built it, until a run takes it (``take_scene``)."""

    def scene_spec(self) -> SceneSpec:
        return SceneSpec(self.scene, self.plugins, self.wall_motions, self.run.neighbour_skin, self.source)

    def take_scene(self) -> BuiltScene:
        """The built scene, once: validation's build the first time (a run starts from it and
        changes its arrays), a new build of the same scene after that."""
        built, self.built = self.built, None
        return built if built is not None else build_scene(self.scene_spec())

    def to_yaml(self) -> str:
        return yaml.safe_dump(self.data, sort_keys=False, default_flow_style=None)


MAX_CONFIG_BYTES = 1 << 20
"""A config file larger than this (1 MiB; the shipped ones are under 2 kB) is refused unread."""
MAX_CONFIG_NODES = 10_000
"""Values a config may hold once its aliases are expanded (the largest shipped config has 110): a
"billion laughs" file of nested aliases is a few hundred bytes that every later walk over it would
expand to 10^9 values, and a flat list of 500,000 numbers took 18 s and 550 MB to parse whole."""
MAX_CONFIG_DEPTH = 32
"""Nesting depth of mappings and lists (the deepest shipped config has 6)."""


def _check_size(node: Any, where: str) -> None:
    """Refuse a loaded YAML value nested deeper than MAX_CONFIG_DEPTH or with more than
    MAX_CONFIG_NODES values, counting each use of an alias (stops as soon as a limit is passed)."""
    count = 0
    stack: list[tuple[Any, int]] = [(node, 1)]
    while stack:
        value, depth = stack.pop()
        count += 1
        if count > MAX_CONFIG_NODES:
            raise ConfigError(f"{where}: more than {MAX_CONFIG_NODES} values (with aliases expanded); refused")
        if depth > MAX_CONFIG_DEPTH:
            raise ConfigError(f"{where}: nested deeper than {MAX_CONFIG_DEPTH} levels; refused")
        children = value.values() if isinstance(value, dict) else value if isinstance(value, list) else ()
        stack.extend((child, depth + 1) for child in children)


class _CountingLoader(yaml.SafeLoader):
    """PyYAML's safe loader that stops composing once a document holds more than MAX_CONFIG_NODES
    nodes, before the rest of an oversized file is parsed."""

    def __init__(self, stream: str, where: str) -> None:
        super().__init__(stream)
        self.where, self.nodes = where, 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        self.nodes += 1
        if self.nodes > MAX_CONFIG_NODES:
            raise ConfigError(f"{self.where}: more than {MAX_CONFIG_NODES} values; refused")
        return super().compose_node(parent, index)


def safe_yaml(text: str, where: str) -> Any:
    """Parse YAML with the safe loader (plain data only, never objects), within the size limits;
    errors name ``where`` and the line."""
    loader = None
    try:
        loader = _CountingLoader(text, where)  # its reader refuses control characters at once
        data = loader.get_single_data()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        at = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "unknown position"
        raise ConfigError(f"{where}: malformed YAML at {at}: {exc.problem or exc}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{where}: malformed YAML: {exc}") from None
    except RecursionError:  # the parser recurses once per nesting level
        raise ConfigError(f"{where}: nested deeper than {MAX_CONFIG_DEPTH} levels; refused") from None
    except ValueError as exc:  # an integer of more digits than Python converts, a date that does not exist
        if "integer string conversion" in str(exc):
            raise ConfigError(f"{where}: an integer of more than {sys.get_int_max_str_digits():,} digits; "
                              "refused") from None
        raise ConfigError(f"{where}: a value YAML cannot read: {exc}") from None
    finally:
        if loader is not None:
            loader.dispose()
    _check_size(data, where)
    return data


def read_yaml(path: str | Path) -> dict[str, Any]:
    """Read a YAML mapping with the safe loader; errors name the file and the line."""
    path = Path(path)
    try:
        if path.stat().st_size > MAX_CONFIG_BYTES:
            raise ConfigError(f"{path}: larger than {MAX_CONFIG_BYTES >> 20} MiB; not a config")
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such config file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: cannot read config: {exc}") from None
    data = safe_yaml(text, str(path))
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: a config must be a YAML mapping with keys scene, physics, run, output")
    return data


def apply_overrides(data: dict[str, Any], overrides: list[str]) -> dict[str, Any]:
    """Apply ``dotted.key=value`` overrides; values are parsed as YAML scalars or lists."""
    data = copy.deepcopy(data)
    for item in overrides:
        key, sep, raw = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"--set {item!r}: expected dotted.key=value")
        try:
            value = safe_yaml(raw, f"--set {item!r}")
        except ConfigError:
            raise ConfigError(f"--set {item!r}: the value is not valid YAML or too large") from None
        parts = key.strip().split(".")
        node: Any = data
        for depth, part in enumerate(parts[:-1]):
            if isinstance(node, list) and part.isdigit() and int(part) < len(node):
                if isinstance(node[int(part)], str) and parts[0] == "physics":  # an entry of a many family
                    node[int(part)] = {"name": node[int(part)]}
                node = node[int(part)]
                continue
            if not isinstance(node, dict):
                raise ConfigError(f"--set {item!r}: {'.'.join(parts[:depth])} is not a mapping")
            if isinstance(node.get(part), str) and parts[0] == "physics":
                node[part] = {"name": node[part]}
            node = node.setdefault(part, {})
        last = parts[-1]
        if isinstance(node, list) and last.isdigit() and int(last) < len(node):
            node[int(last)] = value
        elif isinstance(node, dict):
            node[last] = value
        else:
            raise ConfigError(f"--set {item!r}: {'.'.join(parts[:-1])} is not a mapping")
    return data


def _wall_motions(registry: Registry, scene: Scene, source: str,
                  allow_import: bool) -> tuple[dict[int, WallMotionPlugin], list[Any]]:
    """The motion plugin of each moving wall entry, prepared for the scene, and every entry's
    resolved ``motion`` section (None for a fixed wall)."""
    gravity = np.asarray(scene.gravity if scene.gravity is not None else [0.0] * scene.dimension, dtype=float)
    motions: dict[int, WallMotionPlugin] = {}
    sections: list[Any] = []
    for k, tank in enumerate(scene.walls):
        if tank.motion is None:
            sections.append(None)
            continue
        key = ("scene", "walls", k, "motion")
        plugin, section = plugin_from_section(registry, "wall_motion", tank.motion, source, key,
                                              allow_import=allow_import)
        assert isinstance(plugin, WallMotionPlugin)
        try:
            plugin.prepare(scene.dimension, gravity)
        except ConfigError as exc:
            raise ConfigError(f"{source}: {'.'.join(map(str, key))}.{exc}") from None
        motions[k] = plugin
        sections.append(section)
    return motions, sections


def _absorbers(registry: Registry, scene: Scene, source: str, allow_import: bool) -> tuple[list[AbsorptionPlugin], list[Any]]:
    """The scene's absorption plugins, prepared for its dimension, and their resolved sections."""
    absorbers: list[AbsorptionPlugin] = []
    sections: list[Any] = []
    for k, entry in enumerate(scene.absorption):
        key = ("scene", "absorption", k)
        plugin, section = plugin_from_section(registry, "absorption", entry, source, key, allow_import=allow_import)
        assert isinstance(plugin, AbsorptionPlugin)
        try:
            plugin.prepare(scene.dimension)
        except ConfigError as exc:
            raise ConfigError(f"{source}: {'.'.join(map(str, key))}.{exc}") from None
        absorbers.append(plugin)
        sections.append(section)
    return absorbers, sections


def plugin_from_section(registry: Registry, family: str, section: Any, source: str, key: tuple[str | int, ...],
                        default: str | None = None, allow_import: bool = False) -> tuple[Plugin, dict[str, Any]]:
    """A plugin from its config section (a name, or a mapping of ``name`` and parameters), with
    key-path errors; ``default`` names the plugin of an omitted section or name."""
    path = ".".join(str(k) for k in key)
    if section is None and default is None:
        raise ConfigError(f"{source}: {path}: required (the {family} family has no default)")
    if section is None:
        section = {"name": default}
    elif isinstance(section, str):
        section = {"name": section}
    elif not isinstance(section, dict):
        raise ConfigError(f"{source}: {path}: expected a plugin name or a mapping with 'name'")
    section = dict(section)
    name = section.pop("name", default)
    if name is None:
        raise ConfigError(f"{source}: {path}.name: required")
    info = registry.get(family, str(name), key_path=f"{source}: {path}.name", allow_import=allow_import)
    try:
        params = info.cls.Parameters.model_validate(section)
    except ValidationError as exc:
        raise ConfigError(format_validation_error(exc, info.cls.Parameters, key, source)) from None
    return info.cls(params), {"name": info.name, **params.model_dump(mode="json")}


def _family_sections(family: Family, section: Any) -> list[tuple[tuple[str | int, ...], Any]]:
    """(key path, section) of each plugin a config chooses for a family: one for a family of
    cardinality ``one``, each list entry for ``many`` (a single name or mapping is a list of one,
    the spelling of a family before it became ``many``; left out: the family's default list)."""
    key: tuple[str | int, ...] = ("physics", family.key)
    if family.cardinality == "one":
        return [(key, section)]
    if section is None:
        section = list(family.default or ())
    elif not isinstance(section, list):
        section = [section]
    return [((*key, k), entry) for k, entry in enumerate(section)]


def _scheme_plugins(registry: Registry, top: TopLevel, source: str,
                    allow_import: bool) -> tuple[dict[str, Plugin], dict[str, Any], dict[str, tuple[str, str]]]:
    """Every chosen plugin by slot (a family's key, or ``<key>.<k>`` for entry k of a ``many``
    family), in the families' rank order; the resolved ``physics`` section; each slot's key path
    and plugin name."""
    plugins: dict[str, Plugin] = {}
    physics: dict[str, Any] = {}
    paths: dict[str, tuple[str, str]] = {}
    for family in registry.scheme_families.values():
        resolved = []
        for key, section in _family_sections(family, top.physics.get(family.key)):
            default = family.default if family.cardinality == "one" else None  # a section without a name
            plugin, resolved_section = plugin_from_section(registry, family.key, section, source, key,
                                                           default, allow_import)  # type: ignore[arg-type]
            if family.combine is not None and top.scene.materials:
                plugin = _per_material(registry, family, plugin, top, source, allow_import)
            slot = ".".join(map(str, key[1:]))
            plugins[slot], paths[slot] = plugin, (".".join(map(str, key)), resolved_section["name"])
            resolved.append(resolved_section)
        physics[family.key] = resolved if family.cardinality == "many" else resolved[0]
    return plugins, physics, paths


def _per_material(registry: Registry, family: Family, own: Plugin, top: TopLevel, source: str,
                  allow_import: bool) -> Plugin:
    """A slot filled per material: the scene's own fluid's plugin (material 0) and each of
    ``scene.materials``' (its own section, or a copy of physics.<key>), combined as the family says."""
    assert family.combine is not None
    members, densities = [own], [top.scene.rho0]
    for name, material in top.scene.materials.items():
        section = getattr(material, family.key, None)
        if section is None:
            section = top.physics.get(family.key)
        plugin, _ = plugin_from_section(registry, family.key, section, source,
                                        ("scene", "materials", name, family.key), family.default, allow_import)  # type: ignore[arg-type]
        members.append(plugin)
        densities.append(material.rho0)
    try:
        return family.combine(members, list(top.scene.materials), densities)
    except ConfigError as exc:
        raise ConfigError(f"{source}: {exc}") from None


def resolve(data: dict[str, Any], source: str = "<config>", allow_import: bool = False) -> ResolvedConfig:
    """Validate a raw config mapping and fill in every default; ``allow_import`` lets plugin names
    be import paths (``module:Class``), which are otherwise refused unimported."""
    try:
        top = TopLevel.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(format_validation_error(exc, TopLevel, (), source)) from None
    top.scene.check(source)
    check_probes(top.output, top.scene.dimension, source)
    check_output_count(top.output, top.run.t_end, source)
    registry = get_registry()
    families = registry.scheme_families
    unknown = [f for f in top.physics if f not in families]
    if unknown:
        close = difflib.get_close_matches(unknown[0], list(families), n=1, cutoff=0.5)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ConfigError(f"{source}: physics.{unknown[0]}: unknown plugin family{hint} (families: {', '.join(families)})")
    plugins, physics, paths = _scheme_plugins(registry, top, source, allow_import)
    for slot, plugin in plugins.items():
        if top.scene.dimension not in plugin.dimensions:
            path, name = paths[slot]
            raise ConfigError(f"{source}: {path}: {name} works in "
                              f"{' and '.join(map(str, plugin.dimensions))} dimensions, not in the scene's "
                              f"{top.scene.dimension} (scene.dimension)")
    try:
        prepare_plugins(plugins, list(top.scene.materials))
    except ConfigError as exc:
        raise ConfigError(f"{source}: {exc}") from None
    wall_motions, motion_sections = _wall_motions(registry, top.scene, source, allow_import)
    scene_data = top.scene.model_dump(mode="json")
    for wall, section in zip(scene_data["walls"], motion_sections, strict=True):
        wall["motion"] = section
    absorbers, scene_data["absorption"] = _absorbers(registry, top.scene, source, allow_import)
    resolved = {
        "scene": scene_data,
        "physics": physics,
        "run": top.run.model_dump(mode="json"),
        "output": top.output.model_dump(mode="json"),
    }
    cfg = ResolvedConfig(resolved, top.scene, top.run, top.output, plugins, source, wall_motions, absorbers)
    cfg.built = build_scene(cfg.scene_spec())
    Probes.of(top.output, role(plugins, BoundaryPlugin), cfg.built.fields, source)  # the fields they sample exist in this scheme
    return cfg


def load_config(path: str | Path, overrides: list[str] | None = None, allow_import: bool = False) -> ResolvedConfig:
    """Read, override and validate a config file (the Python face of ``sphfw validate``). An error
    at a key an override set names the override, not the file."""
    overrides = list(overrides or [])
    data = apply_overrides(read_yaml(path), overrides)
    try:
        cfg = resolve(data, source=str(path), allow_import=allow_import)
    except ConfigError as exc:
        raise ConfigError(_blame_overrides(str(exc), str(path), overrides)) from None
    cfg.overrides = overrides
    return cfg


def _blame_overrides(message: str, source: str, overrides: list[str]) -> str:
    """Each line of ``message`` that starts at a key (or inside a key) an override set starts at the override."""
    keys = {item.partition("=")[0].strip(): item for item in overrides}
    lines = []
    for line in message.split("\n"):
        for key, item in keys.items():
            if line.startswith((f"{source}: {key}:", f"{source}: {key}.")):
                line = f"--set {item!r}: " + line[len(source) + 2:]
                break
        lines.append(line)
    return "\n".join(lines)


def json_schema() -> dict[str, Any]:
    """JSON Schema of a whole config, built from the installed plugins' parameter models."""
    schema = TopLevel.model_json_schema()
    registry = get_registry()
    families: dict[str, Any] = {}
    for key, family in registry.scheme_families.items():
        choices = []
        for name in registry.names(key):
            sub = registry.plugins[key][name].cls.Parameters.model_json_schema()
            sub.setdefault("properties", {})["name"] = {"const": name}
            sub["required"] = ["name", *sub.get("required", [])]
            sub["title"] = name
            choices.append(sub)
        one = {"anyOf": [{"type": "string", "enum": registry.names(key)}, *choices]}
        if family.cardinality == "many":  # a list, or one entry alone (its spelling before it became many)
            one = {"anyOf": [{"type": "array", "items": one}, *one["anyOf"]]}
        families[key] = {"description": f"{family.description}; default {family.default_text}", **one}
    schema["properties"]["physics"] = {
        "type": "object",
        "additionalProperties": False,
        "properties": families,
        "description": "one plugin per family (a list for a family of cardinality many)",
    }
    return schema
