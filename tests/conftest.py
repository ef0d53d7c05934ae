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
