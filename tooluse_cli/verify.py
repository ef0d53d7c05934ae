"""`tooluse verify`: one result against a reference, number by number.

Both are `summary.json` files of the same command (explore, test-lab, longitudinal, compare), or
directories holding one. Every number and value is compared except wall times and the
provenance; the provenance's differences (versions, code, config, machine) are reported beside
them, since they say why numbers may differ: the same config and seed give bit-identical
results on one machine, not across CPUs (docs/model.md, Reproducibility)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tooluse_cli.errors import UserError, read_user_text

# What identifies each command's summary (its top-level keys).
KINDS = {
    "compare": {"cross_section", "claims"},
    "longitudinal": {"curves", "design"},
    "test-lab": {"strategy", "success", "traces"},
    "explore": {"skills", "trials", "detectors"},
}
SKIPPED = {"provenance", "wall_s"}  # never compared value by value


@dataclass(frozen=True)
class Difference:
    path: str
    run: Any
    reference: Any

    @property
    def gap(self) -> float | None:
        if _is_number(self.run) and _is_number(self.reference):
            return abs(float(self.run) - float(self.reference))
        return None


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def load_summary(path: Path) -> tuple[dict, str]:
    """A summary.json (or a directory holding one) -> (its content, its kind)."""
    path = Path(path)
    if path.is_dir():
        path = path / "summary.json"
        if not path.exists():
            raise UserError(f"{path.parent}: no summary.json in it")
    try:
        data = json.loads(read_user_text(path, "result"))
    except (json.JSONDecodeError, RecursionError) as exc:
        raise UserError(f"result {path}: not a summary.json ({type(exc).__name__})") from None
    kind = next(
        (k for k, keys in KINDS.items() if isinstance(data, dict) and keys <= set(data)), None
    )
    if kind is None:
        raise UserError(
            f"result {path}: not the summary of explore, test-lab, longitudinal or compare"
        )
    return data, kind


def differences(run, reference, tolerance: float, path: str = "") -> list[Difference]:
    """Every leaf where the two differ beyond `tolerance` (numbers) or at all (anything else);
    a key or list item present in one only is a difference too."""
    if isinstance(run, dict) and isinstance(reference, dict):
        out = []
        for key in sorted(set(run) | set(reference), key=str):
            if key in SKIPPED:
                continue
            where = f"{path}.{key}" if path else str(key)
            if key not in run or key not in reference:
                out.append(
                    Difference(where, run.get(key, "(absent)"), reference.get(key, "(absent)"))
                )
            else:
                out += differences(run[key], reference[key], tolerance, where)
        return out
    if isinstance(run, list) and isinstance(reference, list):
        if len(run) != len(reference):
            return [Difference(f"{path} (length)", len(run), len(reference))]
        return [
            d
            for i, (a, b) in enumerate(zip(run, reference))
            for d in differences(a, b, tolerance, f"{path}[{i}]")
        ]
    if _is_number(run) and _is_number(reference):
        a, b = float(run), float(reference)
        same = (a == b) or (math.isfinite(a) and math.isfinite(b) and abs(a - b) <= tolerance)
        return [] if same else [Difference(path, run, reference)]
    return [] if run == reference else [Difference(path, run, reference)]


def provenance_differences(run: dict, reference: dict) -> list[Difference]:
    """What differs in how the two were made: versions, code, config hash and values, machine."""
    a, b = run.get("provenance") or {}, reference.get("provenance") or {}
    out = []
    for part in ("versions", "code", "kernels", "machine", "config_hash"):
        out += differences({part: a.get(part)}, {part: b.get(part)}, 0.0)
    if a.get("config_hash") != b.get("config_hash"):
        out += [
            Difference(f"config.{d.path}", d.run, d.reference)
            for d in differences(a.get("config") or {}, b.get("config") or {}, 0.0)
        ]
    return out
