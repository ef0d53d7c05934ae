"""The plugin manager: built-in and third-party plugins alike come from the `tooluse` entry
points; `TOOLUSE_DISABLE_PLUGINS=name1,name2` blocks named ones.

A broken plugin must not take the others down: each entry point is loaded and checked on its
own, and one that fails to import, collides with a loaded name, implements a hook that does
not exist or with wrong argument names, or whose hook raises or returns the wrong thing, is
skipped with one warning line naming it. A command that needs what it would have provided
fails with an error that names it; the built-ins keep working. `TOOLUSE_DEBUG=1` re-raises
instead, with the traceback."""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass
from functools import lru_cache
from importlib.metadata import distributions

import numpy as np
import pluggy

from tooluse_cli import hookspecs
from tooluse_cli.errors import UserError

DISABLE_ENV = "TOOLUSE_DISABLE_PLUGINS"
DEBUG_ENV = "TOOLUSE_DEBUG"
# What each hook's items must have: a name, and these callables.
HOOK_ITEMS = {
    "tooluse_event_detectors": ("IM-event detector", ("detect",)),
    "tooluse_lab_strategies": ("lab strategy", ("learn",)),
    "tooluse_hypotheses": ("hypothesis", ("at_age",)),
    "tooluse_skill_optimisers": ("skill optimiser", ("create",)),
}


class PluginError(UserError):
    """A plugin that could not be loaded or whose code raised while a command needed it."""


@dataclass(frozen=True)
class PluginInfo:
    name: str
    distribution: str
    version: str
    hooks: tuple[str, ...]
    problem: str = ""  # why it was skipped ("" when it works)


def debug() -> bool:
    return os.environ.get(DEBUG_ENV, "") not in ("", "0")


def _disabled() -> set[str]:
    return {n.strip() for n in os.environ.get(DISABLE_ENV, "").split(",") if n.strip()}


def _warn(message: str) -> None:
    print(f"warning: {message}", file=sys.stderr)


def _reason(exc: BaseException) -> str:
    return " ".join(f"{type(exc).__name__}: {exc}".split())


class PluginManager(pluggy.PluginManager):
    """pluggy's manager plus what `tooluse plugins` shows: each plugin's distribution, and the
    plugins that were skipped and why."""

    def __init__(self) -> None:
        super().__init__(hookspecs.PROJECT)
        self.add_hookspecs(hookspecs)
        self.dists: dict[str, tuple[str, str]] = {}
        self.broken: dict[str, PluginInfo] = {}

    def skip(self, name: str, dist: tuple[str, str], problem: str) -> None:
        if debug():  # re-raises the exception being handled, if any, with its traceback
            raise PluginError(f"plugin {name!r} ({dist[0]}): {problem}")
        self.broken[name] = PluginInfo(name, *dist, (), problem)
        _warn(f"plugin {name!r} ({dist[0]}) skipped: {problem}")


def _entry_points():
    """The `tooluse` entry points, the built-in distribution's first (so a third-party plugin
    that reuses a built-in name is the one skipped), each once."""
    seen, found = set(), []
    for dist in distributions():
        for ep in dist.entry_points:
            if ep.group == hookspecs.PROJECT and (ep.name, ep.value) not in seen:
                seen.add((ep.name, ep.value))
                meta = dist.metadata
                found.append(
                    (meta["Name"] != "tooluse", ep, (meta["Name"] or "-", dist.version or "-"))
                )
    return [(ep, d) for _, ep, d in sorted(found, key=lambda f: (f[0], f[1].name))]


def build_manager() -> PluginManager:
    pm = PluginManager()
    blocked = _disabled()
    for ep, dist in _entry_points():
        if ep.name in blocked:
            continue
        if pm.has_plugin(ep.name) or ep.name in pm.broken:
            pm.skip(ep.name, dist, f"another plugin is already called {ep.name!r}")
            continue
        try:
            plugin = ep.load()
        except BaseException as exc:  # an import error, or a module that calls sys.exit
            pm.skip(ep.name, dist, f"cannot be imported ({_reason(exc)})")
            continue
        try:
            pm.register(plugin, name=ep.name)
            pm.check_pending()
        except (pluggy.PluginValidationError, ValueError) as exc:
            if pm.is_registered(plugin):
                pm.unregister(plugin)
            pm.skip(ep.name, dist, " ".join(str(exc).split()))
            continue
        pm.dists[ep.name] = dist
    return pm


