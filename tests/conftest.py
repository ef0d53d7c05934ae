"""Shared fixtures: one real World (Drake diagram + renderers) and one IK solver per session.

A test that runs Drake (physics, rendering, or the CLI that does) carries the `sim` mark, its
own or its module's (`pytestmark = pytest.mark.sim`); every other test is numpy-only and must
not load pydrake. `pytest -m "not sim"` runs those in seconds. The guard holds whatever the
expression and under xdist: when no selected test is `sim`, collecting may not have loaded
pydrake, and a test without the mark that loads it fails (no test module imports pydrake at
import time, so that the fast tier can collect every module)."""

from __future__ import annotations

import sys

import pytest

from tooluse_cli.config import Config, load_config


def _is_sim(item) -> bool:
    return item.get_closest_marker("sim") is not None


def pytest_collection_finish(session):
    if session.items and not any(map(_is_sim, session.items)) and "pydrake" in sys.modules:
        raise pytest.UsageError(
            "no selected test is marked `sim`, yet collecting them loaded pydrake: "
            "a test module imports it at import time"
        )


_LOADED_BEFORE = pytest.StashKey[bool]()


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_setup(item):
    """Whether pydrake was loaded before this test's fixtures were set up: a session fixture a
    test asks for (World, say) is set up before any function-scoped one, so the guard below
    must look before them."""
    item.stash[_LOADED_BEFORE] = "pydrake" in sys.modules


@pytest.fixture(autouse=True)
def _numpy_only_tests_leave_pydrake_alone(request):
    """A test without the `sim` mark may not be the one that loads pydrake, itself or through
    a fixture of any scope."""
    yield
    loaded = request.node.stash.get(_LOADED_BEFORE, True)
    if not loaded and not _is_sim(request.node) and "pydrake" in sys.modules:
        pytest.fail("this test loaded pydrake: mark it `sim` (tests/conftest.py)", pytrace=False)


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

    from tests.settings import TINY_DETECTORS, TINY_SEED
    from tooluse_cli.executors import SerialExecutor
    from tooluse_cli.mind.library import SkillLibrary
    from tooluse_cli.phases.free_play import FreePlay
    from tooluse_cli.plugins import resolve_detectors

    def learn():
        with SerialExecutor(tiny_cfg) as ex:
            return FreePlay(
                tiny_cfg, TINY_SEED, resolve_detectors(tiny_cfg, TINY_DETECTORS), ex
            ).run()

    if "PYTEST_XDIST_WORKER" not in os.environ:
        return learn()
    shared = (
        tmp_path_factory.getbasetemp().parent / "tiny_library"
    )  # this session's, every worker's
    with open(f"{shared}.lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not (shared / "library.json").exists():
            learn().save(shared)
        return SkillLibrary.load(shared)
