"""Spawned workers build their own World and give the same outcome as this process, on
mimalloc (the workers' allocator) as on the system's malloc (this process's)."""

import hashlib
import os

import numpy as np
import pytest

from tooluse_cli import allocator
from tooluse_cli.errors import UserError
from tooluse_cli.executors import LocalExecutor, Remembered, SerialExecutor, worker_world

pytestmark = pytest.mark.sim  # every test here runs Drake or the CLI (tests/conftest.py)

SWEEP = ("far_side", [-0.2, 0.9, 0.5, 0.8, 0.1, -0.8, -0.2])


def _jobs(cfg):
    """A scripted push that moves the toy (contact, so a last-bit difference would show) and a
    sweep from another condition."""
    from tooluse_cli.bodies.state import condition_state
    from tooluse_cli.sim.scripted import BladeIK, scripted_action

    close = condition_state(cfg, "close")
    push = scripted_action(BladeIK(), close.posture, cfg.conditions["close"].toy_xy, "N")
    start = condition_state(cfg, SWEEP[0]).posture
    sweep = start[:, None] + (np.asarray(SWEEP[1]) - start)[:, None] * np.linspace(0, 1, 51)
    return [("close", push), (SWEEP[0], sweep)]


def _trial(condition_and_trajectory):
    """Everything a trial gives the model, as bytes' digests and lists (exact comparison)."""
    condition, q = condition_and_trajectory
    world = worker_world()
    out = world.run_trial(q, world.condition_state(condition), images=True)
    pictures = hashlib.sha256(
        b"".join(
            im.tobytes()
            for im in (
                out.images.before,
                out.images.after,
                out.images.change_before,
                out.images.change_after,
            )
        )
    )
    return {
        "toy": out.end.toy.xyz.tolist(),
        "quat": out.end.toy.quat_wxyz.tolist(),
        "posture": out.end.posture.tolist(),
        "tip_path": out.tip_path.tolist(),
        "pictures": pictures.hexdigest(),
        "allocator": allocator.in_this_process(),
    }


def test_local_processes_match_serial(cfg):
    jobs = _jobs(cfg)
    with LocalExecutor(cfg, workers=2) as ex:
        remote = ex.map(_trial, jobs)
    with SerialExecutor(cfg) as ex:
        local = ex.map(_trial, jobs)
    moved = [
        np.linalg.norm(np.subtract(r["toy"][:2], cfg.conditions[c].toy_xy)) > 0.005
        for r, (c, _) in zip(remote, jobs)
    ]
    assert moved[0], "the check needs a trial in which the rake moves the toy"
    expected = "mimalloc" if allocator.mimalloc_library() else "system"
    assert {r.pop("allocator") for r in remote} == {expected}
    assert {r.pop("allocator") for r in local} == {"system"}  # pytest was not preloaded
    assert remote == local


def test_system_malloc_on_request_and_the_environment_is_restored(cfg, monkeypatch):
    before = os.environ.get("LD_PRELOAD")
    monkeypatch.setenv(allocator.ENV, "system")
    with LocalExecutor(cfg, workers=1) as ex:
        assert ex.allocator == "system"
        assert ex.map(_trial, _jobs(cfg)[1:])[0]["allocator"] == "system"
    monkeypatch.delenv(allocator.ENV)
    with LocalExecutor(cfg, workers=1) as ex:
        if allocator.mimalloc_library():  # the workers are started with it preloaded
            assert ex.allocator == "mimalloc"
            assert os.environ.get("LD_PRELOAD", "").startswith(allocator.mimalloc_library())
        else:  # none to preload: glibc's, the environment untouched
            assert ex.allocator == "system" and os.environ.get("LD_PRELOAD") == before
    assert os.environ.get("LD_PRELOAD") == before


def test_an_unknown_allocator_is_one_clear_error(monkeypatch, tmp_path):
    monkeypatch.setenv(allocator.ENV, "jemalloc")
    with pytest.raises(
        UserError, match="TOOLUSE_ALLOCATOR='jemalloc': use one of mimalloc, system"
    ):
        allocator.chosen()
    from tests.test_cli import tooluse

    out = tooluse(
        "explore",
        "--seed",
        "0",
        "--relearn",  # learned here, on workers (seed 0's shipped infant would need none)
        "--store",
        str(tmp_path / "store"),
        env={allocator.ENV: "jemalloc"},
    )
    assert out.returncode == 2
    assert out.stderr.strip().splitlines() == [
        "error: TOOLUSE_ALLOCATOR='jemalloc': use one of mimalloc, system"
    ]
    assert not list((tmp_path / "store").glob("libraries/*"))  # before any free play


def test_a_command_starts_its_workers_once_and_only_when_needed(cfg):
    """Free play and the lab (or the reliability runs) of one command share one pool."""
    import tooluse_cli.cli as cli

    with cli.OnePool(cfg, 1) as pool:
        assert pool._pool is None  # nothing started for a stored library
    with cli.OnePool(cfg, 1) as pool:
        with pool() as first:
            pids = set(first.map(_pid, range(2)))
        with pool() as second:
            assert second is first and set(second.map(_pid, range(2))) == pids
    assert first._pool._shutdown_thread


def _pid(_):
    return os.getpid()


class _Counting:
    """An executor that counts the jobs it runs."""

    workers = 1

    def __init__(self):
        self.ran = 0

    def map(self, fn, items):
        items = list(items)
        self.ran += len(items)
        return [fn(item) for item in items]


def test_remembered_runs_each_distinct_job_once_and_hands_out_copies(cfg):
    SerialExecutor(cfg)  # this process's World
    a, b = _jobs(cfg)
    inner = _Counting()
    ex = Remembered(inner)
    first = ex.map(_trial, [a, b, a])
    assert first == [_trial(a), _trial(b), _trial(a)]
    assert (inner.ran, ex.hits) == (2, 1)
    first[0]["toy"].append("changed by its caller")
    again = ex.map(_trial, [b, a])
    assert again == [first[1], _trial(a)] and "changed by its caller" not in again[1]["toy"]
    assert (inner.ran, ex.hits) == (2, 3)
