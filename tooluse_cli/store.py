"""The run store: an embedded SQLite index plus plain-data artifacts under one directory.

A skill library is keyed by everything it depends on (seed, detector set, the config sections
that shape free play, the code version), so every command that needs the same infant reuses it
instead of learning it again; a lab result by its library, the lab settings and the job. An
artifact is written completely before its index row, and an infant's results are committed in
one transaction, so an interrupted run leaves either a finished entry or none.

What is read back is checked, never trusted: a library must load and validate, and match the
content hash its index row recorded; a lab result must have the fields and ranges the analysis
reads. A bad entry is an error that names it and says how to recover (`tooluse store forget`),
never silently recomputed over. A library written but not indexed (a run killed between the
two, or a lost index) is adopted when its content reproduces its key."""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import json
import math
import shutil
import sqlite3
import sys
from datetime import datetime, timezone
from pathlib import Path

from tooluse_cli import __version__
from tooluse_cli.config import Config
from tooluse_cli.errors import UserError
from tooluse_cli.mind.library import SCHEMA as LIBRARY_SCHEMA
from tooluse_cli.mind.library import SkillLibrary

STORE_SCHEMA = 2
DEFAULT_STORE = Path("tooluse-runs")
# What free play depends on (not seed-like study settings, not the lab).
LIBRARY_SECTIONS = (
    "physics",
    "camera",
    "scene",
    "perception",
    "trial",
    "learning",
    "conditions",
    "hooked_starts",
    "moved_starts",
)


def library_key(cfg: Config, seed: int, detectors) -> str:
    return _library_key(cfg.model_dump(mode="json"), seed, detectors)


def _without_unset(data):
    """The settings without those left unset (None): an optional setting added later leaves the
    keys of the libraries learned before it unchanged."""
    if isinstance(data, dict):
        return {k: _without_unset(v) for k, v in data.items() if v is not None}
    return data


def _library_key(config_data: dict, seed: int, detectors) -> str:
    payload = {
        "seed": seed,
        "detectors": sorted(detectors),
        "schema": LIBRARY_SCHEMA,
        "version": __version__,
        **_without_unset({k: config_data[k] for k in LIBRARY_SECTIONS}),
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:20]


def content_digest(directory: Path) -> str:
    """sha256 over a stored library's two files (what the index records and checks)."""
    h = hashlib.sha256()
    for name in ("library.json", "arrays.npz"):
        h.update((directory / name).read_bytes())
    return h.hexdigest()


def check_lab_result(result) -> None:
    """ValueError unless a stored lab result has what the analysis reads."""
    ok = (
        isinstance(result, dict)
        and isinstance(result.get("seed"), int)
        and isinstance(result.get("success"), (int, float))
        and math.isfinite(result["success"])
        and 0.0 <= result["success"] <= 1.0
        and isinstance(result.get("skills"), list)
        and all(isinstance(k, str) for k in result["skills"])
    )
    m = result.get("mean_actions_to_success") if isinstance(result, dict) else None
    if not ok or not (m is None or (isinstance(m, (int, float)) and math.isfinite(m) and m >= 0)):
        raise ValueError("fields or ranges")


def lab_result_key(cfg: Config, lib_key: str, job_key: str) -> str:
    payload = {
        "library": lib_key,
        "lab": cfg.model_dump(mode="json")["lab"],
        "far": cfg.lab_far_condition,
        "job": job_key,
        "version": __version__,
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:24]


