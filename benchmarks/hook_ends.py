"""Where the infants' skills leave blade and toy, against the starts R practises from: each
event skill of each stored infant run from one condition (`--condition`, default the lab's far
posture) on `--runs` noisy runs, then R from where it ended, as the lab chains them. Per run:
did the event fire, how far the toy moved, where the blade's centre ended relative to the toy
(along the push and across it), the nearest of R's practice starts to the arm's end posture
(joint space: the one whose primitive the gate runs), the tool's gap to the toy (the blade's
footprint, `Rollout.tool_gap`) and whether R then retrieved. `--condition all` runs every
condition and adds `at_tip`: per skill and condition, the share of ends within each gap of
`--tips` and R's success from them and from the rest (what a test of "the toy at the tool tip"
would keep as R's practice starts).

    python benchmarks/hook_ends.py --seeds 0-9 [--condition far_side|all] [--skills S,W] [--runs 10]

The infants come from the run store (learned first where absent, as the route probe does).
Writes benchmarks/results/hook_ends_<profile>_<condition>.json.
"""

from __future__ import annotations

import tooluse_cli  # noqa: F401  (first: it pins the portable kernels before numpy loads)

# isort: split
import time

import numpy as np

from common import config, executor, finish, infants, study_args
from tooluse_cli.bodies.state import condition_state
from tooluse_cli.mind.tasks import make_tasks
from tooluse_cli.phases.rollouts import name_code, run_dmp, skill_job
from tooluse_cli.plugins import resolve_detectors


def practice_starts(cfg) -> dict:
    """The starts R could practise from: `close`, the hooked and the moved starts (WorldState)."""
    return {c: condition_state(cfg, c) for c in ["close", *cfg.hooked_starts, *cfg.moved_starts]}


def ends(cfg, lib, name: str, condition: str, runs: int, ex) -> dict:
    """Skill `name` of infant `lib` from `condition` on `runs` noisy runs, then R."""
    start = condition_state(cfg, condition)
    tasks, L = make_tasks(cfg, resolve_detectors(cfg, [name])), cfg.learning
    task = tasks[name]

    def rng(step, k):
        return np.random.default_rng(
            [lib.seed, 0x40E, name_code(condition), name_code(name), step, k]
        )

    first = ex.map(
        run_dmp,
        [
            skill_job(name, lib.skills[name].parameters, start, start.posture, rng(0, k), L)
            for k in range(runs)
        ],
    )
    R = lib.skills["R"].parameters  # R after `name`, as the lab runs it
    then = ex.map(
        run_dmp,
        [
            skill_job("R", R, r.end, start.posture, rng(1, k), L, after=name)
            for k, r in enumerate(first)
        ],
    )
    starts = practice_starts(cfg)
    side = np.asarray(task.side if task.side is not None else (0.0, 0.0), float)
    across_dir = np.array([-side[1], side[0]])
    rows = []
    for r, r2 in zip(first, then):
        blade = r.tip_end[:2] - r.end.toy.xyz[:2]
        gaps = {c: float(np.linalg.norm(r.end.posture - q.posture)) for c, q in starts.items()}
        near = min(gaps, key=gaps.get)
        rows.append(
            {
                "event": bool(task.success(r)),
                "toy_moved_xy_m": np.round(r.end.toy.xyz[:2] - r.start.toy.xyz[:2], 4).tolist(),
                "blade_along_m": round(float(blade @ side), 4),
                "blade_across_m": round(float(blade @ across_dir), 4),
                "blade_from_toy_xy_m": np.round(blade, 4).tolist(),
                "nearest_start": near,
                "nearest_rad": round(gaps[near], 3),
                "tool_gap_m": round(float(r.tool_gap), 4),
                "then_R": bool(tasks["R"].success(r2)),
            }
        )
    fired = [row for row in rows if row["event"]]
    return {
        "event": float(np.mean([row["event"] for row in rows])),
        "then_R": float(np.mean([row["then_R"] for row in rows])),
        "then_R_where_fired": float(np.mean([row["then_R"] for row in fired])) if fired else None,
        "median_abs_across_m": round(float(np.median([abs(x["blade_across_m"]) for x in rows])), 4),
        "median_nearest_rad": round(float(np.median([x["nearest_rad"] for x in rows])), 3),
        "runs": rows,
    }


def at_tip(per_seed: dict, tips: list[float]) -> dict:
    """{skill: {condition: {gap: [share of ends within it, R from those, R from the rest, n]}}}
    over every infant's runs (`ends` rows, by condition)."""
    out: dict = {}
    for by_condition in per_seed.values():
        for c, by_skill in by_condition.items():
            for n, v in by_skill.items():
                out.setdefault(n, {}).setdefault(c, []).extend(v["runs"])
    table: dict = {}
    for n, by_c in out.items():
        for c, rows in by_c.items():
            cell = table.setdefault(n, {}).setdefault(c, {})
            for tip in tips:
                inside = [r["then_R"] for r in rows if r["tool_gap_m"] <= tip]
                rest = [r["then_R"] for r in rows if r["tool_gap_m"] > tip]
                cell[str(tip)] = [
                    round(len(inside) / len(rows), 3),
                    round(float(np.mean(inside)), 3) if inside else None,
                    round(float(np.mean(rest)), 3) if rest else None,
                    len(rows),
                ]
    return table


def main() -> None:
    def extra(ap):
        ap.add_argument("--condition", default=None, help="default: the lab's far condition")
        ap.add_argument("--skills", default="S,W,N,E")
        ap.add_argument("--runs", type=int, default=10)
        ap.add_argument("--tips", default="0.005,0.015,0.03", help="gaps (m) for `at_tip`")

    args, seeds = study_args(__doc__, extra)
    cfg = config(args)
    condition = args.condition or cfg.lab_far_condition
    conditions = list(cfg.conditions) if condition == "all" else [condition]
    t0, per_seed = time.perf_counter(), {}
    libraries = infants(cfg, args, seeds)
    with executor(cfg, args)() as ex:
        for seed, lib in libraries.items():
            per_seed[str(seed)] = by_condition = {
                c: {
                    n: ends(cfg, lib, n, c, args.runs, ex)
                    for n in args.skills.split(",")
                    if n in lib.skills
                }
                for c in conditions
            }
            for c, by_skill in by_condition.items():
                summary = {
                    n: (v["event"], v["then_R"], v["median_abs_across_m"], v["median_nearest_rad"])
                    for n, v in by_skill.items()
                }
                print(seed, c, summary, flush=True)
            if condition != "all":  # one condition: its skills at the top, as before
                per_seed[str(seed)] = by_condition[condition]
    reads = (
        "per skill: (event share, then R share, median |blade across the push|, "
        "median joint distance to R's nearest practice start)"
    )
    fields = {"condition": condition, "runs": args.runs, "reads": reads, "per_seed": per_seed}
    if condition == "all":
        fields["at_tip"] = at_tip(per_seed, [float(t) for t in args.tips.split(",")])
    finish(args, cfg, "hook_ends", t0, "condition", fields, f"_{condition}")


if __name__ == "__main__":
    main()
