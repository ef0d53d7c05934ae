"""Free play across infants: the paper's Fig. 6 claims checked per infant, and wall time.

    python benchmarks/free_play.py --seeds 0-9 [--workers 2] [--store DIR]
        [--reliability-runs 40] [--set KEY=VALUE ...] [--out FILE]

Libraries come from the run store when they are there (the same keys `tooluse explore` uses),
so this re-reads rather than re-learns what explore already computed; `wall_s` is the time the
library took when it was learned. Writes benchmarks/results/free_play_<profile>.json
(results/variants/free_play_<profile>_w<workers>.json when not 2 workers: `--workers 1` is
the one-core measurement).

Reliability (a skill achieves its outcome from some condition with >= 0.8 under motor noise) is
judged twice: on the library's own rates (`learning.affordance.repeats` = 3 runs per condition,
so only 3 of 3 passes) and on `--reliability-runs` fresh noisy runs
(phases/reliability.py; 0 skips them). 40 by default: near 0.8 a rate on n runs has a standard
error of 0.4/sqrt(n), 0.13 on 10 runs, which is as wide as the margins the claim is about
(seed 7's T read 0.8 on 10 runs and 0.775 on 40).

With fresh runs it also counts the far primitives competent: an event skill's gated execution
from a far condition runs that posture's primitive (motor/gated.py), so its rate there is that
primitive's, and of the 5 x 3 far event primitives those at >= 0.8 are competent.
"""

from __future__ import annotations

import contextlib
import json
import time

from common import config, result_path, study_args
from tooluse_cli.executors import LocalExecutor
from tooluse_cli.phases.reliability import success_rates
from tooluse_cli.plugins import resolve_detectors
from tooluse_cli.provenance import provenance
from tooluse_cli.report import trials_by_kind
from tooluse_cli.store import RunStore
from tooluse_cli.study.runner import ensure_library

SEVEN = {"P", "R", "T", "N", "E", "W", "S"}


def unreliable(rates: dict[str, dict[str, float]]) -> list[str]:
    """The skills that reach 0.8 from no condition."""
    return sorted(n for n, by_c in rates.items() if max(by_c.values()) < 0.8)


def far_primitives(lib, rates: dict[str, dict[str, float]], far: list[str]) -> dict:
    """The event skills' far primitives competent (>= 0.8 on the fresh runs), by skill."""
    events = sorted(n for n, s in lib.skills.items() if s.origin == "event")
    return {n: sorted(c for c in far if rates[n].get(c, 0.0) >= 0.8) for n in events}


def criteria(lib, far: list[str], rates: dict | None) -> dict:
    skills = lib.skills
    learned = set(skills)
    weak = unreliable({n: s.success for n, s in skills.items()})
    weak_in_runs = None if rates is None else unreliable(rates)
    close = {n for n, s in skills.items() if s.afforded.get("close")}
    far_afforded = {c: {n for n, s in skills.items() if s.afforded.get(c)} for c in far}
    return {
        "all_seven": SEVEN <= learned,
        "every_skill_reliable_somewhere": not weak,
        "unreliable": weak,
        **(
            {}
            if rates is None
            else {
                "every_skill_reliable_in_runs": not weak_in_runs,
                "unreliable_in_runs": weak_in_runs,
                "best_rate_in_runs": {n: max(by_c.values()) for n, by_c in sorted(rates.items())},
                "rates_in_runs": rates,
                "far_primitives_competent": far_primitives(lib, rates, far),
            }
        ),
        "close_affords_R_not_N_P": "R" in close and not ({"N", "P"} & close),
        "far_afford_hook_not_R": all(
            ({"W", "S"} & a) and "R" not in a for a in far_afforded.values()
        ),
        "afforded": {"close": sorted(close), **{c: sorted(a) for c, a in far_afforded.items()}},
        "missing": lib.missing,
        "trials": lib.trials,
        "wall_s": lib.wall_s,
        "trials_by_kind": trials_by_kind(lib),
    }


def mean_by_kind(spent: list[dict[str, int]]) -> dict[str, int]:
    """The mean of each kind's trials over the infants that recorded them ({} if none did)."""
    spent = [s for s in spent if s]
    return (
        {k: round(sum(s.get(k, 0) for s in spent) / len(spent)) for k in spent[0]} if spent else {}
    )


def main() -> None:
    args, seeds = study_args(
        __doc__, lambda ap: ap.add_argument("--reliability-runs", type=int, default=40)
    )
    cfg = config(args)
    detectors = resolve_detectors(cfg, None)
    store = RunStore(args.store)
    far = [c for c in cfg.conditions if c != "close"]
    runs = args.reliability_runs
    per_seed = {}
    # One pool measures every infant's reliability (learning opens its own only when needed).
    with LocalExecutor(cfg, args.workers) if runs else contextlib.nullcontext() as measure:
        for seed in seeds:
            t0 = time.perf_counter()
            lib, reused = ensure_library(
                cfg, seed, detectors, store, lambda: LocalExecutor(cfg, args.workers)
            )
            learned_s = round(time.perf_counter() - t0, 1)
            rates = success_rates(cfg, lib, detectors, measure, runs) if runs else None
            per_seed[seed] = {
                **criteria(lib, far, rates),
                "reused": reused,
                "this_run_s": learned_s,
            }
            print(seed, json.dumps(per_seed[seed]), flush=True)
    keys = (
        "all_seven",
        "every_skill_reliable_somewhere",
        "close_affords_R_not_N_P",
        "far_afford_hook_not_R",
    ) + (("every_skill_reliable_in_runs",) if runs else ())
    totals = {k: sum(bool(v[k]) for v in per_seed.values()) for k in keys}
    far_prims = {}
    if runs:  # the far event primitives on the fresh runs (docs/results.md, Free play)
        comp = [v["far_primitives_competent"] for v in per_seed.values()]
        per_infant = [sum(map(len, c.values())) for c in comp]
        events = sorted({n for c in comp for n in c})
        far_prims = {
            "competent_mean_of_15": round(sum(per_infant) / len(comp), 2),
            "competent_per_infant": per_infant,
            "competent_by_skill_mean_of_3": {
                n: round(sum(len(c.get(n, [])) for c in comp) / len(comp), 2) for n in events
            },
            "infants_competent_from_some_far_posture": {
                n: sum(bool(c.get(n)) for c in comp) for n in events
            },
        }
    walls = [v["wall_s"] for v in per_seed.values()]
    result = {
        "benchmark": "free_play",
        "profile": args.profile,
        "seeds": seeds,
        "workers_when_learned": args.workers,
        "reliability_runs": runs,
        "infants_meeting": totals,
        "far_primitives": far_prims,
        "wall_s_per_infant": {"mean": round(sum(walls) / len(walls), 1), "max": max(walls)},
        "trials_per_infant": round(sum(v["trials"] for v in per_seed.values()) / len(seeds)),
        "trials_by_kind_per_infant": mean_by_kind([v["trials_by_kind"] for v in per_seed.values()]),
        "per_seed": per_seed,
        **provenance(cfg),
    }
    out = result_path(
        args, f"free_play_{args.profile}", "" if args.workers == 2 else f"_w{args.workers}"
    )
    out.write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps({"infants_meeting": totals, "of": len(seeds), "far_primitives": far_prims}))


if __name__ == "__main__":
    main()
