"""The lab across infants: success with planning 0..50 sequences, trial and error with 50,
and with P, R, T only (paper Sections III-A, III-B); wall time per test-lab call.

    python benchmarks/lab.py --profile paper --seeds 0-9 [--workers 2] [--store DIR]
        [--set KEY=VALUE ...] [--out FILE]

Skill libraries come from the run store (learned first where absent). Writes
benchmarks/results/lab_<profile>.json.
"""
from __future__ import annotations

import json
import time

import numpy as np

from common import config, result_path, study_args
from tooluse_cli.executors import LocalExecutor
from tooluse_cli.phases.intrinsic import get_or_learn_library, resolve_detectors
from tooluse_cli.phases.lab import Lab, lab_rng, run_condition
from tooluse_cli.plugins import lab_strategies
from tooluse_cli.provenance import provenance
from tooluse_cli.store import RunStore

PLANNING_LEVELS = (0, 10, 20, 30, 40, 50)


def run(cfg, lib, ex, strategy, sequences, skills=None) -> dict:
    out = {}
    skills = skills or sorted(lib.skills)
    for label, c in (("close", "close"), ("far", cfg.lab_far_condition)):
        # the same stream as `tooluse test-lab` and the study give this setting
        lab = Lab(cfg, lib, skills, ex, lab_rng(lib.seed, strategy.name, sequences, skills, c))
        t0 = time.perf_counter()
        r = run_condition(lab, strategy, c, sequences, cfg.lab.tests)
        out[label] = {"success": r["success"], "mean_actions": r["mean_actions_to_success"],
                      "wall_s": round(time.perf_counter() - t0, 2)}
    return out


def mean(values):
    return round(float(np.mean(values)), 3)


def main() -> None:
    args, seeds = study_args(__doc__)
    cfg = config(args)
    store, strategies = RunStore(args.store), lab_strategies(cfg)
    detectors = resolve_detectors(cfg, None)
    per_seed = {}
    with LocalExecutor(cfg, args.workers) as ex:
        for seed in seeds:
            lib, _ = get_or_learn_library(cfg, seed, detectors, store, lambda: LocalExecutor(cfg, args.workers))
            res = {f"planning_{n}": run(cfg, lib, ex, strategies["planning"], n) for n in PLANNING_LEVELS}
            res["trial_and_error_50"] = run(cfg, lib, ex, strategies["trial-and-error"], 50)
            missing = {"P", "R", "T"} - set(lib.skills)
            res["planning_50_PRT"] = None if missing else run(cfg, lib, ex, strategies["planning"], 50, ["P", "R", "T"])
            per_seed[seed] = res
            print(seed, json.dumps({k: {c: v[c]["success"] for c in v} if v else None for k, v in res.items()}), flush=True)
    designs = list(next(iter(per_seed.values())))
    means = {d: {c: mean([r[d][c]["success"] for r in per_seed.values() if r[d]]) for c in ("close", "far")}
             for d in designs}
    walls = {d: mean([r[d][c]["wall_s"] for r in per_seed.values() if r[d] for c in ("close", "far")])
             for d in designs}
    p50, te = means["planning_50"]["far"], means["trial_and_error_50"]["far"]
    far = {n: means[f"planning_{n}"]["far"] for n in PLANNING_LEVELS}
    # The targets of the two-step model (issue 6; MODEL.md §3a)
    claims = {
        "planning_50_close_ge_0.9": means["planning_50"]["close"] >= 0.9,
        "planning_50_far_ge_0.7": p50 >= 0.7,
        "planning_0_far_le_0.2": far[0] <= 0.2,
        "planning_0_close_ge_0.85": means["planning_0"]["close"] >= 0.85,
        "far_rises_0_lt_10_lt_30_le_50": far[0] < far[10] < far[30] <= far[50],
        "far_50_minus_0_ge_0.3": p50 - far[0] >= 0.3,
        "trial_and_error_within_0.2_not_above": p50 - 0.2 <= te <= p50,
        "PRT_far_le_0.1": means["planning_50_PRT"]["far"] <= 0.1,
        "PRT_close_ge_0.9": means["planning_50_PRT"]["close"] >= 0.9,
    }
    result = {"benchmark": "lab", "profile": args.profile, "seeds": seeds, "tests": cfg.lab.tests,
              "mean_success": means, "claims": claims,
              "wall_s_per_condition_call": walls,
              "trial_and_error_s_per_learning_sequence": round(
                  walls["trial_and_error_50"] / 50 - walls["planning_0"] / 50, 3),
              "per_seed": per_seed, **provenance(cfg)}
    out = result_path(args, f"lab_{args.profile}")
    out.write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps({"mean_success": means, "claims": claims}, indent=1))


if __name__ == "__main__":
    main()
