"""Cross-plugin requirements, checked from declarations: no plugin looks another up.

A plugin declares what it needs of the others chosen with it (``Plugin.requirements``: a field
evolved, a wall state given from a field, a capability) and what it offers besides its terms
(``Plugin.capabilities``); a plugin whose terms depend on the rest of the scheme adapts to the
scheme's declarations (``Plugin.adapt``, given a ``sphfw.plugin.SchemeView``, not the plugins).
This module builds the view, lets the plugins adapt, and checks every requirement, with an error
that names the plugin that needs and the plugin of the family expected to give.

In a scene of several materials each material is checked with its own members of the slots
filled per material (its EOS against its energy equation); the plugins adapt to material 0's
scheme, the walls' material.
"""
from __future__ import annotations

from collections.abc import Mapping

from .errors import ConfigError
from .plugin import Plugin, Requirement, SchemeView
from .registry import registered_name


def material_count(plugins: Mapping[str, Plugin]) -> int:
    return max((len(plugin.members) for plugin in plugins.values()), default=1)


def material_plugins(plugins: Mapping[str, Plugin], material: int) -> dict[str, Plugin]:
    """Slot -> the plugin material ``material`` runs: its member of a slot filled per material."""
    return {slot: plugin.members[material] if len(plugin.members) > 1 else plugin for slot, plugin in plugins.items()}


def scheme_view(plugins: Mapping[str, Plugin]) -> SchemeView:
    return SchemeView(tuple(term for plugin in plugins.values() for term in plugin.terms()),
                      frozenset(name for plugin in plugins.values() for name in plugin.capabilities()))


def prepare_plugins(plugins: Mapping[str, Plugin], material_names: list[str]) -> None:
    """Let the plugins adapt to material 0's scheme, then check every material's requirements;
    ``material_names`` are the scene's materials after the scene's own fluid (for key paths)."""
    walls = material_plugins(plugins, 0)
    view = scheme_view(walls)
    for plugin in walls.values():
        plugin.adapt(view)
    for material in range(material_count(plugins)):
        own = material_plugins(plugins, material)
        view = scheme_view(own)
        for slot, plugin in own.items():
            for requirement in plugin.requirements():
                if not view.satisfies(requirement):
                    raise ConfigError(_message(slot, requirement, plugins, material, material_names))


def _key(plugins: Mapping[str, Plugin], slot: str, material: int, names: list[str]) -> str:
    """The key path of ``slot`` as material ``material`` chooses it."""
    if material == 0 or len(plugins[slot].members) == 1:
        return f"physics.{slot}"
    return f"scene.materials.{names[material - 1]}.{slot}"


def _needs(requirement: Requirement) -> str:
    name = requirement.name
    if requirement.kind == "evolved":
        return f"{name} evolved (a term with rate_of {name!r})"
    if requirement.kind == "wall_state":
        return f"the walls' state from their {name} (a wall term with triggered_by {name!r}, an EOS's inverse)"
    return f"{name!r}"


def _message(slot: str, requirement: Requirement, plugins: Mapping[str, Plugin], material: int,
             names: list[str]) -> str:
    """Names the plugin that needs, what it needs, and the chosen plugin of the family expected to give."""
    own = material_plugins(plugins, material)
    plugin = own[slot]
    text = f"{_key(plugins, slot, material, names)}: {registered_name(plugin.family, type(plugin))} " \
           f"{requirement.why}, and needs {_needs(requirement)}"
    providers = [s for s, p in own.items() if p.family == requirement.family]
    family_key = _key(plugins, providers[0], material, names) if providers else f"physics.{requirement.family}"
    if providers:
        chosen = ", ".join(registered_name(own[s].family, type(own[s])) for s in providers)
        text += f"; {family_key}: {chosen} does not give it"
    else:
        text += f"; no {requirement.family} plugin is chosen"
    return text + (f" (set {family_key}: {requirement.suggestion})" if requirement.suggestion else "")
