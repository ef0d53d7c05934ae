"""What every result records about how it was made: versions and the resolved config."""
from __future__ import annotations

import platform
from importlib import metadata
from typing import Any

from tooluse_cli.config import Config, config_to_dict

PACKAGES = ("tooluse", "drake", "numpy", "opencv-python-headless", "pluggy", "pydantic")


def versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def provenance(cfg: Config) -> dict[str, Any]:
    return {"versions": versions(), "config": config_to_dict(cfg)}