class RunStore:
    def __init__(self, root: Path = DEFAULT_STORE):
        self.root = Path(root)
        try:
            (self.root / "libraries").mkdir(parents=True, exist_ok=True)
            self._db = sqlite3.connect(self.root / "index.sqlite", timeout=60)
            # One transaction holding the write lock: two commands opening a new store at once
            # create it once.
            self._db.execute("BEGIN IMMEDIATE")
            try:
                self._create()
                self._db.commit()
            except BaseException:
                self._db.rollback()
                raise
            indexed = {r[0] for r in self._db.execute("SELECT key FROM libraries")}
        except sqlite3.DatabaseError as exc:
            raise UserError(f"run store {self.root} is unreadable: {exc}") from None
        except OSError as exc:
            raise UserError(
                f"run store {self.root} cannot be opened: {exc.strerror or exc}"
            ) from None
        unindexed = [k for k in self.stored_dirs() if k not in indexed]
        if unindexed:
            print(
                f"note: run store {self.root}: {len(unindexed)} stored libraries are not in its "
                f"index (an interrupted run, or a lost index); each is checked and adopted when "
                f"needed",
                file=sys.stderr,
            )

    def _create(self) -> None:
        self._db.execute("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT)")
        self._db.execute(
            "CREATE TABLE IF NOT EXISTS libraries (key TEXT PRIMARY KEY, "
            "seed INTEGER, detectors TEXT, created TEXT, version TEXT, digest TEXT)"
        )
        self._db.execute(
            "CREATE TABLE IF NOT EXISTS lab_results (key TEXT PRIMARY KEY, "
            "library TEXT, seed INTEGER, job TEXT, result TEXT, created TEXT, "
            "version TEXT)"
        )
        self._db.execute("INSERT OR IGNORE INTO meta VALUES ('schema', ?)", (str(STORE_SCHEMA),))
        row = self._db.execute("SELECT value FROM meta WHERE key='schema'").fetchone()
        if row[0] != str(STORE_SCHEMA):
            raise UserError(
                f"run store {self.root} has schema {row[0]}, this tooluse "
                f"reads schema {STORE_SCHEMA}; use another --store"
            )
        columns = [r[1] for r in self._db.execute("PRAGMA table_info(libraries)")]
        if "digest" not in columns:  # stores written before digests: rows stay unhashed
            self._db.execute("ALTER TABLE libraries ADD COLUMN digest TEXT")

    def library_dir(self, key: str) -> Path:
        return self.root / "libraries" / key

    def stored_dirs(self) -> list[str]:
        """Keys of the complete library directories (library.json is written last)."""
        return sorted(p.parent.name for p in (self.root / "libraries").glob("*/library.json"))

    def _forget_hint(self, key: str) -> str:
        return (
            f"remove it with `tooluse store forget {key} --store {self.root}` and rerun to "
            "relearn it"
        )

    def get_library(self, key: str) -> SkillLibrary | None:
        """The stored library `key`, checked; None when there is none (a directory an
        interrupted write left without its library.json holds nothing finished)."""
        row = self._db.execute("SELECT seed, digest FROM libraries WHERE key=?", (key,)).fetchone()
        directory = self.library_dir(key)
        if row is None:
            return self._adopt(key) if (directory / "library.json").exists() else None
        where = f"run store {self.root}: library {key} (infant {row[0]})"
        if not (directory / "library.json").exists():
            raise UserError(
                f"{where} is indexed but {directory / 'library.json'} is missing; "
                f"{self._forget_hint(key)}"
            )
        try:
            library = SkillLibrary.load(directory)
        except UserError as exc:
            raise UserError(f"{where}: {exc}; {self._forget_hint(key)}") from None
        if row[1] is not None and content_digest(directory) != row[1]:
            raise UserError(
                f"{where} differs from what was stored (content hash): it was changed "
                f"or damaged; {self._forget_hint(key)}"
            )
        return library

    def _adopt(self, key: str) -> SkillLibrary:
        """A complete but unindexed library: indexed if it loads and reproduces its key."""
        directory = self.library_dir(key)
        try:
            library = SkillLibrary.load(directory)
            genuine = (
                _library_key(library.provenance["config"], library.seed, library.detectors) == key
            )
        except (UserError, KeyError, TypeError) as exc:
            raise UserError(
                f"run store {self.root}: {directory} is not indexed and does not load "
                f"({exc}); {self._forget_hint(key)}"
            ) from None
        if not genuine:
            raise UserError(
                f"run store {self.root}: {directory} is not indexed and its content does "
                f"not reproduce its key; {self._forget_hint(key)}"
            )
        with self._db:
            self._index_library(key, library)
        print(
            f"note: run store {self.root}: library {key} (infant {library.seed}) was stored but "
            "not "
            f"indexed; checked and adopted",
            file=sys.stderr,
        )
        return library

    def _index_library(self, key: str, library: SkillLibrary) -> None:
        now = datetime.now(timezone.utc).isoformat(timespec="seconds")
        self._db.execute(
            "INSERT OR REPLACE INTO libraries (key, seed, detectors, created, version, digest) "
            "VALUES (?, ?, ?, ?, ?, ?)",
            (
                key,
                library.seed,
                ",".join(library.detectors),
                now,
                __version__,
                content_digest(self.library_dir(key)),
            ),
        )

    def forget(self, key: str) -> list[str]:
        """Remove a library (its directory, index row and lab results) or one lab result.
        -> what was removed."""
        removed = []
        with self._db:
            if self._db.execute("DELETE FROM libraries WHERE key=?", (key,)).rowcount:
                removed.append(f"library {key}")
            n = self._db.execute(
                "DELETE FROM lab_results WHERE library=? OR key=?", (key, key)
            ).rowcount
            if n:
                removed.append(f"{n} lab result{'s' if n > 1 else ''}")
        if self.library_dir(key).exists():
            shutil.rmtree(self.library_dir(key))
            removed.append(f"directory {self.library_dir(key)}")
        return removed

    def check(self) -> list[tuple[str, str]]:
        """Every entry checked as a run would read it: [(key, problem)] ("" problems: none)."""
        problems = []
        keys = {r[0] for r in self._db.execute("SELECT key FROM libraries")} | set(
            self.stored_dirs()
        )
        for key in sorted(keys):
            try:
                self.get_library(key)
            except UserError as exc:
                problems.append((key, str(exc)))
        for key, text in self._db.execute("SELECT key, result FROM lab_results").fetchall():
            try:
                check_lab_result(json.loads(text))
            except (ValueError, RecursionError, TypeError):
                problems.append((key, f"lab result {key} is corrupt; {self._forget_hint(key)}"))
        return problems

    def put_library(self, key: str, library: SkillLibrary) -> bool:
        """-> False when another command had stored it first (`put_infant`)."""
        return self.put_infant(key, library, {})

    def keep_library(self, key: str, library: SkillLibrary) -> SkillLibrary:
        """Store a library just learned; -> the stored copy: this one, or the one another command
        stored under the same key first (the same infant: the first kept)."""
        return library if self.put_library(key, library) else self.get_library(key)

    def lab_result_count(self) -> int:
        return self._db.execute("SELECT COUNT(*) FROM lab_results").fetchone()[0]

    def lab_results(self, keys) -> dict[str, dict]:
        """The stored results among `keys` (result key -> result)."""
        keys = list(keys)
        found = {}
        for i in range(0, len(keys), 500):
            chunk = keys[i : i + 500]
            rows = self._db.execute(
                f"SELECT key, result FROM lab_results WHERE key IN ({','.join('?' * len(chunk))})",
                chunk,
            ).fetchall()
            for key, text in rows:
                try:
                    found[key] = json.loads(text)
                    check_lab_result(found[key])
                except (ValueError, RecursionError, TypeError):
                    raise UserError(
                        f"run store {self.root}: lab result {key} is corrupt; "
                        f"{self._forget_hint(key)}"
                    ) from None
        return found

    def put_infant(
        self, lib_key: str, library: SkillLibrary | None, results: dict[str, tuple[str, dict]]
    ) -> bool:
        """A new library (when given) and lab results {result key: (job, result)}, committed
        together: an infant is either finished in the store or absent. -> False when another
        command had stored the library first (the store keeps that copy), else True."""
        now = datetime.now(timezone.utc).isoformat(timespec="seconds")
        with self.key_lock(lib_key) if library is not None else contextlib.nullcontext():
            # Two commands that learned one infant (same key, same numbers): the first to
            # finish stores it, the other keeps that one.
            first = (
                library is None
                or self._db.execute("SELECT 1 FROM libraries WHERE key=?", (lib_key,)).fetchone()
                is None
            )
            if library is not None and first:
                library.save(self.library_dir(lib_key))
            self._commit(lib_key, library if first else None, results, now)
        return first

    @contextlib.contextmanager
    def key_lock(self, key: str):
        """An exclusive lock on one library key across processes (released if one dies)."""
        locks = self.root / "locks"  # beside libraries/, which holds library directories only
        locks.mkdir(exist_ok=True)
        with open(locks / f"{key}.lock", "a") as handle:
            fcntl.flock(handle, fcntl.LOCK_EX)
            try:
                yield
            finally:
                fcntl.flock(handle, fcntl.LOCK_UN)

    def _commit(self, lib_key: str, library, results, now: str) -> None:
        with self._db:
            if library is not None:
                self._index_library(lib_key, library)
            self._db.executemany(
                "INSERT OR REPLACE INTO lab_results VALUES (?, ?, ?, ?, ?, ?, ?)",
                [
                    (key, lib_key, int(res["seed"]), job, json.dumps(res), now, __version__)
                    for key, (job, res) in results.items()
                ],
            )
