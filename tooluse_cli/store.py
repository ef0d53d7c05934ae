"""The run store: an embedded SQLite index plus plain-data artifacts under one directory.

A skill library is keyed by everything it depends on (seed, detector set, the config sections
that shape free play, the code version), so every command that needs the same infant reuses it
instead of learning it again; a lab result by its library, the lab settings and the job. An
artifact is written completely before its index row, and an infant's results are committed in
one transaction, so an interrupted run leaves either a finished entry or none."""
from __future__ import annotations

import hashlib
import json
import sqlite3
from datetime import datetime, timezone
from pathlib import Path

from tooluse_cli import __version__
from tooluse_cli.config import Config
from tooluse_cli.errors import UserError
from tooluse_cli.mind.library import SCHEMA as LIBRARY_SCHEMA, SkillLibrary

STORE_SCHEMA = 2
DEFAULT_STORE = Path("tooluse-runs")
# What free play depends on (not seed-like study settings, not the lab).
LIBRARY_SECTIONS = ("physics", "camera", "scene", "perception", "trial", "learning", "conditions",
                    "hooked_starts")


def library_key(cfg: Config, seed: int, detectors) -> str:
    data = cfg.model_dump(mode="json")
    payload = {"seed": seed, "detectors": sorted(detectors), "schema": LIBRARY_SCHEMA,
               "version": __version__, **{k: data[k] for k in LIBRARY_SECTIONS}}
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:20]


def lab_result_key(cfg: Config, lib_key: str, job_key: str) -> str:
    payload = {"library": lib_key, "lab": cfg.model_dump(mode="json")["lab"],
               "far": cfg.lab_far_condition, "job": job_key, "version": __version__}
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:24]


class RunStore:
    def __init__(self, root: Path = DEFAULT_STORE):
        self.root = Path(root)
        try:
            (self.root / "libraries").mkdir(parents=True, exist_ok=True)
            self._db = sqlite3.connect(self.root / "index.sqlite", timeout=60)
            self._db.execute("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT)")
            self._db.execute("CREATE TABLE IF NOT EXISTS libraries (key TEXT PRIMARY KEY, "
                             "seed INTEGER, detectors TEXT, created TEXT, version TEXT)")
            self._db.execute("CREATE TABLE IF NOT EXISTS lab_results (key TEXT PRIMARY KEY, "
                             "library TEXT, seed INTEGER, job TEXT, result TEXT, created TEXT, "
                             "version TEXT)")
            row = self._db.execute("SELECT value FROM meta WHERE key='schema'").fetchone()
            if row is None:
                self._db.execute("INSERT INTO meta VALUES ('schema', ?)", (str(STORE_SCHEMA),))
                self._db.commit()
            elif row[0] != str(STORE_SCHEMA):
                raise UserError(f"run store {self.root} has schema {row[0]}, this tooluse "
                                f"reads schema {STORE_SCHEMA}; use another --store")
        except sqlite3.DatabaseError as exc:
            raise UserError(f"run store {self.root} is unreadable: {exc}") from None
        except OSError as exc:
            raise UserError(f"run store {self.root} cannot be opened: {exc.strerror or exc}") from None

    def library_dir(self, key: str) -> Path:
        return self.root / "libraries" / key

    def get_library(self, key: str) -> SkillLibrary | None:
        row = self._db.execute("SELECT key FROM libraries WHERE key=?", (key,)).fetchone()
        return SkillLibrary.load(self.library_dir(key)) if row else None

    def put_library(self, key: str, library: SkillLibrary) -> None:
        self.put_infant(key, library, {})

    def lab_results(self, keys) -> dict[str, dict]:
        """The stored results among `keys` (result key -> result)."""
        keys = list(keys)
        found = {}
        for i in range(0, len(keys), 500):
            chunk = keys[i:i + 500]
            rows = self._db.execute(f"SELECT key, result FROM lab_results WHERE key IN "
                                    f"({','.join('?' * len(chunk))})", chunk).fetchall()
            for key, text in rows:
                try:
                    found[key] = json.loads(text)
                except json.JSONDecodeError:
                    raise UserError(f"run store {self.root}: lab result {key} is corrupt") from None
        return found

    def put_infant(self, lib_key: str, library: SkillLibrary | None,
                   results: dict[str, tuple[str, dict]]) -> None:
        """A new library (when given) and lab results {result key: (job, result)}, committed
        together: an infant is either finished in the store or absent."""
        now = datetime.now(timezone.utc).isoformat(timespec="seconds")
        if library is not None:
            library.save(self.library_dir(lib_key))
        with self._db:
            if library is not None:
                self._db.execute("INSERT OR REPLACE INTO libraries VALUES (?, ?, ?, ?, ?)",
                                 (lib_key, library.seed, ",".join(library.detectors), now, __version__))
            self._db.executemany(
                "INSERT OR REPLACE INTO lab_results VALUES (?, ?, ?, ?, ?, ?, ?)",
                [(key, lib_key, int(res["seed"]), job, json.dumps(res), now, __version__)
                 for key, (job, res) in results.items()])
