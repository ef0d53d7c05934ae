"""Kernel regressor, skill-library files and the run store."""

import dataclasses
import json

import numpy as np
import pytest

from tooluse_cli.config import load_config
from tooluse_cli.errors import UserError
from tooluse_cli.mind.kernel import KernelRegressor
from tooluse_cli.mind.library import Skill, SkillLibrary
from tooluse_cli.motor import GatedPrimitives, parameters_at
from tooluse_cli.store import RunStore, library_key


def test_kernel_regressor_interpolates_and_never_nans():
    X = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    Y = np.array([[0.0], [1.0], [2.0]])
    k = KernelRegressor.fit(X, Y, bandwidth=0.1)
    np.testing.assert_allclose(k.predict(X), Y, atol=1e-6)
    far = k.predict(np.array([100.0, 0.0]))  # nearest neighbour far away
    assert np.isfinite(far).all() and far[0] == pytest.approx(1.0)
    with pytest.raises(ValueError, match="matching non-empty"):
        KernelRegressor.fit(X, Y[:2], 0.1)


def _gate(rng):
    """R's two primitives: one practised from a start at 0 rad, one from two starts near 1 rad."""
    close, hooked = rng.random(77), rng.random(77)
    return GatedPrimitives(
        np.array([np.zeros(7), np.ones(7), np.full(7, 1.1)]), np.array([close, hooked, hooked])
    )


def _library():
    rng = np.random.default_rng(0)
    aff = KernelRegressor.fit(rng.random((3, 8)), [[1.0], [0.0], [1.0]], 0.5)
    fm = KernelRegressor.fit(rng.random((3, 8)), rng.random((3, 8)), 0.5)
    gate = _gate(rng)
    skills = {
        "S": Skill("S", rng.random(77), "event", 12, {"close": 1.0}, {"close": True}, aff, fm),
        "R": Skill(
            "R",
            gate.thetas[0],
            "extrinsic",
            None,
            {"close": 0.5},
            {"close": False},
            aff,
            fm,
            gate=gate,
        ),
    }
    return SkillLibrary(
        3,
        ["S"],
        skills,
        [],
        [{"trial": 12, "condition": "close", "events": ["S"], "novel": ["S"]}],
        40,
        1.5,
        {"close": rng.random((2, 2, 2))},
        {"close": rng.random((2, 5, 3))},
        {"x": 1},
    )


def test_library_round_trip(tmp_path):
    lib = _library()
    lib.save(tmp_path / "lib")
    back = SkillLibrary.load(tmp_path / "lib")
    assert back.skills.keys() == lib.skills.keys() and back.event_log == lib.event_log
    np.testing.assert_array_equal(back.skills["S"].theta, lib.skills["S"].theta)
    np.testing.assert_array_equal(
        back.skills["R"].forward_model.targets, lib.skills["R"].forward_model.targets
    )
    np.testing.assert_array_equal(back.exploration_tips["close"], lib.exploration_tips["close"])
    assert back.skills["R"].discovered_at_trial is None
    assert back.skills["S"].gate is None and back.skills["S"].parameters is back.skills["S"].theta
    for part in ("postures", "thetas"):
        np.testing.assert_array_equal(
            getattr(back.skills["R"].gate, part), getattr(lib.skills["R"].gate, part)
        )


def test_gated_primitives_run_the_one_practised_nearest_the_start():
    gate = _gate(np.random.default_rng(1))
    assert gate.primitives == 2
    np.testing.assert_array_equal(gate.at(np.full(7, 0.2)), gate.thetas[0])
    np.testing.assert_array_equal(gate.at(np.full(7, 0.8)), gate.thetas[1])
    np.testing.assert_array_equal(gate.at(np.full(7, 5.0)), gate.thetas[1])
    theta = np.arange(77.0)
    assert parameters_at(theta, np.zeros(7)) is theta  # an ungated skill: its theta


