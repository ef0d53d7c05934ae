"""One event skill's learning under a changed cost, without relearning the infant: its focuses
replayed from a stored infant's logged exploration (free_play.Exploration.replay: free
play is separable by event class, so an S-only infant learns exactly the full infant's S), then
its routes from the lab's far posture with the stored infant's R (S alone, S then R), on
`--runs` noisy runs each.

    python benchmarks/event_probe.py --profile paper --seeds 0-9 --events S,W [--runs 20]
        [--source-set KEY=VALUE ...] [--set KEY=VALUE ...] [--workers 2] [--store DIR] [--out FILE]

The stored infants are those of the config with `--source-set` (learned first where absent);
`--set` makes the variant whose event skills are replayed. With `--landscape`, each skill's
cost landscape along PI^BB's updates is kept too (per focus and update, over the update's noisy
runs: the mean cost, the share producing the event, the share ending with the tool within the
event margin of the toy, and the median gap beyond that margin and push seen by the eye).
Writes benchmarks/results/event_probe_<profile>.json.
"""

from __future__ import annotations

import tooluse_cli  # noqa: F401  (first: it pins the portable kernels before numpy loads)

# isort: split
import dataclasses
import json
import time

import numpy as np

from common import config, result_path, study_args
from tooluse_cli import events
from tooluse_cli.config import load_config
from tooluse_cli.executors import LocalExecutor
from tooluse_cli.mind.tasks import seen_shift
from tooluse_cli.plugins import resolve_detectors
from tooluse_cli.provenance import provenance
from tooluse_cli.store import RunStore
from tooluse_cli.study.runner import ensure_libraries


class Landscape:
    """Stands in for an event task in free play's `tasks`, recording every run it costs; the
    skill's SearchUpdate events mark where each update's runs begin."""

    def __init__(self, task):
        self.task, self.name = task, task.name
        self.runs: list[tuple[float, bool, float, float]] = []  # cost, event, gap, push
        self.marks: list[tuple[int, int]] = []  # (update, index of its first run)

    def success(self, r) -> bool:
        return self.task.success(r)

    def cost(self, r) -> float:
        c = self.task.cost(r)
        self.runs.append((c, self.task.success(r), float(r.tool_gap), seen_shift(r.change)))
        return c

    def progress(self, event) -> None:
        if isinstance(event, events.SearchUpdate) and event.skill == self.name:
            self.marks.append((event.update, len(self.runs)))

    def updates(self) -> list[list[dict]]:
        """Per focus, per update: the summary of its runs. What follows a focus's last update
        (its final candidates, more exploration) is left out by taking as many runs as the
        update before it took."""
        margin = self.task.tool_margin
        ends = [at for _, at in self.marks[1:]] + [len(self.runs)]
        focuses: list[list[dict]] = []
        for i, ((u, at), end) in enumerate(zip(self.marks, ends)):
            last = i + 1 == len(self.marks) or self.marks[i + 1][0] == 1
            if last and u > 1:
                end = at + (at - self.marks[i - 1][1])
            rows = np.array(self.runs[at:end], dtype=float)
            if u == 1:
                focuses.append([])
            focuses[-1].append(
                {
                    "update": u,
                    "cost": round(float(rows[:, 0].mean()), 4),
                    "event": round(float(rows[:, 1].mean()), 3),
                    "at_toy": round(float((rows[:, 2] <= margin).mean()), 3),
                    "gap_m": round(float(np.median(np.maximum(rows[:, 2] - margin, 0))), 4),
                    "push_m": round(float(np.median(np.minimum(rows[:, 3], 1.0))), 4),
                }
            )
        return focuses


