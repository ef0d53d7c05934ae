"""Shared fixtures: one real World (Drake diagram + renderers) and one IK solver per session.

Every test is marked `sim` (it runs Drake: physics, rendering, or the CLI that does) except those
of the numpy-only modules below: `pytest -m "not sim"` collects only those (a `sim` module may
import pydrake as it is collected), runs them in seconds, and fails if they imported pydrake after
all. A new module is `sim` until it is listed here."""
from __future__ import annotations

import sys

import pytest

NUMPY_ONLY = {"test_config", "test_hypotheses", "test_infant_data", "test_mind", "test_motor",
              "test_plugins", "test_statistics"}


def _fast_tier(config) -> bool:
    return (config.getoption("-m") or "").replace(" ", "") == "notsim"


def pytest_ignore_collect(collection_path, config):
    """The fast tier does not even import the `sim` modules (their tests would be deselected)."""
    if _fast_tier(config) and collection_path.suffix == ".py" and collection_path.name.startswith("test_"):
        return collection_path.stem not in NUMPY_ONLY
    return None


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.module.__name__.rsplit(".", 1)[-1] not in NUMPY_ONLY:
            item.add_marker(pytest.mark.sim)


def pytest_sessionfinish(session, exitstatus):
    if _fast_tier(session.config) and "pydrake" in sys.modules and exitstatus == 0:
        print("\nerror: a test outside the `sim` mark imported pydrake", file=sys.stderr)
        session.exitstatus = 1

from tooluse_cli.config import Config, load_config


@pytest.fixture(scope="session")
def cfg() -> Config:
    return load_config()


@pytest.fixture(scope="session")
def world(cfg):
    from tooluse_cli.sim.world import World
    return World(cfg)


@pytest.fixture(scope="session")
def ik():
    from tooluse_cli.sim.scripted import BladeIK
    return BladeIK()


@pytest.fixture(scope="session")
def tiny_cfg():
    from tests.settings import TINY
    return load_config(overrides=TINY)


@pytest.fixture(scope="session")
def tiny_library(tiny_cfg):
    """A real free-play infant (tests/settings.py: TINY_SEED, TINY_DETECTORS) on tiny budgets."""
    from tooluse_cli.executors import SerialExecutor
    from tooluse_cli.phases.intrinsic import FreePlay, resolve_detectors
    from tests.settings import TINY_DETECTORS, TINY_SEED
    with SerialExecutor(tiny_cfg) as ex:
        return FreePlay(tiny_cfg, TINY_SEED, resolve_detectors(tiny_cfg, TINY_DETECTORS), ex).run()
