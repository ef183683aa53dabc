"""mkdocs hook: the config reference, written at build time from the pydantic models.

Nothing here is committed as markdown: each build reads the plugin registry (third-party plugins
included, since they register through the same entry points) and the core config models of
``sphfw.config`` and adds virtual pages under ``reference/``:

- ``reference/index.md``: how to read the tables, and one link per family;
- ``reference/config.md``: the core sections (scene, run, output, ...), one table per model;
- ``reference/<family>.md``: every installed plugin of the family with its entry point,
  distribution, module docstring (reference and equation) and a table of its parameters: name,
  type, default, bounds, unit and description.

The hook also gives headings GitHub's anchors (``github_slug``), so that a link such as
``validation.md#couette-flow-morris-fox--zhu-1997-section-51`` works both on the site and where
the markdown is read as is.
"""
from __future__ import annotations

import inspect
import json
import re
import sys
import types
import typing
from collections.abc import Callable
from typing import Any

import annotated_types
from pydantic import BaseModel
from pydantic.fields import FieldInfo
from pydantic_core import to_jsonable_python

from sphfw.config import TopLevel
from sphfw.registry import PluginInfo, Registry, get_registry
from sphfw.scene.union import union_members

REFERENCE_DIR = "reference"
NAV_PLACEHOLDER = f"{REFERENCE_DIR}/index.md"
"""The nav entry of mkdocs.yml that the hook expands into the reference's pages."""
CORE_PAGE = f"{REFERENCE_DIR}/config.md"
COLUMNS = ("parameter", "type", "default", "bounds", "unit", "description")
BOUND_SYMBOLS: dict[type, tuple[str, str]] = {
    annotated_types.Gt: ("gt", ">"),
    annotated_types.Ge: ("ge", "≥"),
    annotated_types.Lt: ("lt", "<"),
    annotated_types.Le: ("le", "≤"),
}
"""pydantic's numeric bounds (Field(gt=, ge=, lt=, le=)) and how a table writes them."""
NO_UNIT = "not given"
"""What the unit column says for a parameter whose model declares no unit (a third-party plugin)."""

Linker = Callable[[type[BaseModel]], str]
"""Markdown that links to the section documenting a nested model (core sections only)."""


def github_slug(value: str, separator: str = "-") -> str:
    """A heading's anchor as GitHub makes it: lower case, punctuation dropped, each space a hyphen.

    Python-Markdown's default slug also folds runs of hyphens and drops non-ASCII letters, so a
    link written against GitHub's anchors (``fox--zhu``) would break on the site.
    """
    value = re.sub(r"[^\w\- ]", "", value.strip().lower())
    return value.replace(" ", separator)


def unit_of(field: FieldInfo) -> str | None:
    """The unit a field declares with ``json_schema_extra={"unit": ...}``, or None."""
    extra = field.json_schema_extra
    unit = extra.get("unit") if isinstance(extra, dict) else None
    return str(unit) if unit is not None else None


def number_text(value: Any) -> str:
    return json.dumps(value) if isinstance(value, int | float) else str(value)


def bounds_text(field: FieldInfo) -> str:
    """The bounds of a field: ``> 0.5, ≤ 3.0``, ``length 2``; empty when it has none."""
    parts = []
    lengths = {type(item): item for item in field.metadata
               if isinstance(item, annotated_types.MinLen | annotated_types.MaxLen)}
    for item in field.metadata:
        for kind, (attribute, symbol) in BOUND_SYMBOLS.items():
            if isinstance(item, kind):
                parts.append(f"{symbol} {number_text(getattr(item, attribute))}")
    low, high = lengths.get(annotated_types.MinLen), lengths.get(annotated_types.MaxLen)
    if low is not None and high is not None and low.min_length == high.max_length:
        parts.append(f"length {low.min_length}")
    else:
        if low is not None:
            parts.append(f"length ≥ {low.min_length}")
        if high is not None:
            parts.append(f"length ≤ {high.max_length}")
    return ", ".join(parts)


REQUIRED, SECTION_DEFAULT = "required", "its defaults"
PLAIN_DEFAULTS = (REQUIRED, SECTION_DEFAULT)
"""Defaults written as words, not as YAML values."""


