"""What the benchmarks share: their command line (profile, seeds, workers, store, overrides),
the infants they measure (from the run store, learned where absent), and how their results are
written."""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import time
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
    ap.add_argument("--seeds", default="0-9", help="a range or a list, e.g. 0-9, 0,4,8")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--store", type=Path, default=Path("tooluse-runs"))
    add_variant_args(ap)
    args = ap.parse_args()
    args.seed_list = []
    for part in args.seeds.split(","):
        lo, _, hi = part.partition("-")
        if not (lo.isdigit() and (hi or lo).isdigit()):
            ap.error(f"--seeds {args.seeds!r}: give a range or a list, e.g. 0-9 or 0,4,8")
        args.seed_list += range(int(lo), int(hi or lo) + 1)
    return args, args.seed_list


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


def executor(cfg: Config, args: argparse.Namespace):
    """A factory of local executors with the benchmark's `--workers`."""
    from tooluse_cli.executors import LocalExecutor

    return lambda: LocalExecutor(cfg, args.workers)


def infants(cfg: Config, args: argparse.Namespace, seeds: list[int]) -> dict:
    """The infants of `seeds` with every detector, as `tooluse explore` keys them: from the run
    store or the shipped set, the missing ones learned side by side. -> {seed: SkillLibrary}"""
    from tooluse_cli.plugins import resolve_detectors
    from tooluse_cli.store import RunStore
    from tooluse_cli.study.runner import ensure_libraries

    return ensure_libraries(
        cfg, seeds, RunStore(args.store), executor(cfg, args), resolve_detectors(cfg, None)
    )


def finish(
    args: argparse.Namespace,
    cfg: Config,
    name: str,
    t0: float,
    headline: str,
    fields: dict,
    suffix: str = "",
) -> None:
    """Write a probe's result, results/<name>_<profile><suffix>.json (or its variant's file): which
    benchmark, profile and seeds, its `fields`, the wall time since `t0` and the provenance; then
    print its `headline` field."""
    from tooluse_cli.provenance import provenance

    result = {
        "benchmark": name,
        "profile": args.profile,
        "seeds": args.seed_list,
        **fields,
        "wall_s": round(time.perf_counter() - t0, 1),
        **provenance(cfg),
    }
    out = result_path(args, f"{name}_{args.profile}{suffix}")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps(result[headline], indent=1))
    print(f"wrote {out}")
