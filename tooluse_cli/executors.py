"""Where work runs. One `World` per worker process, built once when the worker starts (or, on
Dask, by the first task that needs it: `ensure_world`).

Workers start with `spawn`, never `fork`: a forked child of a process that has rendered hangs.
Every executor has `map` (ordered; the trials of one infant) and `imap_unordered` (results as
they finish; whole infants of a study).
"""

from __future__ import annotations

import multiprocessing as mp
import os
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import ExitStack
from typing import Any, Callable, Iterable, Iterator

from tooluse_cli.config import Config

_WORLD = None
_WORLD_CFG: dict[str, Any] | None = None


def _die_with_parent() -> None:
    """Linux: a worker is killed when the process that started it dies (even by kill -9), so
    an interrupted study leaves no orphans computing on."""
    if sys.platform.startswith("linux"):
        import ctypes
        import signal

        try:
            ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
        except OSError:
            pass


def _pool_worker(cfg_data: dict[str, Any]) -> None:
    _die_with_parent()
    _init_worker(cfg_data)


def _init_worker(cfg_data: dict[str, Any]) -> None:
    global _WORLD, _WORLD_CFG
    from tooluse_cli.config import Config
    from tooluse_cli.sim.world import World

    _WORLD = World(Config.model_validate(cfg_data))
    _WORLD.cameras.eye(_WORLD.condition_state("close"))  # the first render pays the set-up
    _WORLD_CFG = cfg_data


def ensure_world(cfg_data: dict[str, Any]):
    """This process's World for `cfg_data`, built when there is none or it has another config."""
    if _WORLD is None or _WORLD_CFG != cfg_data:
        _init_worker(cfg_data)
    return _WORLD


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

    def imap_unordered(self, fn: Callable, items: Iterable) -> Iterator:
        return (fn(item) for item in items)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


class LocalExecutor:
    """A pool of spawned worker processes on this machine (default: one per core), on mimalloc
    where it is installed (tooluse_cli/allocator.py)."""

    def __init__(self, cfg: Config, workers: int | None = None):
        from tooluse_cli import allocator

        self.workers = workers or os.cpu_count() or 1
        # The pool starts its workers on demand, so the allocator's environment stays set for
        # the pool's life (until __exit__).
        self._env = ExitStack()
        self.allocator = self._env.enter_context(allocator.for_spawned_workers())
        try:
            self._pool = ProcessPoolExecutor(
                max_workers=self.workers,
                mp_context=mp.get_context("spawn"),
                initializer=_pool_worker,
                initargs=(cfg.model_dump(mode="json"),),
            )
        except BaseException:
            self._env.close()
            raise

    def map(self, fn: Callable, items: Iterable, chunksize: int = 1) -> list:
        return list(self._pool.map(fn, items, chunksize=chunksize))

    def imap_unordered(self, fn: Callable, items: Iterable) -> Iterator:
        for future in as_completed([self._pool.submit(fn, item) for item in items]):
            yield future.result()

    def __enter__(self):
        return self

    def __exit__(self, exc_type, *exc):
        # On an error or Ctrl-C, do not wait for the running tasks: stop the workers now.
        if exc_type is not None:
            for proc in list(getattr(self._pool, "_processes", {}).values()):
                proc.kill()
        try:
            self._pool.shutdown(wait=exc_type is None, cancel_futures=True)
        finally:
            self._env.close()
        return False


class InWorker:
    """The executor a task running inside a worker hands to free play and the lab: the trials
    run in this process, on its World."""

    workers = 1

    def map(self, fn: Callable, items: Iterable) -> list:
        return [fn(item) for item in items]


class Remembered:
    """An executor over another that runs each distinct job once while it lives: a result is
    remembered under the function and the job's exact bytes (its pickle), and a job met again
    gets it back. Only for functions whose result is the job's alone on one World, as
    phases/rollouts.run_dmp's is (the world is reset between trials: a rerun is the same bit
    for bit): the lab's test sequences, which every strategy and amount of planning of one
    setting draws from one stream (phases/lab.lab_test_rng), repeat many of the same actions.
    Results are kept pickled and handed out as fresh copies, as a worker pool's are, so that
    no caller sees what another did to its copy."""

    def __init__(self, inner):
        self.inner, self.workers = inner, inner.workers
        self._known: dict[tuple, bytes] = {}
        self.hits = 0  # jobs answered from memory

    def map(self, fn: Callable, items: Iterable) -> list:
        import pickle

        items = list(items)
        keys = [(fn, pickle.dumps(item, protocol=5)) for item in items]
        todo = {k: item for k, item in zip(keys, items) if k not in self._known}
        for k, out in zip(todo, self.inner.map(fn, list(todo.values()))):
            self._known[k] = pickle.dumps(out, protocol=5)
        self.hits += len(items) - len(todo)
        return [pickle.loads(self._known[k]) for k in keys]


class DaskExecutor:
    """Whole tasks on a Dask cluster (`--executor dask --scheduler ADDR`; the `dask` extra).
    Workers build their World on first use; they need tooluse and its plugins installed."""

    def __init__(self, cfg: Config, scheduler: str):
        from tooluse_cli.errors import UserError

        try:
            from distributed import Client
        except ImportError:
            raise UserError(
                "--executor dask needs the dask extra: pip install 'tooluse[dask]'"
            ) from None
        try:
            self._client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise UserError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
        self.workers = max(1, len(self._client.scheduler_info().get("workers", {})))

    def map(self, fn: Callable, items: Iterable) -> list:
        return self._client.gather(self._client.map(fn, list(items), pure=False))

    def imap_unordered(self, fn: Callable, items: Iterable) -> Iterator:
        from distributed import as_completed as dask_completed

        futures = self._client.map(fn, list(items), pure=False)
        for future in dask_completed(futures):
            yield future.result()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self._client.close()
        return False
