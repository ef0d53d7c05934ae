"""mimalloc for the worker processes that run the physics.

Drake's contact solver builds and frees many small objects every step; with glibc's malloc,
24 % of a trial loop's perf samples were in malloc and free (host 4). mimalloc (the `cmeel-mimalloc`
wheel) is preloaded into spawned workers: a worker's trial then takes ~0.75x the time. The
allocator changes no arithmetic: states, images and learned libraries are bit-identical with
either (tests/test_allocator.py). `TOOLUSE_ALLOCATOR=system` keeps glibc's malloc.

Only spawned workers get it: a running process cannot change its allocator, so work run in the
calling process (`SerialExecutor`, the tests) uses the system's.
"""

from __future__ import annotations

import importlib.metadata
import os
import sys
from contextlib import contextmanager
from functools import lru_cache
from typing import Iterator

ENV = "TOOLUSE_ALLOCATOR"
CHOICES = ("mimalloc", "system")


@lru_cache(maxsize=1)
def mimalloc_library() -> str | None:
    """Path of the installed libmimalloc shared library, or None (not Linux, not installed)."""
    if not sys.platform.startswith("linux"):
        return None
    try:
        files = importlib.metadata.files("cmeel-mimalloc") or []
    except importlib.metadata.PackageNotFoundError:
        return None
    for f in sorted(files, key=lambda f: len(f.name)):  # libmimalloc.so before .so.3.4
        if f.name.startswith("libmimalloc.so"):
            path = str(f.locate())
            if os.path.isfile(path):
                return path
    return None


def chosen() -> str:
    """The allocator spawned workers get: 'mimalloc' unless asked for 'system' or unavailable."""
    from tooluse_cli.errors import UserError

    want = os.environ.get(ENV, "mimalloc").strip().lower() or "mimalloc"
    if want not in CHOICES:
        raise UserError(f"{ENV}={os.environ[ENV]!r}: use one of {', '.join(CHOICES)}")
    return "mimalloc" if want == "mimalloc" and mimalloc_library() else "system"


@contextmanager
def for_spawned_workers() -> Iterator[str]:
    """While inside, processes started from here preload mimalloc (see `chosen`); yields the
    allocator's name. The environment is restored on the way out."""
    name = chosen()
    if name == "system":
        yield name
        return
    before = os.environ.get("LD_PRELOAD")
    lib = mimalloc_library()
    os.environ["LD_PRELOAD"] = lib if not before else f"{lib}:{before}"
    try:
        yield name
    finally:
        if before is None:
            os.environ.pop("LD_PRELOAD", None)
        else:
            os.environ["LD_PRELOAD"] = before


def in_this_process() -> str:
    """'mimalloc' if this process runs on mimalloc (it was preloaded), else 'system'."""
    try:
        with open("/proc/self/maps", encoding="utf-8", errors="replace") as maps:
            return "mimalloc" if "libmimalloc" in maps.read() else "system"
    except OSError:
        return "system"
