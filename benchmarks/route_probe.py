"""The two-step structure per infant (docs/model.md), in seconds instead of a lab run's
minutes: from the lab's far posture every single skill and every (skill, R) pair, from `close` R
and every other skill `close` affords followed by R,
each on `--runs` noisy executions (phases/routes.py, study/measures.py), and what the far
conditions afford; the targets' thresholds are `claims.route_*`.

    python benchmarks/route_probe.py --profile paper --seeds 0-9 [--runs 20] [--workers 2]
        [--store DIR] [--set KEY=VALUE ...] [--out FILE]

Libraries come from the run store (learned first where absent, with the keys `tooluse explore`
uses). Writes benchmarks/results/route_probe_<profile>.json.
"""

from __future__ import annotations

import json
import time

from common import config, result_path, study_args
from tooluse_cli.executors import LocalExecutor
from tooluse_cli.plugins import resolve_detectors
from tooluse_cli.provenance import provenance
from tooluse_cli.store import RunStore
from tooluse_cli.study.measures import route_targets, routes_measure
from tooluse_cli.study.runner import ensure_libraries


def main() -> None:
    args, seeds = study_args(__doc__, lambda ap: ap.add_argument("--runs", type=int, default=20))
    cfg = config(args)
    store, detectors = RunStore(args.store), resolve_detectors(cfg, None)
    t0 = time.perf_counter()
    # As `tooluse sweep routes` measures: missing infants learned side by side, then every
    # infant's routes as one task on a worker.
    make = lambda: LocalExecutor(cfg, args.workers)  # noqa: E731
    libraries = ensure_libraries(cfg, seeds, store, make, detectors)
    per_seed = routes_measure(cfg, libraries, make, args.runs)
    for seed, routes in per_seed.items():
        print(
            seed,
            json.dumps({k: routes[k] for k in ("single", "then_R", "close_R", "far_afforded")}),
            flush=True,
        )
    targets = route_targets(cfg, per_seed)
    result = {
        "benchmark": "route_probe",
        "profile": args.profile,
        "seeds": seeds,
        "runs": args.runs,
        "far_condition": cfg.lab_far_condition,
        "targets": targets,
        "wall_s": round(time.perf_counter() - t0, 1),
        "per_seed": per_seed,
        **provenance(cfg),
    }
    out = result_path(args, f"route_probe_{args.profile}")
    out.write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps(targets))


if __name__ == "__main__":
    main()