def default_text(field: FieldInfo) -> str:
    """The default as it would be written in YAML (JSON is YAML): ``1.3``, ``null``, ``"mean_h"``;
    ``required`` for a field without one, ``its defaults`` for a section made from its own defaults."""
    if field.is_required():
        return REQUIRED
    default = field.get_default(call_default_factory=True)
    if isinstance(default, BaseModel):
        return SECTION_DEFAULT
    return json.dumps(to_jsonable_python(default))


def model_of(annotation: Any) -> type[BaseModel] | None:
    """The model a field holds, directly, as ``Model | None`` or as ``list[Model]``."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        found = model_of(arg)
        if found is not None:
            return found
    return None


def type_text(annotation: Any, link: Linker | None = None) -> str:
    """A field's type in words: ``float or null``, ``one of `mean_h`, `mean_kernel```, ``list of float``."""
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    members = union_members(annotation)
    if members is not None:
        return "one of " + ", ".join(type_text(model, link) for model in members.values())
    if origin is typing.Annotated:
        return type_text(args[0], link)
    if annotation is type(None):
        return "null"
    if origin in (typing.Union, types.UnionType):
        words = [type_text(arg, link) for arg in args if arg is not type(None)]
        return " or ".join(words + (["null"] if type(None) in args else []))
    if origin is typing.Literal:
        return "one of " + ", ".join(f"`{value}`" for value in args)
    if origin in (list, tuple, set):
        return "list of " + (type_text(args[0], link) if args else "values")
    if origin is dict:
        return f"mapping of {type_text(args[0], link)} to {type_text(args[1], link)}" if args else "mapping"
    if annotation is typing.Any:
        return "any value"
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return link(annotation) if link is not None else annotation.__name__
    names = {float: "float", int: "integer", bool: "boolean", str: "string"}
    return names.get(annotation, getattr(annotation, "__name__", str(annotation)))


def description_of(model: type[BaseModel], name: str) -> str:
    """A field's description, or its base class's when a subclass redeclares it with a bare default."""
    for cls in model.__mro__:
        fields = getattr(cls, "model_fields", {})
        if name in fields and fields[name].description:
            return str(fields[name].description)
    return ""


CODE = re.compile(r"``(.+?)``|`(.+?)`")
"""Code in a description or docstring: reST's ``x`` or markdown's `x`."""


def cell(text: str) -> str:
    """Text safe in a table cell or a paragraph: code spans kept (reST's ``x`` made markdown's), HTML
    and markdown characters escaped elsewhere, no line break."""
    parts, end = [], 0
    for match in CODE.finditer(text):
        parts += [_escaped(text[end:match.start()]), f"`{match.group(1) or match.group(2)}`"]
        end = match.end()
    return " ".join("".join(parts + [_escaped(text[end:])]).split())


def _escaped(text: str) -> str:
    text = text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    return re.sub(r"([\\`*_\[\]|])", r"\\\1", text)


def parameter_table(model: type[BaseModel], anchors: dict[type[BaseModel], str] | None = None) -> list[str]:
    """The rows of a model's table. A field holding a nested model (a section) has no unit, and
    links to that section's table when ``anchors`` (model -> anchor) names it."""
    if not model.model_fields:
        return ["No parameters."]
    known = anchors or {}

    def link(nested: type[BaseModel]) -> str:
        return f"[{nested.__name__}](#{known[nested]})" if nested in known else nested.__name__

    rows = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    for name, field in model.model_fields.items():
        section = model_of(field.annotation) is not None
        unit = "" if section else (unit_of(field) or NO_UNIT)
        default = default_text(field)
        values = (f"`{name}`", type_text(field.annotation, link if anchors else None),
                  default if default in PLAIN_DEFAULTS else f"`{default}`",
                  bounds_text(field), unit, cell(description_of(model, name)))
        rows.append("| " + " | ".join(values) + " |")
    return rows


def plugin_docstring(cls: type) -> str:
    """The plugin module's docstring (reference and equation), then the class's own if it differs."""
    module = sys.modules.get(cls.__module__)
    texts = [inspect.cleandoc(module.__doc__)] if module is not None and module.__doc__ else []
    own = cls.__dict__.get("__doc__")
    if own and inspect.cleandoc(own) not in texts:
        texts.append(inspect.cleandoc(own))
    return "\n\n".join(texts)


