"""The model's measures on a group of infants, each judged by the thresholds of `claims.*`:
`routes` (the two-step structure per infant, phases/routes.py), `lab` (the lab's targets:
planning 0..50, trial and error, P, R, T only) and the study's claims (`pipeline.compare`).
benchmarks/route_probe.py and lab.py, and `tooluse sweep`, all measure through here."""

from __future__ import annotations

import numpy as np

from tooluse_cli.config import Config
from tooluse_cli.study.designs import Cell, LabJob
from tooluse_cli.study.statistics import at_least

PLANNING_LEVELS = (0, 10, 20, 30, 40, 50)
HOOKS = ("W", "S")


# --------------------------------------------------------------------------- routes --
def infant_routes(cfg: Config, library, executor, runs: int) -> dict:
    """One infant's routes from the lab's far posture (every skill alone, every skill then R),
    R from `close`, and what the far conditions afford (the paper's Fig. 6 pattern)."""
    from tooluse_cli.phases.routes import route_rates

    routes = route_rates(cfg, library, executor, cfg.lab_far_condition, runs).as_dict()
    # From `close`: R, and every other skill `close` affords followed by R (what affordances
    # alone choose there, planning or not).
    at_close = sorted(n for n, s in library.skills.items() if s.afforded.get("close") or n == "R")
    close = (
        route_rates(cfg, library, executor, "close", runs, at_close)
        if "R" in library.skills
        else None
    )
    routes["close_R"] = close.single["R"] if close else 0.0
    routes["close_afforded_then_R"] = dict(close.then_r) if close else {}
    routes["close_afforded_then_R_min"] = min(close.then_r.values(), default=1.0) if close else 0.0
    far = [c for c in cfg.conditions if c != "close"]
    afforded = {c: sorted(n for n, s in library.skills.items() if s.afforded.get(c)) for c in far}
    routes["far_afforded"] = afforded
    routes["far_affords_hook_not_R"] = all(
        set(HOOKS) & set(a) and "R" not in a for a in afforded.values()
    )
    return routes


def _route_task(args) -> tuple[int, dict]:
    """In a worker (local or Dask): one infant's routes, its trials run in that worker."""
    from tooluse_cli.executors import InWorker, ensure_world

    cfg_data, library, runs = args
    cfg = ensure_world(cfg_data).cfg
    return library.seed, infant_routes(cfg, library, InWorker(), runs)


def routes_measure(cfg: Config, libraries: dict, make_executor, runs: int) -> dict[str, dict]:
    """Every infant's routes, whole infants side by side on the workers. -> {seed: routes}"""
    data = cfg.model_dump(mode="json")
    with make_executor() as ex:
        done = dict(
            ex.imap_unordered(_route_task, [(data, lib, runs) for lib in libraries.values()])
        )
    return {str(s): done[s] for s in sorted(done)}


def route_targets(cfg: Config, per_seed: dict) -> dict:
    """The two-step structure's targets over the infants (docs/model.md, the two-step
    structure): how many meet each, and whether that is enough."""
    t, n = cfg.claims, len(per_seed)
    # Each target: what an infant must show, and the share of the infants that must show it.
    targets = {
        "single_from_far_le": (
            lambda v: v["best_single"] <= t.route_single_max,
            t.route_single_infants,
        ),
        "hook_then_R_ge": (
            lambda v: v["best_hook_then_R"] >= t.route_pair_min,
            t.route_pair_infants,
        ),
        "R_from_close_ge": (lambda v: v["close_R"] >= t.route_close_R_min, t.route_close_R_infants),
        "far_affords_hook_not_R": (
            lambda v: bool(v["far_affords_hook_not_R"]),
            t.route_afford_infants,
        ),
        "close_afforded_then_R_ge": (
            lambda v: v["close_afforded_then_R_min"] >= t.route_close_pair_min,
            t.route_close_pair_infants,
        ),
        "far_side_affords_ge": (
            lambda v: len(v["far_afforded"][cfg.lab_far_condition]) >= t.route_side_skills,
            t.route_side_infants,
        ),
    }
    counts = {
        k: sum(bool(meets(v)) for v in per_seed.values()) for k, (meets, _) in targets.items()
    }
    needed = {k: at_least(share, n) for k, (_, share) in targets.items()}
    return {
        "infants": n,
        "meeting": counts,
        "needed": needed,
        "claims": {k: counts[k] >= needed[k] for k in targets},
        "hooks": {
            str(s): v["best_hook"]
            for s, v in per_seed.items()
            if v["best_hook_then_R"] >= t.route_pair_min
        },
        "T_hooks": sum(
            v["best_hook"] == "T" and v["best_hook_then_R"] >= t.route_pair_min
            for v in per_seed.values()
        ),
    }


