"""The two-step structure per infant (docs/model.md, the two-step structure), in seconds instead of a lab run's minutes:
from the lab's far posture every single skill and every (skill, R) pair, from `close` R alone,
each on `--runs` noisy executions (phases/routes.py).

    python benchmarks/route_probe.py --profile paper --seeds 0-9 [--runs 20] [--workers 2]
        [--store DIR] [--set KEY=VALUE ...] [--out FILE]

Libraries come from the run store (learned first where absent, with the keys `tooluse explore`
uses). Writes benchmarks/results/route_probe_<profile>.json. The targets: from far
every single skill <= 0.1 in every infant; some h then R >= 0.7 in >= 8 of 10; from close
R >= 0.9 in every infant.
"""
from __future__ import annotations

import json
import time

from common import config, result_path, study_args
from tooluse_cli.executors import LocalExecutor
from tooluse_cli.phases.intrinsic import get_or_learn_library, resolve_detectors
from tooluse_cli.phases.routes import route_rates
from tooluse_cli.provenance import provenance
from tooluse_cli.store import RunStore

SINGLE_MAX, PAIR_MIN, CLOSE_R_MIN = 0.1, 0.7, 0.9


def main() -> None:
    args, seeds = study_args(__doc__, lambda ap: ap.add_argument("--runs", type=int, default=20))
    cfg = config(args)
    store, detectors = RunStore(args.store), resolve_detectors(cfg, None)
    far = cfg.lab_far_condition
    per_seed = {}
    t0 = time.perf_counter()
    with LocalExecutor(cfg, args.workers) as ex:
        for seed in seeds:
            lib, _ = get_or_learn_library(cfg, seed, detectors, store,
                                          lambda: LocalExecutor(cfg, args.workers))
            routes = route_rates(cfg, lib, ex, far, args.runs).as_dict()
            close = route_rates(cfg, lib, ex, "close", args.runs, ["R"]) if "R" in lib.skills else None
            routes["close_R"] = close.single["R"] if close else 0.0
            per_seed[seed] = routes
            print(seed, json.dumps({k: routes[k] for k in ("single", "then_R", "close_R")}), flush=True)
    meets = {
        "far_single_at_most_0.1": sum(v["best_single"] <= SINGLE_MAX for v in per_seed.values()),
        "far_hook_then_R_at_least_0.7": sum(v["best_hook_then_R"] >= PAIR_MIN for v in per_seed.values()),
        "close_R_at_least_0.9": sum(v["close_R"] >= CLOSE_R_MIN for v in per_seed.values()),
    }
    result = {"benchmark": "route_probe", "profile": args.profile, "seeds": seeds, "runs": args.runs,
              "far_condition": far, "infants_meeting": meets,
              "wall_s": round(time.perf_counter() - t0, 1), "per_seed": per_seed, **provenance(cfg)}
    out = result_path(args, f"route_probe_{args.profile}")
    out.write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps({"infants_meeting": meets, "of": len(seeds)}))


if __name__ == "__main__":
    main()
