"""R's learning under a changed practice, without relearning the infants: R learned on its own
(from the best random actions of the infant's exploration, kept under the store by
skill_probe.exploration_log: R starts from random actions only, so it is the same whichever
events an infant has), spliced into a stored full infant, whose routes are then measured as the
route probe measures them: R from `close`, every other skill `close` affords then R, and from
the far posture every skill then R (study/measures.infant_routes), beside the stored infant's
own (kept under the store too, measured once). Also R's success from each of its practice
starts (`close`, the hooked and the moved starts of the variant's config).

    python benchmarks/retrieve_probe.py --seeds 0-9 [--runs 20]
        [--source-set KEY=VALUE ...] [--set KEY=VALUE ...] [--workers 2] [--store DIR] [--out FILE]

The stored infants are those of the config with `--source-set` (learned first where absent);
`--set` makes the variant whose R is learned. Writes
benchmarks/results/retrieve_probe_<profile>.json.
"""

from __future__ import annotations

import tooluse_cli  # noqa: F401  (first: it pins the portable kernels before numpy loads)

# isort: split
import dataclasses
import json
import time
from pathlib import Path

import numpy as np
from hook_ends import practice_starts
from skill_probe import exploration_log, learn_r

from common import config, finish, infants, study_args
from tooluse_cli.config import load_config
from tooluse_cli.executors import LocalExecutor
from tooluse_cli.phases.rollouts import repeated_jobs, run_dmp
from tooluse_cli.plugins import resolve_detectors
from tooluse_cli.store import library_key

KEYS = (
    "close_R",
    "close_afforded_then_R",
    "close_afforded_then_R_min",
    "best_hook",
    "best_hook_then_R",
    "best_single",
)


def practice_rates(cfg, seed: int, gate, ex, runs: int) -> dict[str, float]:
    """R's success from each start it could practise from (`close`, hooked and moved starts)."""
    from tooluse_cli.mind.tasks import RetrieveTask

    states, task = practice_starts(cfg), RetrieveTask(cfg)
    rs = ex.map(run_dmp, repeated_jobs("R", gate, states, runs, (seed, 0x9B0B3), cfg.learning))
    return {
        c: float(np.mean([task.success(r) for r in rs[i * runs : (i + 1) * runs]]))
        for i, c in enumerate(states)
    }


def probe_task(args) -> dict:
    """In a worker: one infant's R under `cfg_data` (from its exploration's best random actions
    `starts`), spliced into `source`; the source's routes are measured unless given."""
    from tooluse_cli.executors import InWorker, ensure_world
    from tooluse_cli.study.measures import infant_routes

    cfg_data, source, runs, starts, before = args
    cfg = ensure_world(cfg_data).cfg
    ex = InWorker()
    gate, trials, searches = learn_r(cfg, source.seed, starts, ex)
    old = source.skills["R"]
    spliced = dataclasses.replace(
        source,
        skills={**source.skills, "R": dataclasses.replace(old, theta=gate.thetas[0], gate=gate)},
    )
    new = infant_routes(cfg, spliced, ex, runs)
    same = old.gate is not None and np.array_equal(old.gate.thetas, gate.thetas)
    if before is None:  # the stored infant's own routes (those just measured, if R is the same)
        before = {k: (new if same else infant_routes(cfg, source, ex, runs))[k] for k in KEYS}
    return {
        "seed": source.seed,
        "R_trials": trials,
        "primitives": gate.primitives,
        "same_R_as_stored": bool(same),
        **{k: new[k] for k in KEYS},
        "R_from_practice_starts": practice_rates(cfg, source.seed, gate, ex, runs),
        # each primitive's learning curve: the share of its practice runs that retrieved,
        # before its updates and at each (attempt 0 `close`, 1 the hooked starts)
        "R_curves": [
            {"attempt": s["attempt"], "start_share": s["start_share"], "shares": s["shares"]}
            for s in searches
        ],
        "source": before,
    }


def source_routes(store: Path, key: str, runs: int, routes: dict | None = None) -> dict | None:
    """The stored infant's routes at `runs` runs, kept under the store (read, or written)."""
    path = store / "retrieve_probe" / f"source_{key}_{runs}.json"
    if routes is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(routes))
    return json.loads(path.read_text()) if path.exists() else None


def main() -> None:
    def extra(ap):
        ap.add_argument("--runs", type=int, default=20)
        ap.add_argument("--source-set", action="append", default=[], metavar="KEY=VALUE")

    args, seeds = study_args(__doc__, extra)
    cfg = config(args)
    source_cfg = load_config(args.profile, overrides=args.source_set)
    t0 = time.perf_counter()
    detectors = resolve_detectors(source_cfg, None)
    sources = infants(source_cfg, args, seeds)
    data = cfg.model_dump(mode="json")
    keys = {s: library_key(source_cfg, s, detectors) for s in seeds}
    with LocalExecutor(cfg, args.workers) as ex:
        starts = {s: exploration_log(cfg, s, ex, args.store, need_starts=True)[1] for s in seeds}
        tasks = [
            (data, sources[s], args.runs, starts[s], source_routes(args.store, keys[s], args.runs))
            for s in seeds
        ]
        done = sorted(ex.imap_unordered(probe_task, tasks), key=lambda r: r["seed"])
    for r in done:
        source_routes(args.store, keys[r["seed"]], args.runs, r["source"])
    per_seed = {str(r.pop("seed")): r for r in done}
    t = cfg.claims
    rows = list(per_seed.values())

    def count(key, bound, of=None):
        return sum((r if of is None else r[of])[key] >= bound for r in rows)

    summary = {
        "infants": len(rows),
        "R_from_close_ge": [
            count("close_R", t.route_close_R_min),
            count("close_R", t.route_close_R_min, "source"),
        ],
        "close_afforded_then_R_ge": [
            count("close_afforded_then_R_min", t.route_close_pair_min),
            count("close_afforded_then_R_min", t.route_close_pair_min, "source"),
        ],
        "hook_then_R_ge": [
            count("best_hook_then_R", t.route_pair_min),
            count("best_hook_then_R", t.route_pair_min, "source"),
        ],
        "mean_R_trials": round(float(np.mean([r["R_trials"] for r in rows]))),
    }
    for kind, starts_of in (
        ("close", ["close"]),
        ("hooked", list(cfg.hooked_starts)),
        ("moved", list(cfg.moved_starts)),
    ):
        summary[f"R_from_{kind}_mean"] = round(
            float(np.mean([r["R_from_practice_starts"][m] for r in rows for m in starts_of])), 3
        )
    for seed, r in per_seed.items():
        print(
            seed,
            f"R close {r['source']['close_R']:.2f} -> {r['close_R']:.2f};",
            "close X then R",
            json.dumps(r["source"]["close_afforded_then_R"]),
            "->",
            json.dumps(r["close_afforded_then_R"]),
            f"; far hook {r['source']['best_hook_then_R']:.2f} -> {r['best_hook_then_R']:.2f}",
            "; R from its practice starts",
            json.dumps(r["R_from_practice_starts"]),
            flush=True,
        )
    fields = {"runs": args.runs, "source_set": args.source_set, "summary": summary}
    fields |= {"summary_reads": "[this R, the stored R]", "per_seed": per_seed}
    finish(args, cfg, "retrieve_probe", t0, "summary", fields)


if __name__ == "__main__":
    main()
