"""Where a free-play trial's time goes, part by part, in one process: the DMP's integration, the
physics (Drake's steps), the renders (eye and change views, before and after; the cameras
remember pictures by exact state, so a start from a condition is mostly not rendered again),
the perception (colour masks, change observation, abstraction) and what moving the rollout
between processes costs (its pickle). Then the same trials on `--workers` worker processes as
free play runs them (executor.map over batches), against the sum of their parts: the rest is
the parent's and the pipes'.

The trials are a paper infant's kinds: exploratory actions from the four conditions (random
DMPs, as free play draws them) and practice runs of a skill (one action with motor noise from
every condition, as the search evaluates it).

    python benchmarks/trial_profile.py [--trials 64] [--workers 2] [--set KEY=VALUE] [--out FILE]

Writes benchmarks/results/speed/trial_profile.json.
"""

from __future__ import annotations

import tooluse_cli  # noqa: F401  (first: it pins the portable kernels before numpy loads)

# isort: split
import argparse
import pickle
import time

import numpy as np

from common import add_variant_args, config, result_path, write_result
from tooluse_cli.executors import LocalExecutor, worker_world
from tooluse_cli.phases.free_play import FreePlay
from tooluse_cli.phases.rollouts import dmp_of, rollout_of, run_dmp, with_motor_noise
from tooluse_cli.plugins import resolve_detectors
from tooluse_cli.provenance import provenance


def paper_jobs(cfg, n: int) -> list[tuple]:
    """Half exploratory actions, half practice runs of one action from every condition."""
    play = FreePlay(cfg, 0, resolve_detectors(cfg, None), None)
    rng = np.random.default_rng(7)
    jobs = []
    while len(jobs) < n:
        theta, c = play.random_action(rng)
        jobs.append((theta, play.states[c], None))
        for name, st in play.states.items():
            jobs.append((with_motor_noise(theta, rng, cfg.learning), st, None))
    return jobs[:n]


def parts_of(world, job) -> dict[str, float]:
    """One trial's time by part (s), as run_dmp spends it."""
    theta, start, _ = job
    t = [time.perf_counter()]
    q = dmp_of(world.cfg).rollout(theta, start.posture)
    t.append(time.perf_counter())
    out = world.run_trial(q, start, images=False)
    t.append(time.perf_counter())
    before = (world.cameras.eye(start), world.cameras.change(start))
    t.append(time.perf_counter())
    after = (world.cameras.eye(out.end), world.cameras.change(out.end))
    t.append(time.perf_counter())
    from tooluse_cli.sim.world import TrialImages, TrialOutcome

    outcome = TrialOutcome(
        out.start,
        out.end,
        out.tip_path,
        out.toy_path,
        TrialImages(before[0], after[0], before[1], after[1]),
    )
    t.append(time.perf_counter())
    rollout = rollout_of(world, outcome)
    t.append(time.perf_counter())
    blob = pickle.dumps(rollout, protocol=pickle.HIGHEST_PROTOCOL)
    pickle.loads(blob)
    t.append(time.perf_counter())
    d = np.diff(t)
    return {
        "dmp": d[0],
        "physics": d[1],
        "render_before": d[2],
        "render_after": d[3],
        "perception": d[5],
        "pickle": d[6],
        "pickle_bytes": len(blob),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--trials", type=int, default=64)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--profile", default="paper")
    add_variant_args(ap)
    args = ap.parse_args()
    cfg = config(args)
    jobs = paper_jobs(cfg, args.trials)
    from tooluse_cli.executors import SerialExecutor

    with SerialExecutor(cfg) as ex:
        world = worker_world()
        ex.map(run_dmp, jobs[:4])  # warm up: renderers built
        renders0 = world.cameras.renders
        rows = [parts_of(world, job) for job in jobs]
        renders = world.cameras.renders - renders0
    total = {k: float(np.sum([r[k] for r in rows])) for k in rows[0] if k != "pickle_bytes"}
    per_trial_ms = {k: round(1000 * v / len(rows), 2) for k, v in total.items()}
    in_worker = sum(per_trial_ms.values())
    share = {k: round(v / in_worker, 3) for k, v in per_trial_ms.items()}
    with LocalExecutor(cfg, args.workers) as ex:
        ex.map(run_dmp, jobs[: 2 * args.workers])
        t0 = time.perf_counter()
        for i in range(0, len(jobs), cfg.learning.explore.batch):
            ex.map(run_dmp, jobs[i : i + cfg.learning.explore.batch])
        pooled = time.perf_counter() - t0
    rate = len(jobs) / pooled
    result = {
        "trials": len(jobs),
        "per_trial_ms": per_trial_ms,
        "share_of_worker_time": share,
        "worker_ms_per_trial": round(in_worker, 2),
        "renders_per_trial": round(renders / len(rows), 2),
        "pickle_kb_per_trial": round(np.mean([r["pickle_bytes"] for r in rows]) / 1024, 1),
        "pooled": {
            "workers": args.workers,
            "batch": cfg.learning.explore.batch,
            "trials_per_s": round(rate, 1),
            "trials_per_s_per_worker": round(rate / args.workers, 1),
            "ms_per_trial_per_worker": round(1000 * args.workers / rate, 2),
            "outside_the_trial_share": round(1 - in_worker / (1000 * args.workers / rate), 3),
        },
        "provenance": provenance(cfg),
    }
    out = result_path(args, "speed/trial_profile")
    write_result(out, result)


if __name__ == "__main__":
    main()
