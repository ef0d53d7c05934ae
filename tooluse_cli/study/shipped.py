"""The paper infants, shipped: the skill libraries of the paper study's ten longitudinal
infants (seeds 0-9, every detector), learned at the defaults and kept with the package, so that
the study's first run spends its time in the lab instead of free play.

A library is taken from here only under its exact key (`store.library_key`: the seed, the
detectors, the library schema, the package version and every setting free play depends on),
which is the key the study would store a fresh learn of it under; a library learned again is
bit-identical (the same seed and config give the same library on any x86-64 CPU with FMA3,
docs/model.md, Reproducibility). When the defaults change, the keys no longer match and the
study learns the infants itself: `tooluse store ship` re-makes the set (README)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from tooluse_cli.mind.library import SkillLibrary

ROOT = Path(__file__).parents[1] / "data" / "paper_infants"
MANIFEST = "manifest.json"
# The infants and profile the set holds (the paper study's longitudinal group).
PROFILE, SEEDS = "paper", tuple(range(10))


def manifest(root: Path | None = None) -> dict:
    """{"infants": {seed: {"key", "detectors"}}, "provenance": ...}; empty when none shipped."""
    path = (root or ROOT) / MANIFEST
    if not path.exists():
        return {"infants": {}}
    return json.loads(path.read_text())


def lookup(
    keys: dict[int, str], root: Path | None = None
) -> tuple[dict[int, SkillLibrary], list[int]]:
    """The shipped libraries for {seed: library key}. -> (the libraries whose key matches
    exactly, by seed; the seeds the set holds under another key: learned under other
    settings, never used)."""
    root = root or ROOT
    shipped = {int(seed): entry["key"] for seed, entry in manifest(root)["infants"].items()}
    found, stale = {}, []
    for seed, key in keys.items():
        if seed not in shipped:
            continue
        if shipped[seed] != key:
            stale.append(seed)
            continue
        found[seed] = SkillLibrary.load(root / key)
    return found, stale


def ship(
    libraries: dict[int, tuple[str, SkillLibrary]], provenance: dict, root: Path | None = None
) -> None:
    """Replace the shipped set with {seed: (key, library)}."""
    root = root or ROOT
    if root.exists():
        shutil.rmtree(root)
    root.mkdir(parents=True)
    infants = {}
    for seed, (key, library) in sorted(libraries.items()):
        library.save(root / key)
        infants[str(seed)] = {"key": key, "detectors": library.detectors}
    (root / MANIFEST).write_text(
        json.dumps({"infants": infants, "provenance": provenance}, indent=1) + "\n"
    )
