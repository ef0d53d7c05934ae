"""The plugin system: entry points, documentation of every hook, disabling, detectors."""

import inspect

import pluggy
import pytest

from tooluse_cli import hookimpl, hookspecs
from tooluse_cli.errors import UserError
from tooluse_cli.plugins import DISABLE_ENV, build_manager, event_detectors, plugin_infos


def test_every_hook_is_documented():
    specs = [
        f
        for name, f in inspect.getmembers(hookspecs, inspect.isfunction)
        if name.startswith("tooluse_")
    ]
    assert specs
    for f in specs:
        assert f.__doc__ and len(f.__doc__.strip()) > 40, f"{f.__name__} lacks documentation"


def test_builtin_detectors_come_from_the_entry_point(cfg):
    pm = build_manager()
    names = [i.name for i in plugin_infos(pm)]
    assert "change_events" in names
    assert sorted(event_detectors(cfg, pm)) == ["E", "N", "S", "T", "W"]


def test_environment_variable_disables_a_plugin(cfg, monkeypatch):
    monkeypatch.setenv(DISABLE_ENV, "change_events")
    pm = build_manager()
    assert "change_events" not in [i.name for i in plugin_infos(pm)]
    assert event_detectors(cfg, pm) == {}


def test_misspelt_hook_is_an_error():
    class Typo:
        @hookimpl
        def tooluse_event_detector(self, config):  # missing "s"
            return []

    pm = build_manager()
    pm.register(Typo(), name="typo")
    with pytest.raises(pluggy.PluginValidationError):
        pm.check_pending()


def test_duplicate_detector_names_are_refused(cfg):
    class Again:
        @hookimpl
        def tooluse_event_detectors(self, config):
            from tooluse_change_events import ChangeEventDetector

            return [ChangeEventDetector("N", 0.01)]

    pm = build_manager()
    pm.register(Again(), name="again")
    with pytest.raises(UserError, match="two plugins provide the IM-event detector 'N'"):
        event_detectors(cfg, pm)
