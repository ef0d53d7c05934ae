"""Trial throughput: a representative mix of 5 s trials (scripted pushes that move the toy and
exploratory sweeps that mostly miss it, each with the before/after eye and change images), on
1 and on 2 spawned worker processes. Writes benchmarks/results/speed/trial_throughput.json.

    python benchmarks/trial_throughput.py [--trials 60] [--reps 3] [--set KEY=VALUE] [--out FILE]
"""

from __future__ import annotations

import tooluse_cli  # noqa: F401  (first: it pins the portable kernels before numpy loads)

# isort: split
import argparse
import json
import os
import time

import numpy as np

from common import add_variant_args, config, result_path
from tooluse_cli.bodies import kinematics as kin
from tooluse_cli.executors import LocalExecutor, worker_world
from tooluse_cli.provenance import provenance


def make_mix(cfg, n: int, seed: int = 0) -> list[tuple]:
    """Half scripted pushes/strikes from `close`, half smooth random sweeps from any condition."""
    from tooluse_cli.sim.scripted import BladeIK, scripted_action
    from tooluse_cli.sim.world import World

    world, ik, rng = World(cfg), BladeIK(), np.random.default_rng(seed)
    close = world.condition_state("close")
    scripted = [
        scripted_action(ik, close.posture, cfg.conditions["close"].toy_xy, k)
        for k in ("N", "E", "W", "S", "T")
    ]
    names = list(cfg.conditions)
    jobs = []
    for i in range(n):
        if i % 2 == 0:
            jobs.append((scripted[(i // 2) % len(scripted)], "close"))
        else:
            name = names[rng.integers(len(names))]
            q0 = world.condition_state(name).posture
            goal = rng.uniform(kin.Q_MIN, kin.Q_MAX)
            s = np.linspace(0, 1, 101)
            s = 10 * s**3 - 15 * s**4 + 6 * s**5  # minimum-jerk sweep
            jobs.append((q0[:, None] + (goal - q0)[:, None] * s, name))
    return jobs


def run_one(job) -> float:
    trajectory, condition = job
    world = worker_world()
    out = world.run_trial(trajectory, world.condition_state(condition))
    return float(np.linalg.norm(out.toy_displacement))


def measure(cfg, jobs, workers: int) -> dict:
    with LocalExecutor(cfg, workers) as ex:
        ex.map(run_one, jobs[: 2 * workers])  # warm up: every worker built and rendering
        t0 = time.perf_counter()
        moved = ex.map(run_one, jobs)
        wall = time.perf_counter() - t0
    n = len(jobs)
    return {
        "workers": workers,
        "trials": n,
        "wall_s": round(wall, 3),
        "trials_per_s": round(n / wall, 2),
        "real_time_factor_per_worker": round(n * cfg.trial.duration / wall / workers, 1),
        "trials_moving_toy": int(sum(m > 0.005 for m in moved)),
    }


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=60)
    ap.add_argument("--reps", type=int, default=3)
    add_variant_args(ap)
    ap.set_defaults(profile="paper")
    args = ap.parse_args()
    cfg = config(args)
    jobs = make_mix(cfg, args.trials)
    runs = []
    for rep in range(args.reps):
        for workers in (1, 2):
            r = measure(cfg, jobs, workers)
            r["rep"] = rep
            runs.append(r)
            print(json.dumps(r), flush=True)
    best = {w: max(r["trials_per_s"] for r in runs if r["workers"] == w) for w in (1, 2)}
    result = {
        "benchmark": "trial_throughput",
        "date": time.strftime("%Y-%m-%d"),
        "machine": {"cpus": os.cpu_count()},
        "trials_per_s": {"1": best[1], "2": best[2]},
        "speedup_2_vs_1": round(best[2] / best[1], 2),
        "runs": runs,
        **provenance(cfg),
    }
    out = result_path(args, "speed/trial_throughput")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=2) + "\n")
    print(f"trials/s: 1 worker {best[1]}, 2 workers {best[2]}, speed-up {result['speedup_2_vs_1']}")


if __name__ == "__main__":
    main()
