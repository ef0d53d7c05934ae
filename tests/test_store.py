"""The run store under damage: every corruption of an index or an artifact is either repaired
(a finished library the index lost is checked and adopted) or an error that names the entry and
how to recover; nothing bad is loaded and used, nothing is silently recomputed over."""

import json
import sqlite3
import subprocess
import sys

import numpy as np
import pytest

from tooluse_cli.errors import UserError
from tooluse_cli.store import RunStore, library_key

pytestmark = pytest.mark.sim  # every test here runs Drake or the CLI (tests/conftest.py)


@pytest.fixture()
def stored(tiny_cfg, tiny_library, tmp_path):
    """A store holding the tiny infant's library under its real key, and one lab result."""
    from tests.settings import TINY_DETECTORS, TINY_SEED

    key = library_key(tiny_cfg, TINY_SEED, TINY_DETECTORS)
    store = RunStore(tmp_path / "store")
    result = {
        "seed": TINY_SEED,
        "skills": ["P", "R"],
        "success": 0.5,
        "mean_actions_to_success": 2.0,
    }
    store.put_infant(key, tiny_library, {"res1": ("job", result)})
    return tmp_path / "store", key


def db(root):
    return sqlite3.connect(root / "index.sqlite")


def meta(root, key):
    return root / "libraries" / key / "library.json"


def reopen(root):
    return RunStore(root)


def test_an_intact_store_reads_back_what_was_written(stored, tiny_library):
    root, key = stored
    store = reopen(root)
    lib = store.get_library(key)
    assert lib.trials == tiny_library.trials and sorted(lib.skills) == sorted(tiny_library.skills)
    assert store.lab_results(["res1"])["res1"]["success"] == 0.5
    assert store.check() == []


@pytest.mark.parametrize("damage", ["empty index", "row deleted", "table dropped"])
def test_a_finished_library_the_index_lost_is_adopted(stored, damage, capsys):
    root, key = stored
    if damage == "empty index":
        (root / "index.sqlite").write_bytes(b"")
    else:
        with db(root) as c:
            c.execute(
                "DELETE FROM libraries" if damage == "row deleted" else "DROP TABLE libraries"
            )
    store = reopen(root)
    assert "1 stored libraries are not in its index" in capsys.readouterr().err
    lib = store.get_library(key)  # checked and indexed again, not relearned
    assert lib is not None and "checked and adopted" in capsys.readouterr().err
    assert db(root).execute("SELECT digest FROM libraries WHERE key=?", (key,)).fetchone()[0]
    assert reopen(root).get_library(key) is not None and capsys.readouterr().err == ""


def test_an_interrupted_write_leaves_nothing_finished(stored):
    root, key = stored
    with db(root) as c:
        c.execute("DELETE FROM libraries")
    meta(root, key).rename(
        meta(root, key).with_name("library.tmp.json")
    )  # killed before the rename
    assert reopen(root).get_library(key) is None  # nothing finished there: learned again


def test_a_library_under_a_key_it_does_not_reproduce_is_refused(stored):
    root, key = stored
    with db(root) as c:
        c.execute("DELETE FROM libraries")
    (root / "libraries" / key).rename(root / "libraries" / "0123456789abcdef0123")
    with pytest.raises(
        UserError, match="does not reproduce its key; remove it with `tooluse store forget"
    ):
        reopen(root).get_library("0123456789abcdef0123")


def _edit_meta(root, key, change):
    data = json.loads(meta(root, key).read_text())
    change(data)
    meta(root, key).write_text(json.dumps(data))


def _edit_arrays(root, key, change):
    path = root / "libraries" / key / "arrays.npz"
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    change(arrays)
    np.savez_compressed(path, **arrays)


def _nan_affordance(a):
    name = next(k for k in a if k.startswith("affordance/") and k.endswith("/targets"))
    a[name] = np.full_like(a[name], np.nan)


