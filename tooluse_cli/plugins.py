"""The plugin manager: built-in and third-party plugins alike come from the `tooluse` entry
points; `TOOLUSE_DISABLE_PLUGINS=name1,name2` blocks named ones."""
from __future__ import annotations

import os
from dataclasses import dataclass
from functools import lru_cache

import pluggy

from tooluse_cli import hookspecs
from tooluse_cli.errors import UserError

DISABLE_ENV = "TOOLUSE_DISABLE_PLUGINS"


@dataclass(frozen=True)
class PluginInfo:
    name: str
    distribution: str
    version: str
    hooks: tuple[str, ...]


def _disabled() -> set[str]:
    return {n.strip() for n in os.environ.get(DISABLE_ENV, "").split(",") if n.strip()}


def build_manager() -> pluggy.PluginManager:
    pm = pluggy.PluginManager(hookspecs.PROJECT)
    pm.add_hookspecs(hookspecs)
    for name in sorted(_disabled()):
        pm.set_blocked(name)
    try:
        pm.load_setuptools_entrypoints(hookspecs.PROJECT)
        pm.check_pending()
    except pluggy.PluginValidationError as exc:
        raise UserError(f"plugin {exc.plugin_name!r} is invalid: {exc}") from None
    except Exception as exc:  # a plugin that fails to import must be named, not a traceback
        raise UserError(f"a tooluse plugin failed to load: {type(exc).__name__}: {exc}") from None
    return pm


@lru_cache(maxsize=1)
def manager() -> pluggy.PluginManager:
    """The process-wide manager (entry points are read once)."""
    return build_manager()


def plugin_infos(pm: pluggy.PluginManager) -> list[PluginInfo]:
    dists = {id(plugin): dist for plugin, dist in pm.list_plugin_distinfo()}
    infos = []
    for name, plugin in pm.list_name_plugin():
        if plugin is None or plugin is hookspecs:
            continue
        dist = dists.get(id(plugin))
        hooks = tuple(sorted(h.name for h in pm.get_hookcallers(plugin) or ()))
        infos.append(PluginInfo(name, dist.project_name if dist else "-",
                                dist.version if dist else getattr(plugin, "__version__", "-"), hooks))
    return sorted(infos, key=lambda i: i.name)


def _collect(results, what: str) -> dict:
    """Named things from every plugin's hook result; one name from two plugins is an error."""
    found: dict = {}
    for impl_result in results:
        for item in impl_result:
            if item.name in found:
                raise UserError(f"two plugins provide the {what} {item.name!r}")
            found[item.name] = item
    return found


def event_detectors(config, pm: pluggy.PluginManager | None = None) -> dict:
    """All installed IM-event detectors by name."""
    return _collect((pm or manager()).hook.tooluse_event_detectors(config=config), "IM-event detector")


def lab_strategies(config, pm: pluggy.PluginManager | None = None) -> dict:
    """All installed lab strategies by name."""
    return _collect((pm or manager()).hook.tooluse_lab_strategies(config=config), "lab strategy")


def hypotheses(config, pm: pluggy.PluginManager | None = None) -> dict:
    """All installed hypotheses by name."""
    return _collect((pm or manager()).hook.tooluse_hypotheses(config=config), "hypothesis")
