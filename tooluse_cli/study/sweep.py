"""`tooluse sweep`: one measure over a grid of settings, to see how far the conclusions hold.

A point is one combination of the varied values (and a first seed). Each point's config is the
command's (profile < file < --set) with the point's values on top, so a key or value `--set`
refuses is refused here, for every point, before any work. Points run one after the other
through the run store: what two points share (a library whose key a lab-only setting does not
touch, a lab job) is computed once, and a finished point is kept in the output directory, so
an interrupted sweep resumes where it stopped. The measures: `routes` (the two-step structure
per infant), `lab` (the lab's targets), `study` (the claims of `compare`), each judged by the
point's `claims.*` (study/measures.py)."""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tooluse_cli import events
from tooluse_cli.config import Config, config_to_dict, load_config, parse_override
from tooluse_cli.errors import ConfigError, UserError

MEASURES = ("routes", "lab", "study")


@dataclass(frozen=True)
class Point:
    settings: tuple[tuple[str, str], ...]  # (key, value as written)
    first_seed: int

    @property
    def overrides(self) -> list[str]:
        return [f"{k}={v}" for k, v in self.settings]

    @property
    def label(self) -> str:
        parts = [f"{k}={v}" for k, v in self.settings] + [f"first_seed={self.first_seed}"]
        return ", ".join(parts)


def split_values(text: str) -> list[str]:
    """`a,b,[1,2],"x,y"` -> ['a', 'b', '[1,2]', '"x,y"']: commas inside brackets, braces or
    quotes belong to a value (a TOML list or string)."""
    out, depth, quote, cur = [], 0, None, []
    for ch in text:
        if quote:
            quote = None if ch == quote else quote
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            out.append("".join(cur).strip())
            cur = []
            continue
        cur.append(ch)
    out.append("".join(cur).strip())
    return out


def parse_vary(item: str) -> tuple[str, list[str]]:
    """`--vary KEY=V1,V2,...` -> (KEY, [V1, V2, ...]); one error line for anything malformed."""
    key, sep, raw = item.partition("=")
    key = key.strip()
    if not sep or not key or not raw.strip():
        raise UserError(
            f"--vary {item!r}: expected KEY=V1,V2,... (e.g. learning.motor_noise.weight=0.025,0.1)"
        )
    values = split_values(raw)
    if any(v == "" for v in values):
        raise UserError(f"--vary {item!r}: an empty value")
    if len(set(values)) != len(values):
        raise UserError(f"--vary {item!r}: a value given twice")
    parse_override(f"{key}={values[0]}")  # the --set reader's own errors
    return key, values


def parse_seeds(text: str | None, default: int) -> list[int]:
    if text is None:
        return [default]
    try:
        seeds = [int(s) for s in split_values(text)]
    except ValueError:
        raise UserError(f"--first-seed {text!r}: give comma-separated whole numbers") from None
    if any(s < 0 or s > 2**32 - 1001 for s in seeds) or len(set(seeds)) != len(seeds):
        raise UserError(f"--first-seed {text!r}: each seed once, from 0 to {2**32 - 1001}")
    return seeds


def grid(varies: list[tuple[str, list[str]]], seeds: list[int]) -> list[Point]:
    keys = [k for k, _ in varies]
    if len(set(keys)) != len(keys):
        raise UserError(f"--vary: key {next(k for k in keys if keys.count(k) > 1)!r} given twice")
    combos = itertools.product(*[[(k, v) for v in vs] for k, vs in varies]) if varies else [()]
    return [Point(tuple(c), s) for c in combos for s in seeds]


@dataclass(frozen=True)
class Plan:
    """A sweep before it runs: every point's config, and the command's own (`base`: the
    workers', the infants per point)."""

    base: Config
    configs: dict[Point, Config]


def plan(
    measure: str, vary: list[str], first_seed: str | None, profile, config_file, overrides
) -> Plan:
    """The sweep `tooluse sweep` describes, every point's config checked as `--set` checks one
    (before any work): `vary` as given to --vary, `first_seed` to --first-seed."""
    if measure not in MEASURES:
        raise UserError(f"unknown measure {measure!r} (choose {', '.join(MEASURES)})")
    points = grid([parse_vary(item) for item in vary], parse_seeds(first_seed, 0))
    base = load_config(profile, config_file, overrides)
    return Plan(base, point_configs(points, profile, config_file, overrides))


