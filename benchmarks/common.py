"""What the study benchmarks share: their command line (profile, seeds, workers, store,
overrides) and where their results go."""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path

from tooluse_cli.config import Config, load_config
from tooluse_cli.errors import UserError

RESULTS = Path(__file__).parent / "results"


def study_args(doc: str, extra=None) -> tuple[argparse.Namespace, list[int]]:
    """The shared arguments; `extra(parser)` adds a benchmark's own."""
    ap = argparse.ArgumentParser(
        description=doc, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    if extra is not None:
        extra(ap)
    ap.add_argument("--profile", default="paper")
    ap.add_argument("--seeds", default="0-9", help="a range, e.g. 0-9")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--store", type=Path, default=Path("tooluse-runs"))
    add_variant_args(ap)
    args = ap.parse_args()
    lo, _, hi = args.seeds.partition("-")
    return args, list(range(int(lo), int(hi or lo) + 1))


def add_variant_args(ap: argparse.ArgumentParser) -> None:
    """--set (a variant of the config, as the CLI takes it) and --out (where the result goes)."""
    ap.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override one setting, as `tooluse --set` (repeatable)",
    )
    ap.add_argument(
        "--out",
        type=Path,
        default=None,
        help="result file (default: results/<name>.json; with --set, "
        "results/variants/<name>_set-<hash of the overrides>.json)",
    )


def config(args: argparse.Namespace) -> Config:
    """The resolved config; a bad profile or override ends the run with its one-line error."""
    try:
        return load_config(args.profile, overrides=args.set)
    except UserError as exc:
        sys.exit(f"error: {exc}")


def result_path(args: argparse.Namespace, name: str, variant: str = "") -> Path:
    """Where a benchmark writes: --out, else its one reference file per profile,
    results/<name>.json; a variant (--set, or the benchmark's own `variant` suffix) never overwrites
    it: it goes to results/variants/, named by what differs."""
    if args.out is not None:
        return args.out
    if args.set:
        variant += "_set-" + hashlib.sha256("\n".join(sorted(args.set)).encode()).hexdigest()[:8]
    return RESULTS / "variants" / f"{name}{variant}.json" if variant else RESULTS / f"{name}.json"


def write_result(path: Path, result: dict) -> None:
    """Write a benchmark's result (indented JSON) and print it without its provenance."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(result, indent=1))
    print(json.dumps({k: v for k, v in result.items() if k != "provenance"}, indent=1))
    print(f"wrote {path}")
