"""Where the SDF models live: the `tooluse_models` package data, loaded as package://tooluse/."""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def models_dir() -> Path:
    return Path(str(resources.files("tooluse_models")))