# ------------------------------------------------------------------------------ lab --
def lab_settings(
    names: list[str] | None = None,
) -> dict[str, tuple[str, int, tuple[str, ...] | None]]:
    """The lab's settings (those `names`, unset: all): name -> (strategy, sequences, skills or
    None for all)."""
    out = {f"planning_{n}": ("planning", n, None) for n in PLANNING_LEVELS}
    out["trial_and_error_50"] = ("trial-and-error", 50, None)
    out["planning_50_PRT"] = ("planning", 50, ("P", "R", "T"))
    return out if names is None else {n: s for n, s in out.items() if n in names}


def lab_cells(
    seeds: list[int], skills_of, names: list[str] | None = None
) -> dict[tuple[int, str, str], Cell]:
    """Every (seed, setting, condition) as a study cell (of the settings `names`, unset: all),
    so that the lab runs through the study's runner: whole lab jobs side by side on the
    workers, stored and resumed like the study's."""
    out = {}
    for seed in seeds:
        for name, (strategy, sequences, skills) in lab_settings(names).items():
            chosen = tuple(sorted(skills or skills_of(seed)))
            for condition in ("close", "far"):
                job = LabJob(seed, chosen, strategy, sequences, condition)
                out[(seed, name, condition)] = Cell(f"lab:{name}", seed, 0, condition, job)
    return out


def lab_measure(
    cfg: Config,
    seeds: list[int],
    store,
    make_executor,
    detectors,
    progress=None,
    names: list[str] | None = None,
) -> dict:
    """Every lab setting (`lab_settings`, or those `names`) for every infant: per seed its
    success rates, means."""
    from tooluse_cli.study.runner import run_study

    every = sorted({"P", "R", *detectors})
    cells = lab_cells(seeds, lambda seed: every, names)
    results = run_study(cfg, list(cells.values()), store, make_executor, detectors, progress)
    per_seed: dict[str, dict] = {}
    for (seed, name, condition), cell in cells.items():
        r = results[(seed, cell.job.key())]
        per_seed.setdefault(str(seed), {}).setdefault(name, {})[condition] = {
            "success": r["success"],
            "mean_actions": r["mean_actions_to_success"],
            "wall_s": r.get("wall_s"),
        }
    means = {
        name: {
            c: round(float(np.mean([v[name][c]["success"] for v in per_seed.values()])), 3)
            for c in ("close", "far")
        }
        for name in lab_settings(names)
    }
    return {"per_seed": per_seed, "mean_success": means}


def lab_targets(cfg: Config, means: dict) -> dict[str, bool]:
    """The lab's targets (docs/results.md) on the mean success rates."""
    t = cfg.claims
    far = {n: means[f"planning_{n}"]["far"] for n in PLANNING_LEVELS}
    p50, te, prt = far[50], means["trial_and_error_50"]["far"], means["planning_50_PRT"]
    return {
        f"planning_50_close_ge_{t.close_min}": means["planning_50"]["close"] >= t.close_min,
        f"planning_50_far_ge_{t.far_old_min}": p50 >= t.far_old_min,
        f"planning_0_far_le_{t.far_young_max}": far[0] <= t.far_young_max,
        f"planning_0_close_ge_{t.close_no_planning_min}": means["planning_0"]["close"]
        >= t.close_no_planning_min,
        "far_rises_0_lt_10_lt_30_le_50": far[0] < far[10] < far[30] <= far[50],
        f"far_50_minus_0_ge_{t.far_rise_min}": p50 - far[0] >= t.far_rise_min,
        f"trial_and_error_within_{t.te_gap_max}_not_above": p50 - t.te_gap_max <= te <= p50,
        f"PRT_close_ge_{t.close_min}": prt["close"] >= t.close_min,
    }
