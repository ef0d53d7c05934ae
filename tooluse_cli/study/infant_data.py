"""Infant data: the statements shipped with tooluse (no invented numbers), and user-supplied
digitised curves in a documented CSV schema.

CSV schema (header required, one row per point):
    design,age_months,condition,success,se,infant
    cross-section,14,far,0.0,0.0,
    longitudinal,18,far,0.6,,A
- design: `cross-section` or `longitudinal`; condition: `close` or `far`;
- age_months: integer; success: mean success rate in [0, 1];
- se: standard error (may be empty); infant: an identifier, required for longitudinal rows.
"""

from __future__ import annotations

import csv
import io
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from tooluse_cli.errors import UserError, read_user_text

COLUMNS = ("design", "age_months", "condition", "success", "se", "infant")
DESIGNS = ("cross-section", "longitudinal")
CONDITIONS = ("close", "far")


def reference() -> dict:
    """The shipped statements and their provenance (tooluse_cli/data/infants.toml)."""
    return tomllib.loads(resources.files("tooluse_cli").joinpath("data/infants.toml").read_text())


@dataclass(frozen=True)
class Point:
    design: str
    age_months: int
    condition: str
    success: float
    se: float | None
    infant: str | None


def load_csv(path: Path) -> list[Point]:
    """Digitised infant data; any row that does not fit the schema is an error naming it."""
    text = read_user_text(path, "infant data")
    try:
        rows = list(csv.DictReader(io.StringIO(text, newline="")))
        header = tuple(rows[0].keys()) if rows else ()
    except csv.Error as exc:
        raise UserError(f"infant data {path}: not a CSV file ({exc})") from None
    if header[: len(COLUMNS)] != COLUMNS:
        raise UserError(f"infant data {path}: header must be {','.join(COLUMNS)}")
    points = []
    for n, row in enumerate(rows, start=2):
        where = f"infant data {path}, line {n}"
        try:
            p = Point(
                row["design"].strip(),
                int(row["age_months"]),
                row["condition"].strip(),
                float(row["success"]),
                float(row["se"]) if row["se"].strip() else None,
                row["infant"].strip() or None,
            )
        except (TypeError, ValueError, AttributeError):
            raise UserError(
                f"{where}: age_months must be an integer and success, se numbers"
            ) from None
        if p.design not in DESIGNS or p.condition not in CONDITIONS:
            raise UserError(
                f"{where}: design must be one of {DESIGNS}, condition one of {CONDITIONS}"
            )
        if not 0.0 <= p.success <= 1.0:
            raise UserError(f"{where}: success {p.success} is outside [0, 1]")
        if p.se is not None and not 0.0 <= p.se <= 1.0:
            raise UserError(f"{where}: se {p.se} is outside [0, 1]")
        if not 0 <= p.age_months <= 1200:
            raise UserError(f"{where}: age_months {p.age_months} is outside [0, 1200]")
        if p.design == "longitudinal" and p.infant is None:
            raise UserError(f"{where}: longitudinal rows need an infant identifier")
        points.append(p)
    if not points:
        raise UserError(f"infant data {path}: no rows")
    return points


def group_curve(points: list[Point], condition: str = "far") -> dict[int, float]:
    """The cross-section curve: age -> success for one condition."""
    return {
        p.age_months: p.success
        for p in sorted(points, key=lambda p: p.age_months)
        if p.design == "cross-section" and p.condition == condition
    }
