"""The lab across infants: success with planning 0..50 sequences, trial and error with 50,
and with P, R, T only (paper Sections III-A, III-B), and the lab's targets (`claims.*`,
study/measures.py); wall time per lab job.

    python benchmarks/lab.py --seeds 0-9 [--workers 2] [--store DIR]
        [--settings planning_0,...] [--set KEY=VALUE ...] [--out FILE]

`--settings` runs only those settings (the targets then are not judged), e.g. a lab parameter's
calibration at planning 0.

Skill libraries come from the run store (learned first where absent). Every lab job runs as a
whole on a worker, side by side (the study's runner), and is stored: a rerun reads it back,
and the study reuses the jobs it shares. Writes benchmarks/results/lab_<profile>.json.
"""

from __future__ import annotations

import tooluse_cli  # noqa: F401  (first: it pins the portable kernels before numpy loads)

# isort: split
import json
import time

import numpy as np

from common import config, executor, finish, study_args
from tooluse_cli.plugins import resolve_detectors
from tooluse_cli.store import RunStore
from tooluse_cli.study.measures import lab_measure, lab_settings, lab_targets


def main() -> None:
    def extra(ap):
        ap.add_argument("--settings", help="comma-separated names of lab_settings (default all)")

    args, seeds = study_args(__doc__, extra)
    names = args.settings.split(",") if args.settings else None
    unknown = sorted(set(names or ()) - set(lab_settings()))
    if unknown:
        raise SystemExit(f"unknown lab settings {', '.join(unknown)}: {', '.join(lab_settings())}")
    cfg = config(args)
    t0 = time.perf_counter()
    measured = lab_measure(
        cfg,
        seeds,
        RunStore(args.store),
        executor(cfg, args),
        resolve_detectors(cfg, None),
        names=names,
    )
    per_seed, means = measured["per_seed"], measured["mean_success"]
    for seed, res in per_seed.items():
        print(
            seed,
            json.dumps({k: {c: v[c]["success"] for c in v} for k, v in res.items()}),
            flush=True,
        )
    walls = {
        name: round(
            float(
                np.mean(
                    [
                        r[name][c]["wall_s"]
                        for r in per_seed.values()
                        for c in ("close", "far")
                        if r[name][c]["wall_s"] is not None
                    ]
                    or [np.nan]
                )
            ),
            2,
        )
        for name in lab_settings(names)
    }
    claims = lab_targets(cfg, means) if names is None else None
    fields = {"tests": cfg.lab.tests, "mean_success": means, "settings": list(lab_settings(names))}
    fields |= {"claims": claims, "wall_s_per_job": walls, "per_seed": per_seed}
    finish(args, cfg, "lab", t0, "mean_success", fields)
    print(json.dumps({"claims": claims}, indent=1))


if __name__ == "__main__":
    main()