def text_block(text: str) -> list[str]:
    """A fenced block that shows the text as written (equations keep their * and _)."""
    longest = max((len(run) for run in re.findall(r"`+", text)), default=0)
    fence = "`" * max(3, longest + 1)
    return [f"{fence}text", text, fence]


def plugin_section(info: PluginInfo) -> list[str]:
    declared = get_registry().families.get(info.family)
    default = " It is the family's default." if declared is not None and declared.default == info.name else ""
    origin = (f"Entry point `{info.name} = {info.value}` in group `sphfw.{info.family}`, "
              f"from the distribution `{info.package}`.{default}")
    lines = [f"## {info.name}", "", origin, ""]
    doc = plugin_docstring(info.cls)
    if doc:
        lines += text_block(doc) + [""]
    return lines + parameter_table(info.cls.Parameters) + [""]


SCENE_USAGE = {
    "wall_motion": "Chosen per wall entry as `scene.walls.<k>.motion: NAME` or `{name: NAME, ...}`; default none "
                   "(the wall stays where it is).",
    "absorption": "Listed in `scene.absorption: [{name: NAME, ...}, ...]`; default none.",
}
"""How a config chooses the plugins of each scene family."""


def family_page(registry: Registry, family: str) -> str:
    declared = registry.families[family]
    if declared.section == "physics" and declared.cardinality == "many":
        usage = (f"Listed in a config as `physics.{family}: [NAME, {{name: NAME, ...}}, ...]`, any number of them, "
                 f"each adding its terms (a single name or mapping is a list of one); default "
                 f"`{declared.default_text}`.")
    elif declared.section == "physics":
        usage = (f"Chosen in a config as `physics.{family}: NAME` or `physics.{family}: {{name: NAME, ...}}`; "
                 f"default `{declared.default_text}`.")
    elif family in SCENE_USAGE:
        usage = SCENE_USAGE[family]
    else:
        usage = "Not part of a scheme: named in a study file's `metrics:` list (`sphfw study`)."
    description = declared.description
    names = registry.names(family)
    installed = ", ".join(f"[`{name}`](#{github_slug(name)})" for name in names) or "none"
    lines = [f"# {family}", "", f"{description[0].upper()}{description[1:]}. {usage}", "",
             f"Installed plugins: {installed}.", ""]
    for name in names:
        lines += plugin_section(registry.plugins[family][name])
    return "\n".join(lines)


def nested_models(annotation: Any) -> dict[str, type[BaseModel]]:
    """The models a field holds (directly, as ``Model | None``, in a list or a mapping), by the
    key that chooses each in a keyed union (``box``, ``sphere``, ...), "" for a plain model."""
    members = union_members(annotation)
    if members is not None:
        return members
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return {"": annotation}
    for arg in typing.get_args(annotation):
        found = nested_models(arg)
        if found:
            return found
    return {}


def core_sections(model: type[BaseModel], path: str = "",
                  heading: str = "") -> list[tuple[str, type[BaseModel], dict[type[BaseModel], str]]]:
    """(heading, model, its nested models' section anchors) of ``model`` and every model nested
    in it, depth first. A heading is the key path, a list of models getting ``[k]``
    (``scene.fluid[k]``) and a mapping ``.<name>``; a model of a keyed union adds the key that
    chooses it to its own heading (``scene.walls[k] with inner``), not to its children's paths
    (``scene.walls[k].inner``)."""
    children: list[tuple[str, str, type[BaseModel]]] = []
    for name, field in model.model_fields.items():
        for key, nested in nested_models(field.annotation).items():
            if nested is model:
                continue
            entry = {list: "[k]", dict: ".<name>"}.get(typing.get_origin(field.annotation), "")
            child = (f"{path}.{name}" if path else name) + entry
            children.append((child, child + (f" with {key}" if key else ""), nested))
    found = [(heading or path, model, {nested: github_slug(title) for _, title, nested in children})]
    for child, title, nested in children:
        found += core_sections(nested, child, title)
    return found


def model_doc(model: type[BaseModel]) -> str:
    """The model's docstring, or its nearest base's (the shapes of a keyed union share their base's)."""
    for cls in model.__mro__:
        if cls is BaseModel:
            break
        doc = cls.__dict__.get("__doc__")
        if doc:
            return cell(inspect.cleandoc(doc))
    return ""


