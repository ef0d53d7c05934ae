"""Wall time of a whole `tooluse compare` from an empty store (free play, every lab job,
figures, report), as a user runs it.

    python benchmarks/study.py --profile quick --workers 2 [--infants N] [--first-seed S]
        [--set KEY=VALUE ...] [--out FILE]

Writes benchmarks/results/study_<profile>.json (2 workers, the profile's infants; other workers,
infants or a --set are variants in results/variants/: common.result_path) with the wall time,
the work done (libraries, lab jobs), worker seconds by kind of work, the claims and the
summary's cross-section, plus the machine, versions and resolved config from the summary."""

from __future__ import annotations

import argparse
import json
import os
import sqlite3
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from common import add_variant_args, config, result_path
from tooluse_cli.phases.lab import parse_setting_key


def compute_breakdown(store: Path, rows) -> dict:
    """Worker seconds by kind of work: free play (each library's own wall time) and lab jobs
    by strategy and condition (their `wall_s`, kept with each result)."""
    out: dict[str, dict] = {"free_play": {"jobs": 0, "s": 0.0}}
    for lib in (store / "libraries").iterdir():
        out["free_play"]["jobs"] += 1
        out["free_play"]["s"] += json.loads((lib / "library.json").read_text())["wall_s"]
    for job, result in rows:
        strategy, _, _, condition = parse_setting_key(job)
        cell = out.setdefault(f"{strategy} {condition}", {"jobs": 0, "s": 0.0})
        cell["jobs"] += 1
        cell["s"] += json.loads(result).get("wall_s", 0.0)
    return {k: {"jobs": v["jobs"], "s": round(v["s"], 1)} for k, v in out.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--profile", default="quick")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--infants", type=int, default=None)
    ap.add_argument("--first-seed", type=int, default=0)
    add_variant_args(ap)
    args = ap.parse_args()
    config(args)  # a bad profile or override stops here, with its one-line error
    with tempfile.TemporaryDirectory() as tmp:
        store, out = Path(tmp) / "store", Path(tmp) / "out"
        cmd = [
            sys.executable,
            "-m",
            "tooluse_cli",
            "compare",
            "--profile",
            args.profile,
            "--workers",
            str(args.workers),
            "--first-seed",
            str(args.first_seed),
            "--store",
            str(store),
            "--out",
            str(out),
        ]
        if args.infants:
            cmd += ["--infants", str(args.infants)]
        for override in args.set:
            cmd += ["--set", override]
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        wall = time.perf_counter() - t0
        summary = json.loads((out / "summary.json").read_text())
        with sqlite3.connect(store / "index.sqlite") as db:
            libraries = db.execute("SELECT COUNT(*) FROM libraries").fetchone()[0]
            rows = db.execute("SELECT job, result FROM lab_results").fetchall()
        breakdown = compute_breakdown(store, rows)
    result = {
        "benchmark": "study",
        "command": " ".join(cmd[3:]),
        "profile": args.profile,
        "workers": args.workers,
        "cpu_count": os.cpu_count(),
        "wall_s": round(wall, 1),
        "libraries": libraries,
        "lab_jobs": len(rows),
        "compute_s": breakdown,
        "claims": summary["claims"],
        "cross_section": summary["cross_section"],
        "suddenness": summary["suddenness"],
        "versions": summary["provenance"]["versions"],
        "config": summary["provenance"]["config"],
    }
    variant = ("" if args.workers == 2 else f"_w{args.workers}") + (
        f"_n{args.infants}" if args.infants else ""
    )
    path = result_path(args, f"study_{args.profile}", variant)
    path.write_text(json.dumps(result, indent=2) + "\n")
    print(
        json.dumps(
            {k: result[k] for k in ("wall_s", "libraries", "lab_jobs", "compute_s", "claims")},
            indent=2,
        )
    )


if __name__ == "__main__":
    main()
