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
from tooluse_cli.phases.lab import lab_condition, run_infant_lab
from tooluse_cli.plugins import lab_strategies
from tooluse_cli.provenance import provenance
from tooluse_cli.store import RunStore

PLANNING_LEVELS = (0, 10, 20, 30, 40, 50)


def run(cfg, lib, ex, strategy, sequences, skills=None) -> dict:
    out = {}
    skills = skills or sorted(lib.skills)
    for label in ("close", "far"):
        t0 = time.perf_counter()     # the same numbers as `tooluse test-lab` and the study give
        r = run_infant_lab(cfg, lib, skills, strategy, lab_condition(cfg, label), sequences, cfg.lab.tests, ex)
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
    # The targets of the two-step model (docs/model.md, the two-step structure), thresholds from cfg.claims
    t = cfg.claims
    prt = means["planning_50_PRT"]
    claims = {
        f"planning_50_close_ge_{t.close_min}": means["planning_50"]["close"] >= t.close_min,
        f"planning_50_far_ge_{t.far_old_min}": p50 >= t.far_old_min,
        f"planning_0_far_le_{t.far_young_max}": far[0] <= t.far_young_max,
        f"planning_0_close_ge_{t.close_no_planning_min}": means["planning_0"]["close"] >= t.close_no_planning_min,
        "far_rises_0_lt_10_lt_30_le_50": far[0] < far[10] < far[30] <= far[50],
        f"far_50_minus_0_ge_{t.far_rise_min}": p50 - far[0] >= t.far_rise_min,
        f"trial_and_error_within_{t.te_gap_max}_not_above": p50 - t.te_gap_max <= te <= p50,
        f"PRT_far_le_{t.far_without_hook_max}": prt["far"] <= t.far_without_hook_max,
        f"PRT_close_ge_{t.close_min}": prt["close"] >= t.close_min,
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
