"""The two-step structure per infant (docs/model.md), in seconds instead of a lab run's
minutes: from the lab's far posture every single skill and every (skill, R) pair, from `close` R
and every other skill `close` affords followed by R,
each on `--runs` noisy executions (phases/routes.py, study/measures.py), and what the far
conditions afford; the targets' thresholds are `claims.route_*`.

    python benchmarks/route_probe.py --seeds 0-9 [--runs 20] [--workers 2]
        [--store DIR] [--set KEY=VALUE ...] [--out FILE]

Libraries come from the run store (learned first where absent, with the keys `tooluse explore`
uses). Writes benchmarks/results/route_probe_<profile>.json.
"""

from __future__ import annotations

import json
import time

from common import config, executor, finish, infants, study_args
from tooluse_cli.study.measures import route_targets, routes_measure


def main() -> None:
    args, seeds = study_args(__doc__, lambda ap: ap.add_argument("--runs", type=int, default=20))
    cfg = config(args)
    t0 = time.perf_counter()
    # As `tooluse sweep routes` measures: missing infants learned side by side, then every
    # infant's routes as one task on a worker.
    per_seed = routes_measure(cfg, infants(cfg, args, seeds), executor(cfg, args), args.runs)
    for seed, routes in per_seed.items():
        print(
            seed,
            json.dumps({k: routes[k] for k in ("single", "then_R", "close_R", "far_afforded")}),
            flush=True,
        )
    fields = {"runs": args.runs, "far_condition": cfg.lab_far_condition}
    fields |= {"targets": route_targets(cfg, per_seed), "per_seed": per_seed}
    finish(args, cfg, "route_probe", t0, "targets", fields)


if __name__ == "__main__":
    main()
