"""Shared fixtures: one real World (Drake diagram + renderers) and one IK solver per session.

Every test is marked `sim` (it runs Drake: physics, rendering, or the CLI that does) except those
of the numpy-only modules below: `pytest -m "not sim"` collects only those (a `sim` module may
import pydrake as it is collected), runs them in seconds, and fails if they imported pydrake after
all. A new module is `sim` until it is listed here."""
from __future__ import annotations

import sys

import pytest

NUMPY_ONLY = {"test_analysis", "test_config", "test_planning", "test_hypotheses", "test_infant_data", "test_mind", "test_motor",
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
def tiny_library(tiny_cfg, tmp_path_factory):
    """A real free-play infant (tests/settings.py: TINY_SEED, TINY_DETECTORS) on tiny budgets.
    Under pytest-xdist the first worker to need it learns it and saves it where this session's
    workers share files; the others load it (a library's save and load round-trip exactly)."""
    import fcntl
    import os

    from tooluse_cli.executors import SerialExecutor
    from tooluse_cli.mind.library import SkillLibrary
    from tooluse_cli.phases.intrinsic import FreePlay
    from tooluse_cli.plugins import resolve_detectors
    from tests.settings import TINY_DETECTORS, TINY_SEED

    def learn():
        with SerialExecutor(tiny_cfg) as ex:
            return FreePlay(tiny_cfg, TINY_SEED, resolve_detectors(tiny_cfg, TINY_DETECTORS), ex).run()

    if "PYTEST_XDIST_WORKER" not in os.environ:
        return learn()
    shared = tmp_path_factory.getbasetemp().parent / "tiny_library"     # this session's, every worker's
    with open(f"{shared}.lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not (shared / "library.json").exists():
            learn().save(shared)
        return SkillLibrary.load(shared)
