"""A union of config models told apart by the one key each has of its own (``box``, ``sphere``,
``polyline``, ...): pydantic validates an entry against the model its key names, so each model
holds only the keys that apply to it, and an entry that names none of the keys, or several, is
one error with the list of them. A key given as null counts as not given: the resolved config a
run folder keeps from an earlier version listed every shape key, null but one."""
from __future__ import annotations

import typing
from typing import Annotated, Any, Union

from pydantic import BaseModel, Discriminator, Tag

SHAPE_KEY_ERROR = "shape_key"
"""The pydantic error type of an entry that names no shape key of its union, or several."""


def keyed_union(models: list[type[BaseModel]], what: str) -> Any:
    """The annotation of a field holding one of ``models``, each chosen by its class attribute
    ``key`` (a field of its own); ``what`` names the entry in the error of a wrong one."""
    keys = [model.key for model in models]  # type: ignore[attr-defined]

    def chosen(value: Any) -> str | None:
        if isinstance(value, BaseModel):
            return getattr(value, "key", None)
        given = [key for key in keys if isinstance(value, dict) and value.get(key) is not None]
        return given[0] if len(given) == 1 else None

    listed = ", ".join(f"{model.key} ({model.summary})" for model in models)  # type: ignore[attr-defined]
    variants = tuple(Annotated[model, Tag(model.key)] for model in models)  # type: ignore[attr-defined]
    return Annotated[Union[variants], Discriminator(  # noqa: UP007  (a tuple of variants)
        chosen, custom_error_type=SHAPE_KEY_ERROR, custom_error_message=f"{what} gives exactly one of {listed}")]


def union_members(annotation: Any) -> dict[str, type[BaseModel]] | None:
    """The models of a ``keyed_union`` annotation by key, None for any other annotation."""
    if typing.get_origin(annotation) is not Annotated:
        return None
    union, *extras = typing.get_args(annotation)
    if not any(isinstance(extra, Discriminator) for extra in extras):
        return None
    members = {}
    for variant in typing.get_args(union):
        model, *tags = typing.get_args(variant)
        members[next(tag.tag for tag in tags if isinstance(tag, Tag))] = model
    return members