@lru_cache(maxsize=1)
def manager() -> PluginManager:
    """The process-wide manager (entry points are read once)."""
    return build_manager()


def plugin_infos(pm: pluggy.PluginManager) -> list[PluginInfo]:
    """Every plugin loaded, and (with a problem) every one skipped."""
    dists = getattr(pm, "dists", {})
    infos = []
    for name, plugin in pm.list_name_plugin():
        if plugin is None or plugin is hookspecs:
            continue
        dist = dists.get(name, ("-", getattr(plugin, "__version__", "-")))
        hooks = tuple(sorted(h.name for h in pm.get_hookcallers(plugin) or ()))
        infos.append(PluginInfo(name, *dist, hooks))
    infos += list(getattr(pm, "broken", {}).values())
    return sorted(infos, key=lambda i: i.name)


def _plugin_call(who: str, what: str, fn, *args, **kwargs):
    """fn(*args, **kwargs), a plugin's code: an exception from it ends the command with one line
    naming `who` (the item and its plugin) and `what` raised (TOOLUSE_DEBUG=1: re-raised)."""
    try:
        return fn(*args, **kwargs)
    except UserError:
        raise
    except Exception as exc:
        if debug():
            raise
        raise PluginError(f"{who} raised in {what}: {_reason(exc)}") from None


class Guarded:
    """A plugin's item (detector, strategy, hypothesis) whose calls name the plugin when they
    raise: the error says whose code failed, in one line."""

    def __init__(self, item, plugin: str, kind: str, methods: tuple[str, ...]):
        self.__dict__.update(_item=item, _plugin=plugin, _kind=kind, _methods=methods)

    def __getattr__(self, attr):
        if attr.startswith("__") or "_item" not in self.__dict__:
            raise AttributeError(attr)
        value = getattr(self._item, attr)
        if attr not in self._methods and attr != "score":
            return value

        def call(*args, **kwargs):
            who = f"{self._kind} {self._item.name!r} of plugin {self._plugin!r}"
            return _plugin_call(who, f"{attr}()", value, *args, **kwargs)

        return call

    def __getstate__(self):
        return dict(self.__dict__)

    def __setstate__(self, state):
        self.__dict__.update(state)

    def __repr__(self) -> str:
        return f"Guarded({self._item!r})"


class CheckedOptimiser:
    """A skill optimiser whose answers are checked before the search uses them: `ask()` must
    give `samples` finite vectors of the start's size and `mean` a finite one. One that does
    not, or raises, ends the command with one line naming it and its plugin, before its skill
    (or anything after it) is stored. The values pass through unchanged."""

    def __init__(self, optimiser, factory, dims: int, samples: int):
        name, plugin = getattr(factory, "name", "?"), vars(factory).get("_plugin", "?")
        self._opt, self._dims, self.samples = optimiser, dims, samples
        self._who = f"skill optimiser {name!r} of plugin {plugin!r}"

    def _checked(self, what: str, value, shape: tuple[int, ...]):
        try:
            array = np.asarray(value, float)
        except (TypeError, ValueError):
            raise PluginError(f"{self._who}: {what} gave {type(value).__name__}, not numbers")
        if array.shape != shape:
            raise PluginError(f"{self._who}: {what} gave shape {array.shape}, not {shape}")
        if not np.isfinite(array).all():
            raise PluginError(f"{self._who}: {what} gave NaN or infinity")
        return array

    def ask(self) -> np.ndarray:
        asked = _plugin_call(self._who, "ask()", self._opt.ask)
        return self._checked("ask()", asked, (self.samples, self._dims))

    def tell(self, costs) -> None:
        _plugin_call(self._who, "tell()", self._opt.tell, costs)

    @property
    def mean(self) -> np.ndarray:
        mean = _plugin_call(self._who, "mean", lambda: self._opt.mean)
        return self._checked("mean", mean, (self._dims,))


