"""What every result records about how it was made: versions, the machine, the kernels and the
resolved config.

The kernels matter: numpy, OpenBLAS and llvmpipe pick their arithmetic by the CPU unless they are
pinned (tooluse_cli/kernels.py, on by default), and the contact physics amplifies a last-bit
difference into a different trial (docs/model.md, Reproducibility)."""

from __future__ import annotations

import hashlib
import json
import platform
import subprocess
from functools import lru_cache
from importlib import metadata
from pathlib import Path
from typing import Any

from tooluse_cli.config import Config, config_to_dict

PACKAGES = (
    "tooluse",
    "drake",
    "numpy",
    "opencv-python-headless",
    "pluggy",
    "pydantic",
    "cmeel-mimalloc",
)


def versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def machine() -> dict[str, Any]:
    """CPU model and the SIMD extensions numpy dispatches to in this process (none under the
    portable kernels: `kernels`)."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

        simd = [k for k in __cpu_dispatch__ if __cpu_features__.get(k)]
    except ImportError:  # numpy's private names moved: record that it is unknown
        simd = None
    return {"arch": platform.machine(), "cpu": cpu, "numpy_simd": simd}


@lru_cache(maxsize=1)
def code() -> dict[str, Any]:
    """The git commit of the code when it runs from a checkout, and whether the tree had
    uncommitted changes (None for both when it is not a checkout, e.g. a wheel install)."""
    root = Path(__file__).resolve().parent.parent

    def git(*args):
        return subprocess.run(
            ["git", "-C", str(root), *args], capture_output=True, text=True, timeout=10
        )

    try:
        head = git("rev-parse", "HEAD")
        if head.returncode != 0:
            return {"commit": None, "dirty": None}
        dirty = git("status", "--porcelain", "--untracked-files=no").stdout.strip() != ""
        return {"commit": head.stdout.strip(), "dirty": dirty}
    except (OSError, subprocess.SubprocessError):
        return {"commit": None, "dirty": None}


def config_hash(cfg: Config) -> str:
    """sha256 of the resolved config (sorted JSON): equal hashes, equal settings."""
    return hashlib.sha256(json.dumps(config_to_dict(cfg), sort_keys=True).encode()).hexdigest()


def worker_allocator() -> str:
    """The allocator spawned workers run on: their timings depend on it, results do not."""
    from tooluse_cli import allocator
    from tooluse_cli.errors import UserError

    try:
        return allocator.chosen()
    except UserError:
        return "invalid"


def kernels() -> dict[str, Any]:
    """The kernels' mode and settings (tooluse_cli/kernels.py): results made under the portable
    kernels are the same on any x86-64 CPU; under `host` only on CPUs with the same features."""
    from tooluse_cli import kernels as k

    return k.record()


def provenance(cfg: Config) -> dict[str, Any]:
    return {
        "versions": versions(),
        "machine": machine(),
        "code": code(),
        "worker_allocator": worker_allocator(),
        "kernels": kernels(),
        "config_hash": config_hash(cfg),
        "config": config_to_dict(cfg),
    }