@pytest.mark.parametrize(
    "damage, message",
    [
        (lambda d: (d / "library.json").write_text("{not json"), "is corrupt"),
        (lambda d: (d / "arrays.npz").write_bytes(b"garbage"), "is corrupt"),
        (
            lambda d: (d / "library.json").write_text(json.dumps({"schema": "other/9"})),
            "has schema 'other/9'",
        ),
        (lambda d: (d / "arrays.npz").unlink(), "no skill library"),
    ],
)
def test_damaged_library_is_a_clear_error(tmp_path, damage, message):
    _library().save(tmp_path / "lib")
    damage(tmp_path / "lib")
    with pytest.raises(UserError, match=message):
        SkillLibrary.load(tmp_path / "lib")


def test_store_keys_and_reuse(tmp_path):
    cfg = load_config()
    key = library_key(cfg, 3, ["S"])
    assert key != library_key(cfg, 4, ["S"]) and key != library_key(cfg, 3, ["S", "N"])
    assert key == library_key(
        load_config(overrides=["lab.tests=3"]), 3, ["S"]
    )  # the lab is not free play
    assert key != library_key(load_config(overrides=["learning.search.updates=2"]), 3, ["S"])
    for learner in ("optimiser=random", "common_noise=false", "shape_directions=0"):
        # each learner setting stores its infants apart
        assert key != library_key(load_config(overrides=[f"learning.search.{learner}"]), 3, ["S"])
    store = RunStore(tmp_path / "store")
    assert store.get_library(key) is None
    store.put_library(key, _library())
    assert RunStore(tmp_path / "store").get_library(key).seed == 3


def test_store_from_another_schema_or_corrupt_is_refused(tmp_path):
    import sqlite3

    RunStore(tmp_path / "s")
    db = sqlite3.connect(tmp_path / "s" / "index.sqlite")
    db.execute("UPDATE meta SET value='99' WHERE key='schema'")
    db.commit()
    with pytest.raises(UserError, match="has schema 99"):
        RunStore(tmp_path / "s")
    (tmp_path / "t").mkdir()
    (tmp_path / "t" / "index.sqlite").write_bytes(b"this is not sqlite at all" * 100)
    with pytest.raises(UserError, match="unreadable"):
        RunStore(tmp_path / "t")


def test_an_unset_optional_setting_leaves_library_keys_as_they_were():
    cfg = load_config()
    assert cfg.learning.extrinsic.samples is None
    key = library_key(cfg, 3, ["S"])
    data = cfg.model_dump(mode="json")
    del data["learning"]["extrinsic"]["samples"]  # as if the setting did not exist
    from tooluse_cli.store import _library_key

    assert _library_key(data, 3, ["S"]) == key
    assert library_key(load_config(overrides=["learning.extrinsic.samples=16"]), 3, ["S"]) != key


def test_a_lab_setting_key_reads_back():
    from tooluse_cli.phases.lab import parse_setting_key, setting_key
    from tooluse_cli.study.designs import LabJob

    key = setting_key("planning", 50, ["R", "P", "S"], "far")
    assert key == "planning|50|P,R,S|far" == LabJob(3, ("P", "R", "S"), "planning", 50, "far").key()
    assert parse_setting_key(key) == ("planning", 50, ("P", "R", "S"), "far")


def _store_one(root, key, lib_dir, seed, barrier, out):
    """One writer (its own process): wait for the others at the barrier, then store its own
    library (seed `seed`) under `key`; report whether it was kept and what the store holds."""
    store = RunStore(root)
    library = dataclasses.replace(SkillLibrary.load(lib_dir), seed=seed)
    barrier.wait()
    kept = store.put_library(key, library)
    out.put((seed, kept, store.get_library(key).seed))