def point_configs(points: list[Point], profile, config_file, overrides) -> dict[Point, Config]:
    """Every point's config, each checked as `--set` checks one (before any work)."""
    out = {}
    for p in points:
        try:
            out[p] = load_config(profile, config_file, [*overrides, *p.overrides])
        except ConfigError as exc:
            raise UserError(f"sweep point {p.label}: {exc}") from None
    return out


def point_id(measure: str, cfg: Config, point: Point, infants: int, runs: int) -> str:
    payload = {
        "measure": measure,
        "config": config_to_dict(cfg),
        "first_seed": point.first_seed,
        "infants": infants,
        "runs": runs,
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:16]


@dataclass(frozen=True)
class PointMeasure:
    """One point's measure: its claims (name -> holds), its numbers, each headline measure per
    infant (what the figures plot), and per seed or per claim detail where the measure has it."""

    claims: dict[str, bool]
    numbers: dict
    per_infant: dict[str, list[float]]
    per_seed: dict | None = None
    claims_detail: dict | None = None

    def as_dict(self) -> dict:
        return {k: v for k, v in dataclasses.asdict(self).items() if v is not None}


def measure_point(
    measure: str,
    cfg: Config,
    point: Point,
    infants: int,
    runs: int,
    store,
    make_executor,
    progress=None,
) -> PointMeasure:
    """One point's measure."""
    from tooluse_cli.plugins import resolve_detectors
    from tooluse_cli.study import measures

    detectors = resolve_detectors(cfg, None)
    seeds = list(range(point.first_seed, point.first_seed + infants))
    if measure == "routes":
        from tooluse_cli.study.runner import ensure_libraries

        libraries = ensure_libraries(cfg, seeds, store, make_executor, detectors, progress)
        per_seed = measures.routes_measure(cfg, libraries, make_executor, runs)
        targets = measures.route_targets(cfg, per_seed)
        headline = {
            "best single from far": [v["best_single"] for v in per_seed.values()],
            "best hook then R from far": [v["best_hook_then_R"] for v in per_seed.values()],
            "R from close": [v["close_R"] for v in per_seed.values()],
        }
        return PointMeasure(targets["claims"], targets, headline, per_seed=per_seed)
    if measure == "lab":
        lab = measures.lab_measure(cfg, seeds, store, make_executor, detectors, progress)
        rows = lab["per_seed"].values()
        headline = {
            f"{name.replace('_', ' ')}, {c}": [r[name][c]["success"] for r in rows]
            for name in ("planning_0", "planning_50", "trial_and_error_50")
            for c in ("close", "far")
        }
        return PointMeasure(
            measures.lab_targets(cfg, lab["mean_success"]),
            lab["mean_success"],
            headline,
            per_seed=lab["per_seed"],
        )
    if measure == "study":
        from tooluse_cli.study.pipeline import compare

        summary = compare(cfg, point.first_seed, None, store, make_executor, progress)
        ages = summary["ages"]
        young, old = str(ages[0]), str(ages[-1])
        numbers = {
            d: {
                "far_young": g[young]["far"]["mean"],
                "far_old": g[old]["far"]["mean"],
                "close_min": min(g[str(a)]["close"]["mean"] for a in ages),
                "suddenness": summary["suddenness"][d],
            }
            for d, g in summary["cross_section"].items()
        }
        headline = {
            f"{d}: far at {old} months": [
                c[old]["far"] for c in summary["longitudinal"][d].values()
            ]
            for d in summary["longitudinal"]
        }
        return PointMeasure(
            summary["claims"], numbers, headline, claims_detail=summary["claims_detail"]
        )
    raise UserError(f"unknown measure {measure!r} (choose {', '.join(MEASURES)})")


def run_sweep(
    measure: str,
    points: dict[Point, Config],
    infants: int,
    runs: int,
    store,
    make_executor,
    out_dir: Path,
    progress: events.Progress | None = None,
) -> dict:
    """Every point, resuming from `out_dir/points/` where a finished point is kept."""
    from tooluse_cli.provenance import provenance

    progress = progress or events.ignore

    kept = out_dir / "points"
    kept.mkdir(parents=True, exist_ok=True)
    rows = []
    for i, (point, cfg) in enumerate(points.items()):
        pid = point_id(measure, cfg, point, infants, runs)
        path = kept / f"{pid}.json"
        if path.exists():
            try:
                row = json.loads(path.read_text())
            except (OSError, ValueError):
                raise UserError(
                    f"sweep: {path} is not a finished point (damaged); delete it to "
                    f"recompute that point"
                ) from None
            resumed = True
        else:
            t0 = time.perf_counter()
            result = measure_point(
                measure, cfg, point, infants, runs, store, make_executor, progress
            ).as_dict()
            row = {
                "id": pid,
                "settings": dict(point.settings),
                "first_seed": point.first_seed,
                "infants": infants,
                **result,
                "wall_s": round(time.perf_counter() - t0, 1),
                "provenance": provenance(cfg),
            }
            tmp = path.with_suffix(".tmp")
            tmp.write_text(json.dumps(row, indent=1) + "\n")
            tmp.replace(path)
            resumed = False
        rows.append({**row, "label": point.label})  # what tables and lists call the point
        progress(events.PointDone(i + 1, len(points), point.label, resumed))
    return {
        "measure": measure,
        "infants": infants,
        "runs": runs if measure == "routes" else None,
        "varied": sorted({k for p in points for k, _ in p.settings}),
        "first_seeds": sorted({p.first_seed for p in points}),
        "points": rows,
        "flips": flips(rows),
    }


