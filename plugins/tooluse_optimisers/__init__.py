"""Built-in skill optimisers `pibb` (PI^BB, the paper's) and `random` (random search, a
baseline): `learning.search.optimiser` picks one (tooluse_cli/motor/optimisers.py)."""

from __future__ import annotations

from tooluse_cli import hookimpl
from tooluse_cli.motor.optimisers import BUILT_IN

__version__ = "0.1.0"


@hookimpl
def tooluse_skill_optimisers(config):
    return list(BUILT_IN)