def test_two_writers_of_one_key_do_not_collide(tmp_path):
    """Commands learning one infant into one store at once (two terminals, a sweep's points
    side by side), released together at a barrier, each with a library of its own: all finish,
    exactly one copy is kept, intact, and every writer reads back that one."""
    import multiprocessing as mp

    ctx = mp.get_context("spawn")
    _library().save(tmp_path / "lib")
    for round_ in range(4):
        root, key = tmp_path / f"store{round_}", f"k{round_}"
        RunStore(root)
        barrier, out = ctx.Barrier(4), ctx.Queue()
        writers = [
            ctx.Process(target=_store_one, args=(root, key, tmp_path / "lib", seed, barrier, out))
            for seed in (3, 4, 5, 6)
        ]
        for w in writers:
            w.start()
        reports = [out.get(timeout=120) for _ in writers]
        for w in writers:
            w.join(timeout=60)
        kept = [seed for seed, was_kept, _ in reports if was_kept]
        assert len(kept) == 1 and {read for *_, read in reports} == set(kept), reports
        store = RunStore(root)
        assert store.check() == [] and store.get_library(key).seed == kept[0]
        assert not list((root / "libraries" / key).glob("*.tmp.*"))


HOLD_THE_LOCK = """
import sys, time
from tooluse_cli.store import RunStore
with RunStore(sys.argv[1]).key_lock(sys.argv[2]):
    print("held", flush=True)
    time.sleep(600)
"""


def test_a_held_key_lock_makes_a_writer_wait_and_a_killed_holder_releases_it(tmp_path):
    """One library key's lock across processes: two writers of different libraries wait while
    another process holds it, the holder's death (kill -9) releases it, and of the two racing
    writers exactly one copy is kept."""
    import subprocess
    import sys
    import threading

    root, key = tmp_path / "store", "k"
    RunStore(root)
    holder = subprocess.Popen(
        [sys.executable, "-c", HOLD_THE_LOCK, str(root), key], stdout=subprocess.PIPE, text=True
    )
    try:
        assert holder.stdout.readline().strip() == "held"
        first, second = _library(), dataclasses.replace(_library(), seed=4)
        kept = {}
        writers = [
            threading.Thread(
                target=lambda n=n, lib=lib: kept.update({n: RunStore(root).put_library(key, lib)})
            )
            for n, lib in (("first", first), ("second", second))
        ]
        for w in writers:  # both start while the lock is held: both must wait
            w.start()
        writers[0].join(timeout=1.0)
        assert all(w.is_alive() for w in writers) and RunStore(root).get_library(key) is None
        holder.kill()  # -9: no unlock runs
        for w in writers:
            w.join(timeout=30)
        assert not any(w.is_alive() for w in writers)
    finally:
        holder.kill()
        holder.wait()
    # of the two racing writers exactly one copy is kept, and it is the one stored
    assert sorted(kept.values()) == [False, True], kept
    winner = first if kept["first"] else second
    store = RunStore(root)
    assert store.get_library(key).seed == winner.seed
    assert store.keep_library(key, dataclasses.replace(_library(), seed=9)).seed == winner.seed
    assert store.check() == []


@pytest.mark.parametrize(
    "break_it, message",
    [
        (lambda m: m.update(skills=["S", "R"]), "skills: not a table"),
        (lambda m: m["skills"].update(S=3), "skill S: not a table"),
        (lambda m: m.update(provenance="x"), "provenance: not a table"),
    ],
)
def test_a_library_whose_tables_are_not_tables_is_corrupt(tmp_path, break_it, message):
    _library().save(tmp_path / "lib")
    meta = json.loads((tmp_path / "lib" / "library.json").read_text())
    break_it(meta)
    (tmp_path / "lib" / "library.json").write_text(json.dumps(meta))
    with pytest.raises(UserError, match=f"is corrupt: missing or bad {message}"):
        SkillLibrary.load(tmp_path / "lib")


def test_a_bug_in_loading_is_not_reported_as_a_corrupt_library(tmp_path, monkeypatch):
    _library().save(tmp_path / "lib")

    def buggy(cls, meta, arrays):
        return None.no_such_attribute

    monkeypatch.setattr(SkillLibrary, "_from", classmethod(buggy))
    with pytest.raises(AttributeError):
        SkillLibrary.load(tmp_path / "lib")
