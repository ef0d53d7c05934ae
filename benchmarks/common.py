"""What the study benchmarks share: their command line (profile, seeds, workers, store)."""
from __future__ import annotations

import argparse
from pathlib import Path


def study_args(doc: str, extra=None) -> tuple[argparse.Namespace, list[int]]:
    """The shared arguments; `extra(parser)` adds a benchmark's own."""
    ap = argparse.ArgumentParser(description=doc)
    if extra is not None:
        extra(ap)
    ap.add_argument("--profile", default="paper")
    ap.add_argument("--seeds", default="0-9", help="a range, e.g. 0-9")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--store", type=Path, default=Path("tooluse-runs"))
    args = ap.parse_args()
    lo, _, hi = args.seeds.partition("-")
    return args, list(range(int(lo), int(hi or lo) + 1))