CORE_INTRO = """\
The core sections of a config file, from the pydantic models of the core (`sphfw.config`,
`sphfw.scene`, `sphfw.settings`). In a key path, `[k]`
stands for each entry of a list (`scene.fluid[k]`: every fluid block) and `<name>` for each entry of a
mapping. `physics` holds one plugin per family: see the [plugin families](index.md). `sphfw schema`
prints the same models as JSON Schema.
"""

INDEX_INTRO = f"""\
Generated when the site is built, from the pydantic models of the installed plugins (third-party ones
included: they are read from the plugin registry, as `sphfw plugins` reads them) and of the core config.
Each table lists a model's parameters with their type, default (as written in YAML), bounds, unit and
description.

Units are SI (`m`, `s`, `m/s`, `m^2/s`, `Pa`, `kg/m^3`, ...). `1` marks a dimensionless number (a
ratio, a coefficient, a count) and `-` a parameter that is not a quantity (a switch, a choice, a name).
"{NO_UNIT}" means that the plugin's model declares no unit; a plugin declares one with
`Field(..., json_schema_extra={{"unit": "m/s"}})`.

- [Config sections](config.md): scene, run, output and the sections nested in them.
"""


def core_page() -> str:
    lines = ["# Config sections", "", CORE_INTRO]
    for key, model, anchors in core_sections(TopLevel):
        doc = model_doc(model)
        heading = "Top level" if model is TopLevel else f"`{key}`"
        lines += [f"## {heading}", ""] + ([doc, ""] if doc else []) + parameter_table(model, anchors) + [""]
    return "\n".join(lines)


def index_page(registry: Registry) -> str:
    lines = ["# Config reference", "", INDEX_INTRO,
             "| family | what it chooses | installed plugins |", "|---|---|---|"]
    for family, declared in registry.families.items():
        names = ", ".join(f"`{name}`" for name in registry.names(family)) or "none"
        lines.append(f"| [{family}]({family}.md) | {cell(declared.description)} | {names} |")
    broken = [f"- `{name}` ({family}, from `{package}`): {cell(error)}" for family, name, package, error in registry.broken]
    if broken:
        lines += ["", "Installed but failed to load:", ""] + broken
    return "\n".join(lines) + "\n"


def reference_pages(registry: Registry) -> dict[str, str]:
    """Every page of the reference, by its path under docs/."""
    pages = {NAV_PLACEHOLDER: index_page(registry), CORE_PAGE: core_page()}
    for family in registry.families:
        pages[f"{REFERENCE_DIR}/{family}.md"] = family_page(registry, family)
    return pages


def reference_nav() -> list[dict[str, str]]:
    """The nav entries of the reference: the overview, the core sections, a page per family."""
    return [{"Overview": NAV_PLACEHOLDER}, {"Config sections": CORE_PAGE},
            *({family: f"{REFERENCE_DIR}/{family}.md"} for family in get_registry().families)]


def _expand_placeholder(nav: list[Any]) -> bool:
    """Replace the entry ``{title: reference/index.md}`` by a section of the reference's pages."""
    for k, item in enumerate(nav):
        if isinstance(item, dict) and len(item) == 1:
            (title, value), = item.items()
            if value == NAV_PLACEHOLDER:
                nav[k] = {title: reference_nav()}
                return True
            if isinstance(value, list) and _expand_placeholder(value):
                return True
    return False


def on_config(config: Any) -> Any:
    """mkdocs hook: GitHub's heading anchors, and the reference's pages in the nav."""
    from mkdocs.exceptions import PluginError

    config["mdx_configs"].setdefault("toc", {})["slugify"] = github_slug
    if config["nav"] is not None and not _expand_placeholder(config["nav"]):
        raise PluginError(f"docs/hooks/reference.py: mkdocs.yml's nav has no entry {NAV_PLACEHOLDER!r} to expand")
    return config


def on_files(files: Any, config: Any) -> Any:
    """mkdocs hook: add the reference's pages, generated from the installed plugins, as virtual files."""
    from mkdocs.structure.files import File

    for path, content in reference_pages(get_registry()).items():
        files.append(File.generated(config, path, content=content))
    return files
