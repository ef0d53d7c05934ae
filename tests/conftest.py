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
    """A real free-play infant (seed 0, detectors S and T: it finds both) on tiny budgets."""
    from tooluse_cli.executors import SerialExecutor
    from tooluse_cli.phases.intrinsic import FreePlay, resolve_detectors
    with SerialExecutor(tiny_cfg) as ex:
        return FreePlay(tiny_cfg, 0, resolve_detectors(tiny_cfg, ["S", "T"]), ex).run()
