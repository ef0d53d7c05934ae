"""Where planning settles, per infant and number of planning sequences N (docs/model.md, The
lab): the lab's planning replayed on the stored library exactly as a lab job runs it (the same
setting's stream), then, without physics, the chain the test policy follows from the condition
(at each step its most probable skill and that probability, imagined by the forward models'
blend, up to the goal or `lab.max_actions`), whether that chain reaches the goal in the blend's
imagination, and the test policy's success in a sampled imagination (outcomes drawn from those
the infant saw, `--imagined-runs` sequences: how often its chains worked in free play); and,
with `--tests` > 0, the lab's real test after that planning (the number `tooluse test-lab`
and the study get for the setting).

    python benchmarks/planning_probe.py --seeds 0-9 [--sequences 0,10,...,100]
        [--condition far] [--tests 10] [--imagined-runs 200] [--workers 2] [--store DIR]
        [--set KEY=VALUE ...] [--out FILE]

Libraries come from the run store (learned first where absent). Writes
benchmarks/results/planning_probe_<profile>.json.
"""

from __future__ import annotations

import tooluse_cli  # noqa: F401  (first: it pins the portable kernels before numpy loads)

# isort: split
import time

import numpy as np

from common import config, executor, finish, infants, study_args


def greedy_chain(lab, q, image) -> dict:
    """The test policy's most probable skill at each step, following the blend's imagination."""
    steps = []
    for _ in range(lab.max_actions):
        cands, p = lab.policy(image, q)
        k = int(np.argmax(p))
        image = lab.imagine(image, cands[k])
        goal = lab.imagined_goal(image)
        steps.append({"skill": cands[k], "p": round(float(p[k]), 3)})
        if goal:
            break
    return {
        "chain": "".join(s["skill"] for s in steps),
        "steps": steps,
        "imagined_retrieved": bool(goal),
    }


def sampled_success(lab, q, image0, runs: int, rng) -> float:
    """The test policy's success over `runs` sequences imagined with sampled outcomes."""
    wins = 0
    for _ in range(runs):
        image = image0
        for _ in range(lab.max_actions):
            skill, _, _ = lab.choose(image, q, rng=rng)
            image = lab.imagine(image, skill, rng)
            if lab.imagined_goal(image):
                wins += 1
                break
    return wins / runs


def probe_task(args) -> dict:
    """In a worker: one infant at one N: planning as the lab job runs it, the chain it leaves,
    then the real test on the same stream."""
    from tooluse_cli.executors import InWorker, ensure_world
    from tooluse_cli.phases.lab import Lab, lab_condition, lab_rng, lab_test_rng
    from tooluse_cli.plugins import lab_strategies

    cfg_data, library, label, n, tests, imagined_runs = args
    cfg = ensure_world(cfg_data).cfg
    skills = sorted(library.skills)
    condition = lab_condition(cfg, label)
    lab = Lab(
        cfg, library, skills, InWorker(), lab_rng(library.seed, "planning", n, skills, condition)
    )
    q = lab.new_q()
    lab_strategies(cfg)["planning"].learn(lab=lab, condition=condition, sequences=n, q=q)
    image0 = library.condition_images[condition]
    out = {
        "seed": library.seed,
        "sequences": n,
        **greedy_chain(lab, q, image0),
        "q": {a: round(v, 3) for a, v in q.values(image0).items()},
        "sampled_success": sampled_success(
            lab, q, image0, imagined_runs, np.random.default_rng([library.seed, n, 0x5A3])
        )
        if imagined_runs
        else None,
    }
    if tests:
        traces = lab.run_sequences(
            condition, q, tests, learn=False, rng=lab_test_rng(library.seed, skills, condition)
        )
        out["real_success"] = float(np.mean([bool(t) and t[-1].reward > 0 for t in traces]))
        out["real_chains"] = sorted({"".join(s.chosen for s in t) for t in traces})
    return out


def main() -> None:
    def extra(ap):
        ap.add_argument("--sequences", default="0,10,20,30,40,50,100")
        ap.add_argument("--condition", default="far", choices=["close", "far"])
        ap.add_argument("--tests", type=int, default=10)
        ap.add_argument("--imagined-runs", type=int, default=200)

    args, seeds = study_args(__doc__, extra)
    cfg = config(args)
    levels = [int(n) for n in args.sequences.split(",")]
    t0 = time.perf_counter()
    make, libraries = executor(cfg, args), infants(cfg, args, seeds)
    data = cfg.model_dump(mode="json")
    tasks = [
        (data, libraries[s], args.condition, n, args.tests, args.imagined_runs)
        for s in seeds
        for n in levels
    ]
    with make() as ex:
        done = list(ex.imap_unordered(probe_task, tasks))
    per_seed: dict[str, dict] = {}
    for r in sorted(done, key=lambda r: (r["seed"], r["sequences"])):
        per_seed.setdefault(str(r["seed"]), {})[str(r["sequences"])] = {
            k: v for k, v in r.items() if k not in ("seed", "sequences")
        }
    for seed, by_n in per_seed.items():
        print(
            seed,
            "  ".join(
                f"{n}: {v['chain']}{'+' if v['imagined_retrieved'] else '-'} "
                f"s{v['sampled_success']} r{v.get('real_success')}"
                for n, v in by_n.items()
            ),
            flush=True,
        )
    means = {
        str(n): {
            k: round(float(np.mean([v[str(n)][k] for v in per_seed.values()])), 3)
            for k in ("sampled_success", "real_success")
            if args.tests or k != "real_success"
        }
        for n in levels
    }
    fields = {"condition": args.condition, "tests": args.tests}
    fields |= {"imagined_runs": args.imagined_runs, "means": means, "per_seed": per_seed}
    finish(args, cfg, "planning_probe", t0, "means", fields)


if __name__ == "__main__":
    main()
