"""Where work runs. One `World` per worker process, built once when the worker starts.

Workers start with `spawn`, never `fork`: a forked child of a process that has rendered hangs.
"""
from __future__ import annotations

import multiprocessing as mp
import os
from concurrent.futures import ProcessPoolExecutor
from typing import Any, Callable, Iterable

from tooluse_cli.config import Config

_WORLD = None


def _init_worker(cfg_data: dict[str, Any]) -> None:
    global _WORLD
    from tooluse_cli.config import Config
    from tooluse_cli.sim.world import World

    _WORLD = World(Config.model_validate(cfg_data))
    _WORLD.cameras.eye(_WORLD.condition_state("close"))  # the first render pays the set-up


def worker_world():
    """The calling worker's World (only inside a function run by an executor)."""
    if _WORLD is None:
        raise RuntimeError("worker_world() called outside an executor worker")
    return _WORLD


class SerialExecutor:
    """Runs in this process (tests, debugging); same interface as the pool."""

    def __init__(self, cfg: Config):
        _init_worker(cfg.model_dump(mode="json"))
        self.workers = 1

    def map(self, fn: Callable, items: Iterable) -> list:
        return [fn(item) for item in items]

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


class LocalExecutor:
    """A pool of spawned worker processes on this machine (default: one per core)."""

    def __init__(self, cfg: Config, workers: int | None = None):
        self.workers = workers or os.cpu_count() or 1
        self._pool = ProcessPoolExecutor(
            max_workers=self.workers, mp_context=mp.get_context("spawn"),
            initializer=_init_worker, initargs=(cfg.model_dump(mode="json"),))

    def map(self, fn: Callable, items: Iterable, chunksize: int = 1) -> list:
        return list(self._pool.map(fn, items, chunksize=chunksize))

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self._pool.shutdown(cancel_futures=True)
        return False
