"""R after each skill, learned on stored infants without relearning their free play: each event
skill X of an infant run from every condition (`--runs` noisy runs each, as X's competence
check runs its kept primitives), its ends with the toy at the tool tip (`tasks.toy_at_tip`)
kept, R after X learned from them as free play learns it (`extrinsic.learn_after`, from the
infant's hooked primitive), spliced into the infant, and the routes measured as the route probe
measures them (study/measures.infant_routes), beside the infant's own.

    python benchmarks/after_probe.py --seeds 0-9 [--runs 20] [--end-runs N] [--tips-only]
        [--libraries DIR] [--set KEY=VALUE ...] [--workers 2] [--store DIR] [--out FILE]

`--end-runs N` collects R after X's practice ends from N runs of each skill from each condition
(default: `--runs`; free play keeps those of the competence check's at most 20 runs).
`--tips-only` measures only which skills hook (each skill's share of ends at the tip, by
condition: the table of docs/results.md), without learning R after them.

The infants come from the run store at the profile's defaults (learned first where absent), or
from `--libraries`, a directory of saved skill libraries (one per seed). `--set` makes only the
variant whose R after X is learned: the infants' free play stays the defaults' (a `--set` key
free play depends on would otherwise key, and learn, other infants). Writes
benchmarks/results/after_probe_<profile>.json.
"""

from __future__ import annotations

import tooluse_cli  # noqa: F401  (first: it pins the portable kernels before numpy loads)

# isort: split
import dataclasses
import time
from pathlib import Path

import numpy as np

from common import config, finish, infants, study_args
from tooluse_cli.config import load_config
from tooluse_cli.executors import LocalExecutor
from tooluse_cli.mind.library import SkillLibrary
from tooluse_cli.mind.tasks import toy_at_tip
from tooluse_cli.phases.rollouts import name_code, repeated_jobs, run_dmp

KEYS = ("close_R", "close_afforded_then_R", "close_afforded_then_R_min", "best_single")
KEYS += ("best_hook", "best_hook_then_R", "then_R")


def tip_ends(cfg, library, name: str, runs: int, ex) -> dict[str, list]:
    """Skill `name` of `library` from every condition on `runs` noisy runs: {condition: the end
    states with the toy at the tool tip}, and {condition: their share}."""
    from tooluse_cli.bodies.state import condition_state

    states = {c: condition_state(cfg, c) for c in cfg.conditions}
    key = (library.seed, 0xE4D5, name_code(name))
    jobs = repeated_jobs(name, library.skills[name].parameters, states, runs, key, cfg.learning)
    rs = ex.map(run_dmp, jobs)
    ends, shares = {}, {}
    for i, c in enumerate(states):
        at = [r for r in rs[i * runs : (i + 1) * runs] if toy_at_tip(cfg, r)]
        ends[c], shares[c] = [r.end for r in at], round(len(at) / runs, 3)
    return ends, shares


def tip_shares(rows: list[dict]) -> dict:
    """{skill: {condition: [the mean share of its ends at the tip over the infants with the
    skill, how many of them have any]}}: the table of which skills hook."""
    table = {}
    for x in sorted({x for r in rows for x in r["at_tip"]}):
        had = [r["at_tip"][x] for r in rows if x in r["at_tip"]]
        table[x] = {
            c: [round(float(np.mean([h[c] for h in had])), 2), sum(h[c] > 0 for h in had)]
            for c in had[0]
        }
    return table