DAMAGE = {
    "truncated arrays": (
        lambda r, k: (r / "libraries" / k / "arrays.npz").write_bytes(
            (r / "libraries" / k / "arrays.npz").read_bytes()[:200]
        ),
        "is corrupt",
    ),
    "missing arrays": (
        lambda r, k: (r / "libraries" / k / "arrays.npz").unlink(),
        "no skill library",
    ),
    "missing library.json": (lambda r, k: meta(r, k).unlink(), "is indexed but .* is missing"),
    "json not json": (lambda r, k: meta(r, k).write_text("{"), "is corrupt"),
    "deeply nested json": (
        lambda r, k: meta(r, k).write_text("[" * 100000 + "]" * 100000),
        "is corrupt",
    ),
    "skills a list": (lambda r, k: _edit_meta(r, k, lambda d: d.update(skills=[])), "is corrupt"),
    "trials a string": (
        lambda r, k: _edit_meta(r, k, lambda d: d.update(trials="many")),
        "is corrupt",
    ),
    "rate above 1": (
        lambda r, k: _edit_meta(r, k, lambda d: d["skills"]["R"]["success"].update(close=2.0)),
        "success rates of R",
    ),
    "theta wrong shape": (
        lambda r, k: _edit_arrays(r, k, lambda a: a.update({"theta/R": a["theta/R"][:5]})),
        "theta of R",
    ),
    "nan affordance": (lambda r, k: _edit_arrays(r, k, _nan_affordance), "affordance targets"),
}


@pytest.mark.parametrize("name", sorted(DAMAGE))
def test_a_damaged_library_is_an_error_naming_it_and_the_way_out(stored, name):
    root, key = stored
    damage, message = DAMAGE[name]
    with db(root) as c:  # the structural checks, not only the hash, must catch each
        c.execute("UPDATE libraries SET digest=NULL")
    damage(root, key)
    with pytest.raises(UserError, match=message) as err:
        reopen(root).get_library(key)
    assert f"tooluse store forget {key}" in str(err.value) and "\n" not in str(err.value)


def test_a_library_changed_after_it_was_stored_fails_its_content_hash(stored):
    root, key = stored
    _edit_meta(root, key, lambda d: d.update(wall_s=d["wall_s"] + 1))  # still a valid library
    with pytest.raises(UserError, match=r"differs from what was stored \(content hash\)"):
        reopen(root).get_library(key)


@pytest.mark.parametrize(
    "text",
    [
        '"just a string"',
        '{"seed": 1, "skills": [], "success": "high"}',
        '{"seed": 1, "skills": [], "success": NaN}',
        "[" * 100000,
        "{",
    ],
)
def test_a_damaged_lab_result_is_an_error(stored, text):
    root, key = stored
    with db(root) as c:
        c.execute("UPDATE lab_results SET result=? WHERE key='res1'", (text,))
    with pytest.raises(
        UserError, match="lab result res1 is corrupt; remove it with `tooluse store forget res1"
    ):
        reopen(root).lab_results(["res1"])


def test_an_index_that_is_not_a_database_is_an_error(stored):
    root, _ = stored
    (root / "index.sqlite").write_bytes(b"this is not sqlite" * 100)
    with pytest.raises(UserError, match="is unreadable"):
        reopen(root)


def test_store_check_and_forget_from_the_command_line(stored):
    root, key = stored

    def tooluse(*args):
        return subprocess.run(
            [sys.executable, "-m", "tooluse_cli", *args],
            capture_output=True,
            text=True,
            timeout=120,
        )

    ok = tooluse("store", "check", "--store", str(root))
    assert ok.returncode == 0 and "1 libraries, 1 lab results, 0 bad" in ok.stdout
    _edit_meta(root, key, lambda d: d.update(wall_s=d["wall_s"] + 1))
    bad = tooluse("store", "check", "--store", str(root))
    assert bad.returncode == 1 and "content hash" in bad.stdout and "1 bad" in bad.stdout
    lab = tooluse("test-lab", "--library", key, "--store", str(root))
    assert lab.returncode == 2 and len(lab.stderr.strip().splitlines()) == 1
    gone = tooluse("store", "forget", key, "--store", str(root))
    assert gone.returncode == 0 and "library" in gone.stdout and "1 lab result" in gone.stdout
    assert not (root / "libraries" / key).exists()
    assert tooluse("store", "check", "--store", str(root)).returncode == 0
    again = tooluse("store", "forget", key, "--store", str(root))
    assert again.returncode == 2 and f"has no entry '{key}'" in again.stderr