def _problem(items, methods: tuple[str, ...]) -> str:
    """What is wrong with a hook's result ("" when it is a list of named items with `methods`)."""
    if not isinstance(items, (list, tuple)):
        return f"returned {type(items).__name__}, not a list"
    for item in items:
        name = getattr(item, "name", None)
        if not isinstance(name, str) or not name.strip():
            return f"returned an item without a name ({item!r:.60})"
        missing = [m for m in methods if not callable(getattr(item, m, None))]
        if missing:
            return f"returned {name!r} without a {missing[0]}() method"
    return ""


def _collect(pm: pluggy.PluginManager, hook: str, config) -> dict:
    """Named items from every plugin's `hook`, each plugin called on its own so that one that
    raises or returns the wrong thing is skipped (with a warning) and the others still count;
    one name from two plugins is an error."""
    what, methods = HOOK_ITEMS[hook]
    found: dict = {}
    owner: dict[str, str] = {}
    for impl in getattr(pm.hook, hook).get_hookimpls():  # in registration order
        plugin = impl.plugin_name
        try:
            items = impl.function(config=config)
        except UserError:
            raise
        except Exception as exc:
            if debug():
                raise
            _warn(f"plugin {plugin!r} skipped: {hook} raised {_reason(exc)}")
            continue
        problem = _problem(items, methods)
        if problem:
            _warn(f"plugin {plugin!r} skipped: {hook} {problem}")
            continue
        for item in items:
            if item.name in found:
                raise PluginError(
                    f"two plugins provide the {what} {item.name!r}: "
                    f"{owner[item.name]!r} and {plugin!r}"
                )
            found[item.name], owner[item.name] = Guarded(item, plugin, what, methods), plugin
    return found


def event_detectors(config, pm: pluggy.PluginManager | None = None) -> dict:
    """All installed IM-event detectors by name."""
    return _collect(pm or manager(), "tooluse_event_detectors", config)


def lab_strategies(config, pm: pluggy.PluginManager | None = None) -> dict:
    """All installed lab strategies by name."""
    return _collect(pm or manager(), "tooluse_lab_strategies", config)


def hypotheses(config, pm: pluggy.PluginManager | None = None) -> dict:
    """All installed hypotheses by name."""
    return _collect(pm or manager(), "tooluse_hypotheses", config)


def skill_optimisers(config, pm: pluggy.PluginManager | None = None) -> dict:
    """All installed skill optimisers by name."""
    return _collect(pm or manager(), "tooluse_skill_optimisers", config)


def check_plugin_names(config) -> None:
    """UserError, before any work, for a `learning.search.optimiser` or a
    `learning.event.holding` name no plugin provides."""
    checks = [  # (the setting, what plugins provide, what they are, the names it gives)
        (
            "learning.search.optimiser",
            skill_optimisers(config),
            "skill optimiser",
            [config.learning.search.optimiser],
        ),
        (
            "learning.event.holding",
            event_detectors(config),
            "IM-event detector",
            config.learning.event.holding or [],
        ),
    ]
    for key, installed, what, names in checks:
        for name in names:
            try:
                pick(installed, name, what)
            except UserError as exc:
                raise UserError(f"config: `{key}`: {exc}") from None


def skipped_note(pm: pluggy.PluginManager | None = None) -> str:
    """For an "unknown name" error: the plugins that were skipped and might have provided it."""
    broken = sorted(getattr(pm or manager(), "broken", {}))
    return f"; skipped as broken: {', '.join(broken)}" if broken else ""


def pick(items: dict, name: str, what: str):
    """The installed item called `name`: the one error message for an unknown name, whatever
    the kind (detector, strategy, hypothesis)."""
    if name not in items:
        raise UserError(
            f"unknown {what} {name!r} (installed: {', '.join(sorted(items)) or 'none'}"
            f"{skipped_note()})"
        )
    return items[name]


def resolve_detectors(config, names: list[str] | None) -> dict:
    """The installed IM-event detectors, or the named subset of them (an unknown name is an
    error naming the installed)."""
    installed = event_detectors(config)
    if names is None:
        return installed
    return {n: pick(installed, n, "IM-event detector") for n in names}