def probe_task(args) -> dict:
    """In a worker: one infant's R after each of its event skills, spliced in, and its routes
    with and without it."""
    from tooluse_cli.executors import InWorker, ensure_world
    from tooluse_cli.motor import GatedPrimitives
    from tooluse_cli.phases.free_play.extrinsic import learn_after
    from tooluse_cli.phases.free_play.practice import Practice
    from tooluse_cli.plugins import resolve_detectors
    from tooluse_cli.study.measures import infant_routes

    cfg_data, library, runs, end_runs, tips_only = args
    cfg = ensure_world(cfg_data).cfg
    ex = InWorker()
    events = [n for n, s in library.skills.items() if s.origin == "event"]
    if tips_only:
        return {
            "seed": library.seed,
            "at_tip": {x: tip_ends(cfg, library, x, runs, ex)[1] for x in sorted(events)},
        }
    play = Practice(cfg, library.seed, resolve_detectors(cfg, events), ex)
    R = library.skills["R"]
    hooked = R.gate.thetas[-1]  # the hooked starts' primitive (extrinsic.learn_retrieve)
    after, at_tip, learned = {}, {}, {}
    for x in sorted(events):
        ends, at_tip[x] = tip_ends(cfg, library, x, end_runs, ex)
        after[x] = []
        for c in (c for c in play.states if ends[c]):
            t0 = play.trials
            after[x] += learn_after(play, hooked, x, c, ends[c])
            record = play.searches["R"][-1]
            learned[f"{x} from {c}"] = {
                "ends": len(ends[c]),
                "trials": play.trials - t0,
                "stopped": record["stopped"],
                "discovered": record["discovered"],
                "mean_curve": record["mean_curve"],
            }
    gate = GatedPrimitives.of(list(zip(R.gate.postures, R.gate.thetas)), after)
    spliced = dataclasses.replace(
        library, skills={**library.skills, "R": dataclasses.replace(R, gate=gate)}
    )
    new, old = infant_routes(cfg, spliced, ex, runs), infant_routes(cfg, library, ex, runs)
    return {
        "seed": library.seed,
        "at_tip": at_tip,
        "R_after": learned,
        "trials": play.trials,
        **{k: new[k] for k in KEYS},
        "source": {k: old[k] for k in KEYS},
    }


def load_libraries(directory: Path, seeds: list[int]) -> dict:
    """{seed: library} of the saved libraries under `directory` whose seed is asked for."""
    found = {}
    for d in sorted(p.parent for p in directory.glob("*/library.json")):
        lib = SkillLibrary.load(d)
        if lib.seed in seeds:
            found[lib.seed] = lib
    return found


def main() -> None:
    def extra(ap):
        ap.add_argument("--runs", type=int, default=20)
        ap.add_argument("--libraries", type=Path, default=None)
        ap.add_argument("--end-runs", type=int, default=None)
        ap.add_argument("--tips-only", action="store_true")

    args, seeds = study_args(__doc__, extra)
    cfg = config(args)
    t0 = time.perf_counter()
    if args.libraries is not None:
        libraries = load_libraries(args.libraries, seeds)
    else:
        libraries = infants(load_config(args.profile), args, seeds)
    data = cfg.model_dump(mode="json")
    with LocalExecutor(cfg, args.workers) as ex:
        end_runs = args.end_runs or args.runs
        tasks = [(data, libraries[s], args.runs, end_runs, args.tips_only) for s in seeds]
        done = sorted(ex.imap_unordered(probe_task, tasks), key=lambda r: r["seed"])
    per_seed = {str(r.pop("seed")): r for r in done}
    rows = list(per_seed.values())
    if args.tips_only:
        fields = {"runs": args.runs, "summary": tip_shares(rows), "per_seed": per_seed}
        return finish(args, cfg, "after_probe", t0, "summary", fields, "_tips")

    def count(key, bound, of=None, above=True):
        values = [(r if of is None else r[of])[key] for r in rows]
        return sum(v >= bound if above else v <= bound for v in values)

    summary = {
        "infants": len(rows),
        "[after, before]": "each count with R after X, then with the infant's own R",
        "hook_then_R_ge_0.7": [
            count("best_hook_then_R", 0.7),
            count("best_hook_then_R", 0.7, "source"),
        ],
        "close_R_ge_0.9": [count("close_R", 0.9), count("close_R", 0.9, "source")],
        "close_afforded_then_R_ge_0.8": [
            count("close_afforded_then_R_min", 0.8),
            count("close_afforded_then_R_min", 0.8, "source"),
        ],
        "single_le_0.1": [
            count("best_single", 0.1, above=False),
            count("best_single", 0.1, "source", above=False),
        ],
        "trials_mean": round(float(np.mean([r["trials"] for r in rows])), 1),
    }
    fields = {"runs": args.runs, "end_runs": end_runs, "summary": summary, "per_seed": per_seed}
    finish(args, cfg, "after_probe", t0, "summary", fields)


if __name__ == "__main__":
    main()
