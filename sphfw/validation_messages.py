"""pydantic's validation errors as the messages sphfw prints: one line per error, starting at
the config file and the key path as the config writes it (``scene.walls.0.inner.upper``, not
pydantic's location with a keyed union's tag in it), with the allowed keys and a did-you-mean
for an unknown key or a misspelt shape key."""
from __future__ import annotations

import difflib
import types
import typing
from typing import Any

from pydantic import BaseModel, ValidationError

from .scene.union import SHAPE_KEY_ERROR, union_members


def _format_loc(loc: tuple[Any, ...] | list[Any]) -> str:
    return ".".join(str(part) for part in loc)


def _walk(model: type[BaseModel], loc: tuple[Any, ...]) -> tuple[tuple[Any, ...], Any]:
    """``loc`` as a config writes it (without the tags pydantic puts in for a keyed union: the
    key names the model already) and the annotation it points into."""
    current: Any = model
    shown: list[Any] = []
    for part in loc:
        members = union_members(current)
        if members is not None and part in members:
            current = members[part]
            continue
        shown.append(part)
        if isinstance(part, int):
            continue
        if not (isinstance(current, type) and issubclass(current, BaseModel)) or part not in current.model_fields:
            current = None
            continue
        current = current.model_fields[part].annotation
        while union_members(current) is None and typing.get_origin(current) in (list, typing.Union, types.UnionType):
            args = [a for a in typing.get_args(current) if a is not type(None)]
            current = args[0] if args else None
    return tuple(shown), current


def _allowed_keys(model: type[BaseModel], loc: tuple[Any, ...]) -> list[str]:
    """Field names of the (nested) model that ``loc`` points into, for did-you-mean."""
    current = _walk(model, loc)[1]
    if isinstance(current, type) and issubclass(current, BaseModel):
        return list(current.model_fields)
    return []


def _shape_key_text(message: str, entry: Any, members: dict[str, type[BaseModel]]) -> str:
    """The error of an entry of a keyed union that names no shape key or several: which keys it
    gives, and the shape key a misspelt one was meant to be."""
    if not isinstance(entry, dict):
        return f"{message} (got {entry!r})"
    shapes = [key for key in entry if key in members and entry[key] is not None]
    if len(shapes) > 1:
        return f"{message}; it gives {', '.join(shapes)}"
    fields = {name for model in members.values() for name in model.model_fields}
    for key in entry:
        close = difflib.get_close_matches(str(key), list(members), n=1, cutoff=0.5)
        if key not in fields and close:
            return f"{message}; unknown key {key!r}: did you mean {close[0]!r}?"
    return f"{message}; it gives {', '.join(map(str, entry)) or 'no key'}"


def format_validation_error(exc: ValidationError, model: type[BaseModel], prefix: tuple[Any, ...], source: str) -> str:
    lines = []
    for err in exc.errors():
        loc = tuple(err["loc"])
        path = _format_loc(prefix + _walk(model, loc)[0])
        if err["type"] == "extra_forbidden":
            allowed = _allowed_keys(model, loc[:-1])
            text = f"unknown key {loc[-1]!r}"
            close = difflib.get_close_matches(str(loc[-1]), allowed, n=1, cutoff=0.5)
            if close:
                text += f"; did you mean {close[0]!r}?"
            if allowed:
                text += f" (allowed: {', '.join(allowed)})"
        elif err["type"] == "missing":
            text = "required key is missing"
        elif err["type"] == SHAPE_KEY_ERROR:
            text = _shape_key_text(err["msg"], err.get("input"), union_members(_walk(model, loc)[1]) or {})
        else:
            text = f"{err['msg']} (got {err.get('input')!r})"
        lines.append(f"{source}: {path}: {text}")
    return "\n".join(lines)
