"""Shared fixtures: one real World (Drake diagram + renderers) and one IK solver per session."""
from __future__ import annotations

import pytest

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