def probe_task(args) -> dict:
    """In a worker: one infant's event skill `name` replayed under `cfg_data`, then its routes."""
    from tooluse_cli.executors import InWorker, ensure_world
    from tooluse_cli.phases.free_play import Exploration, FreePlay
    from tooluse_cli.phases.routes import route_rates
    from tooluse_cli.plugins import resolve_detectors

    cfg_data, source, name, runs, landscape = args
    cfg = ensure_world(cfg_data).cfg
    ex = InWorker()
    play = FreePlay(cfg, source.seed, resolve_detectors(cfg, [name]), ex)
    recorder = Landscape(play.tasks[name]) if landscape else None
    if recorder is not None:
        play.tasks[name], play.progress = recorder, recorder.progress
    explored = Exploration(play).replay(source.event_log)
    theta, _, competence = explored.learned[name]
    spliced = dataclasses.replace(
        source,
        skills={**source.skills, name: dataclasses.replace(source.skills[name], theta=theta)},
    )
    routes = route_rates(cfg, spliced, ex, cfg.lab_far_condition, runs, [name])
    before = route_rates(cfg, source, ex, cfg.lab_far_condition, runs, [name])
    return {
        **({"landscape": recorder.updates()} if recorder is not None else {}),
        "seed": source.seed,
        "event": name,
        "focuses": len(explored.focuses[name]),
        "competence": competence,
        "check_rates": explored.focuses[name],
        "trials": play.trials,
        "same_as_source": bool(np.array_equal(theta, source.skills[name].theta)),
        "single_from_far": routes.single[name],
        "then_R_from_far": routes.then_r[name],
        "source": {
            "competence": source.skills[name].competence,
            "single_from_far": before.single[name],
            "then_R_from_far": before.then_r[name],
        },
    }


def main() -> None:
    def extra(ap):
        ap.add_argument("--events", default="S,W")
        ap.add_argument("--runs", type=int, default=20)
        ap.add_argument("--source-set", action="append", default=[], metavar="KEY=VALUE")
        ap.add_argument("--landscape", action="store_true", help="keep the cost landscape")

    args, seeds = study_args(__doc__, extra)
    cfg = config(args)
    source_cfg = load_config(args.profile, overrides=args.source_set)
    names = args.events.split(",")
    store = RunStore(args.store)
    t0 = time.perf_counter()
    make = lambda: LocalExecutor(cfg, args.workers)  # noqa: E731
    sources = ensure_libraries(
        source_cfg,
        seeds,
        store,
        lambda: LocalExecutor(source_cfg, args.workers),
        resolve_detectors(source_cfg, None),
    )
    data = cfg.model_dump(mode="json")
    tasks = [
        (data, sources[s], n, args.runs, args.landscape)
        for s in seeds
        for n in names
        if n in sources[s].skills
    ]
    with make() as ex:
        done = sorted(ex.imap_unordered(probe_task, tasks), key=lambda r: (r["event"], r["seed"]))
    per_event: dict[str, dict] = {}
    for r in done:
        per_event.setdefault(r.pop("event"), {})[str(r.pop("seed"))] = r
    summary = {}
    for name, by_seed in per_event.items():
        rows = list(by_seed.values())
        summary[name] = {
            "infants": len(rows),
            "hook_then_R_ge_0.7": sum(r["then_R_from_far"] >= 0.7 for r in rows),
            "source_hook_then_R_ge_0.7": sum(r["source"]["then_R_from_far"] >= 0.7 for r in rows),
            "mean_then_R": round(float(np.mean([r["then_R_from_far"] for r in rows])), 3),
            "source_mean_then_R": round(
                float(np.mean([r["source"]["then_R_from_far"] for r in rows])), 3
            ),
            "single_from_far_max": max(r["single_from_far"] for r in rows),
            "competent": sum(
                (r["competence"] or 0) >= cfg.learning.competence.threshold for r in rows
            ),
            "mean_trials": round(float(np.mean([r["trials"] for r in rows]))),
        }
        for seed, r in by_seed.items():
            print(
                name,
                seed,
                f"then R {r['source']['then_R_from_far']:.2f} -> {r['then_R_from_far']:.2f}",
                f"competence {r['source']['competence']} -> {r['competence']}",
                f"({r['focuses']} focuses, {r['trials']} trials)",
                flush=True,
            )
    result = {
        "benchmark": "event_probe",
        "profile": args.profile,
        "seeds": seeds,
        "runs": args.runs,
        "source_set": args.source_set,
        "summary": summary,
        "wall_s": round(time.perf_counter() - t0, 1),
        "per_event": per_event,
        **provenance(cfg),
    }
    out = result_path(args, f"event_probe_{args.profile}")
    out.write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