def flips(rows: list[dict]) -> dict[str, list[str]]:
    """The claims that hold at some points and not at others, with where they do not."""
    names = sorted({c for r in rows for c in r["claims"]})
    out = {}
    for c in names:
        held = [bool(r["claims"].get(c)) for r in rows]
        if any(held) and not all(held):
            out[c] = [r["label"] for r, h in zip(rows, held) if not h]
    return out


def markdown(summary: dict) -> str:
    rows = summary["points"]
    claims = sorted({c for r in rows for c in r["claims"]})
    keys = summary["varied"] + (["first_seed"] if len(summary["first_seeds"]) > 1 else [])
    lines = [
        f"# Sweep: {summary['measure']} (infants per point: {summary['infants']})",
        "",
        "Each claim: ✔ holds, ✗ does not, at that point (thresholds: the point's `claims.*`).",
        "",
        "| " + " | ".join(keys + claims) + " |",
        "|" + "---|" * (len(keys) + len(claims)),
    ]
    for r in rows:
        cells = [
            str(r["settings"].get(k, r["first_seed"] if k == "first_seed" else "")) for k in keys
        ]
        cells += ["✔" if r["claims"].get(c) else "✗" for c in claims]
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "## Numbers per point", ""]
    for r in rows:
        spread = "; ".join(
            f"{name} {np.mean(v):.2f} ± {_se(v):.2f}" for name, v in r["per_infant"].items()
        )
        lines.append(f"- {r['label']}: {spread} (mean ± s.e. over infants; {r['wall_s']:.0f} s)")
    lines += ["", "## Claims that flip across the grid", ""]
    if summary["flips"]:
        lines += [
            f"- {c}: does not hold at {'; '.join(where)}" for c, where in summary["flips"].items()
        ]
    else:
        lines.append("- none: every claim holds at every point, or at none")
    return "\n".join(lines) + "\n"


def _se(values) -> float:
    v = np.asarray(values, float)
    return float(v.std(ddof=1) / np.sqrt(len(v))) if len(v) > 1 else 0.0


def figures(summary: dict, out_dir: Path) -> list[Path]:
    """Per varied key: each headline measure (mean ± s.e. over infants, and every infant) against
    the key's value, the other keys' points pooled by value order."""
    from tooluse_cli.report import plt, save_figure

    made = []
    for key in summary["varied"]:
        values = list(dict.fromkeys(r["settings"][key] for r in summary["points"]))
        names = list(summary["points"][0]["per_infant"])
        fig, ax = plt.subplots(figsize=(5.2, 3.6))
        for j, name in enumerate(names):
            xs, ms, ses = [], [], []
            for i, value in enumerate(values):
                pooled = [
                    x
                    for r in summary["points"]
                    if r["settings"][key] == value
                    for x in r["per_infant"][name]
                ]
                off = (j - (len(names) - 1) / 2) * 0.06
                ax.scatter([i + off] * len(pooled), pooled, s=8, alpha=0.35, color=f"C{j}")
                xs.append(i + off), ms.append(np.mean(pooled)), ses.append(_se(pooled))
            ax.errorbar(xs, ms, yerr=ses, fmt="-o", color=f"C{j}", capsize=3, label=name)
        ax.set(
            xticks=range(len(values)),
            xticklabels=values,
            xlabel=key,
            ylabel="success rate",
            ylim=(-0.05, 1.05),
            title=f"sweep: {summary['measure']}",
        )
        ax.legend(fontsize=7, loc="best")
        made += save_figure(fig, out_dir / f"sweep_{key.replace('.', '_')}")
    return made
