"""How well free play's search learns event skills, for a candidate setting, without learning
whole infants: each infant's exploration is run once with every detector watching (its log
kept under the store), then each event skill is learned alone from that log
(free_play.Exploration.replay: free play is separable by event class, so a one-skill
infant learns exactly the full infant's skill; no R, P or affordances). Per skill and infant:

- the learning curve: the share of practice runs producing the event before the updates and
  at each update of each focus (a figure: mean curves, one line per result file given to
  `--plot`);
- competence (the best far condition's check rate) and the trials the skill cost;
- what it leaves from the lab's far posture (or the condition `--from` names) on `--runs`
  noisy runs: the event's share, the share ending with the blade behind the toy (within the
  event margin, behind its centre along the push) and where toy and blade end (`--runs 0`:
  the skills alone, nothing run from there);
- with gated skills, each primitive's check rate and the far primitives competent, by
  condition.

    python benchmarks/skill_probe.py --seeds 0-9 --skills S,W [--set KEY=VALUE ...] [--runs 10]
        [--from CONDITION]   (what the skills leave from there; default the lab's far)
        [--then-r]   (R learned too, once per infant: each skill then R from the far posture)
        [--stored-r]   (instead: the R of the profile's stored infant; R does not depend on
                        the event settings, so it is the R the variant's infant would learn)
        [--skills-from RESULT.json]   (the event skills of an earlier probe, not relearned)
    python benchmarks/skill_probe.py --plot A.json B.json [--figure FILE] [--skills S,W]

Writes benchmarks/results/skill_probe_<profile>.json (a variant under results/variants/).
"""

from __future__ import annotations

import tooluse_cli  # noqa: F401  (first: it pins the portable kernels before numpy loads)

# isort: split
import hashlib
import json
import os
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from common import config, infants, result_path, study_args
from tooluse_cli.bodies.tool import footprint_gap
from tooluse_cli.config import config_to_dict
from tooluse_cli.executors import LocalExecutor
from tooluse_cli.motor import GatedPrimitives
from tooluse_cli.phases.free_play import Exploration, FreePlay
from tooluse_cli.phases.free_play.extrinsic import learn_extrinsic
from tooluse_cli.phases.rollouts import name_code, repeated_jobs, run_dmp
from tooluse_cli.phases.routes import route_rates
from tooluse_cli.plugins import resolve_detectors
from tooluse_cli.provenance import provenance


def exploration_log(
    cfg, seed: int, ex, store: Path, need_starts: bool = False
) -> tuple[list[dict], dict]:
    """The infant's exploration, every detector watching: its event log and the best random
    actions R and P start from (kept in the store, keyed by what exploration depends on: seed,
    the explore and DMP settings, the scene)."""
    L = cfg.learning
    what = json.dumps(
        [seed, L.explore.model_dump(), L.dmp.model_dump(), config_to_dict(cfg)["conditions"]],
        sort_keys=True,
    )
    path = store / "skill_probe" / f"log_{hashlib.sha256(what.encode()).hexdigest()[:16]}.json"
    old = path.exists() and isinstance(json.loads(path.read_text()), list)  # a log alone
    if old and not need_starts:
        return json.loads(path.read_text()), {}
    if not path.exists() or old:
        play = FreePlay(cfg, seed, resolve_detectors(cfg, None), ex)
        watching = Exploration(play)
        watching.occurred = lambda fired, theta, c: watching.log.append(  # log only: no focus
            {"trial": watching.explored, "condition": c, "events": fired}
        )
        watching.run()
        starts = {
            n: [(cost, trial, theta.tolist()) for cost, trial, theta in v]
            for n, v in watching.extrinsic_start.items()
        }
        path.parent.mkdir(parents=True, exist_ok=True)
        # Written whole then renamed: a probe beside this one never reads half a log.
        part = path.with_suffix(f".{os.getpid()}.part")
        part.write_text(json.dumps({"log": watching.log, "extrinsic_start": starts}))
        part.replace(path)
    kept = json.loads(path.read_text())
    starts = {
        n: [(c, t, np.array(th)) for c, t, th in v] for n, v in kept["extrinsic_start"].items()
    }
    return kept["log"], starts


def learn_r(cfg, seed: int, starts: dict, ex):
    """R as free play learns it (from exploration's best random actions; the same whatever
    event skills the infant has). -> (its parameters, trials, its primitives' searches)"""
    play = FreePlay(cfg, seed, resolve_detectors(cfg, []), ex)
    explored = Exploration(play)
    explored.extrinsic_start = starts
    return learn_extrinsic(play, explored, "R"), play.trials, play.searches["R"]


def stored_rs(args, seeds: list[int]) -> dict:
    """The R of each of the profile's infants (its defaults), from the store (learned first where
    absent, as the route probe does). -> {seed: R's parameters}"""
    from tooluse_cli.config import load_config

    libraries = infants(load_config(args.profile), args, seeds)
    return {seed: lib.skills["R"].parameters for seed, lib in libraries.items()}


def ends(cfg, play, name: str, theta, runs: int, where: str) -> dict:
    """The skill from condition `where` on `runs` noisy runs: what it leaves."""
    task = play.tasks[name]
    key = (play.seed, 0x9B0BE, name_code(name))
    rs = play.ex.map(
        run_dmp, repeated_jobs(name, theta, {where: play.states[where]}, runs, key, cfg.learning)
    )
    margin = cfg.learning.event.tool_margin
    behind = [
        footprint_gap(r.end.posture, r.end.toy.xyz) <= margin and task.pushed_from_behind(r)
        for r in rs
    ]
    toy = np.array([r.end.toy.xyz[:2] - r.start.toy.xyz[:2] for r in rs])
    blade = np.array([r.tip_end[:2] - r.end.toy.xyz[:2] for r in rs])
    return {
        "event": float(np.mean([task.success(r) for r in rs])),
        "blade_behind": float(np.mean(behind)),
        "toy_moved_xy_m": np.round(np.median(toy, axis=0), 4).tolist(),
        "blade_from_toy_xy_m": np.round(np.median(blade, axis=0), 4).tolist(),
    }


def learn_alone(
    cfg, seed: int, name: str, log: list[dict], ex, runs: int, r=None, kept=None, where=None
) -> dict:
    """One event skill learned alone from the logged exploration (or, with `kept`, a probe
    result's entry for it, its learning reused); what it leaves from condition `where` (the
    lab's far posture unless named; the result's key "far" or the condition's name) and, with
    R's parameters `r`, the skill then R from there (phases/routes.py) on `runs` noisy runs."""
    where = where or cfg.lab_far_condition
    at = ends_key(cfg, where)
    play = FreePlay(cfg, seed, resolve_detectors(cfg, [name]), ex)
    if kept is not None:
        if not kept["found"]:
            return kept
        out = {k: v for k, v in kept.items() if k != at}
        theta = parameters_of(kept)
    else:
        t0 = time.perf_counter()
        explored = Exploration(play).replay(log)
        if name not in explored.learned:
            return {"found": False}
        theta, first, competence = explored.learned[name]
        out = {
            "found": True,
            "first_trial": first,
            "competence": competence,
            "trials": play.trials,
            "wall_s": round(time.perf_counter() - t0, 1),
            "searches": play.searches.get(name, []),
            # the kept primitive's check rate from each condition (gated skills)
            "primitive_rates": {c: r for c, (_, r) in explored.primitives.get(name, {}).items()},
            **parameters_entry(theta),
        }
    if not runs:  # the skill alone: nothing run from `where`
        return out
    out[at] = ends(cfg, play, name, theta, runs, where)
    if r is not None:
        two = SimpleNamespace(
            seed=seed,
            skills={name: SimpleNamespace(parameters=theta), "R": SimpleNamespace(parameters=r)},
        )
        routes = route_rates(cfg, two, ex, where, runs, [name, "R"])
        out[at]["then_R"] = routes.then_r[name]
        out[at]["R_alone"] = routes.single["R"]
    return out


def parameters_entry(theta) -> dict:
    """A skill's parameters as a result's entry: "theta", or for gated primitives "gate" (the
    practice postures and each one's DMP)."""
    if isinstance(theta, GatedPrimitives):
        return {"gate": {"postures": theta.postures.tolist(), "thetas": theta.thetas.tolist()}}
    return {"theta": np.asarray(theta).tolist()}


def parameters_of(entry: dict):
    """The parameters `parameters_entry` wrote."""
    if "gate" in entry:
        gate = entry["gate"]
        return GatedPrimitives(np.array(gate["postures"]), np.array(gate["thetas"]))
    return np.array(entry["theta"])


def focus_curve(searches: list[dict], attempt: int = 0) -> list[float]:
    """The event share before the updates and at each update of one focus: its one search's,
    or over its gated primitives' searches, each weighed by its practice runs a sample (so
    that it is the share of the focus's runs, as the ungated search's is)."""
    own = [s for s in searches if s["attempt"] == attempt]
    if not own:
        return []
    if own[0].get("primitive") is None:
        return [own[0]["start_share"], *own[0]["shares"]]
    n = min(len(s["shares"]) for s in own) + 1
    curves = np.array([[s["start_share"], *s["shares"]][:n] for s in own])
    weights = np.array([s["runs"] for s in own], float)
    return (weights @ curves / weights.sum()).tolist()


def primitive_curves(rows: list[dict]) -> dict[str, list[float]]:
    """The mean first-focus curve of each gated primitive, by its condition."""
    by: dict[str, list] = {}
    for r in rows:
        for s in r["searches"]:
            if s["attempt"] == 0 and s.get("primitive"):
                by.setdefault(s["primitive"], []).append([s["start_share"], *s["shares"]])
    return {c: np.round(ragged_mean(v), 3).tolist() for c, v in by.items()}


def mean_curves(rows: list[dict], step: int = 40) -> dict:
    """The curve of the mean of each gated primitive, by condition, averaged over infants: the
    success share of its mean's check against the trials its search had spent, on a grid of
    `step` trials, a stopped primitive keeping its last check (the kept primitive is the best
    checked, so this is the mean's success, not the best check's)."""
    by: dict[str, list] = {}
    for r in rows:
        for s in r["searches"]:
            if s["attempt"] == 0 and s.get("mean_curve"):
                by.setdefault(s["primitive"], []).append([tuple(p) for p in s["mean_curve"]])
    out = {}
    for c, curves in by.items():
        grid = np.arange(0, max(t for pts in curves for t, _ in pts) + step, step)
        values = [
            [next((v for t, v in reversed(pts) if t <= g), pts[0][1]) for g in grid]
            for pts in curves
        ]
        out[c] = {"trials": grid.tolist(), "share": np.round(np.mean(values, 0), 3).tolist()}
    return out


def far_competent(rows: list[dict]) -> float | None:
    """The far primitives kept competent (check rate >= 0.8), on average over the infants."""
    counts = [
        sum(rate >= 0.8 for c, rate in r["primitive_rates"].items() if c != "close")
        for r in rows
        if "primitive_rates" in r
    ]
    return round(float(np.mean(counts)), 2) if counts else None


def ragged_mean(curves: list[list[float]]) -> list[float]:
    """The mean of curves of different lengths (searches that stop at their own update), at each
    point over the curves that reach it."""
    if not curves:
        return []
    padded = np.full((len(curves), max(map(len, curves))), np.nan)
    for i, c in enumerate(curves):
        padded[i, : len(c)] = c
    return np.nanmean(padded, axis=0).tolist()


def ends_key(cfg, where: str) -> str:
    """A result's key for what skills leave from `where`: "far" for the lab's far posture."""
    return "far" if where == cfg.lab_far_condition else where


def summary(infants: dict, skills: list[str], at: str = "far") -> dict:
    out = {}
    for name in skills:
        rows = [v[name] for v in infants.values() if v[name]["found"]]
        pairs = [r[at]["then_R"] for r in rows if "then_R" in r.get(at, {})]
        firsts = [focus_curve(r["searches"]) for r in rows if r["searches"]]
        curve = ragged_mean(firsts)
        ran = [r[at] for r in rows if at in r]  # what the skills left from there (--runs > 0)
        out[name] = {
            "found": len(rows),
            "competent_0.8": sum((r["competence"] or 0) >= 0.8 for r in rows),
            f"{at}_event_0.7": sum(e["event"] >= 0.7 for e in ran) if ran else None,
            f"{at}_blade_behind_0.7": sum(e["blade_behind"] >= 0.7 for e in ran) if ran else None,
            "mean_trials": round(float(np.mean([r["trials"] for r in rows])), 1) if rows else 0,
            "then_R_0.7": sum(p >= 0.7 for p in pairs) if pairs else None,
            "first_focus_curve": np.round(curve, 3).tolist(),
            "first_focus_curve_by_primitive": primitive_curves(rows),
            "far_primitives_competent": far_competent(rows),
            "competent_by_condition": competent_by_condition(rows),
            "competent_from_some_far_posture": sum(
                any(v >= 0.8 for c, v in r.get("primitive_rates", {}).items() if c != "close")
                for r in rows
            ),
            "mean_curve_by_primitive": mean_curves(rows),
        }
    return out


def competent_by_condition(rows: list[dict]) -> dict[str, int]:
    """Per condition, the infants whose kept primitive there is competent (check rate >= 0.8)."""
    counts: dict[str, int] = {}
    for r in rows:
        for c, rate in r.get("primitive_rates", {}).items():
            counts[c] = counts.get(c, 0) + int(rate >= 0.8)
    return counts


def resummarised(result: dict) -> dict:
    """A result's summary made anew from its infants by today's `summary`: files made before
    a summary field existed get it."""
    skills = sorted(
        {n for inf in result["infants"].values() for n, v in inf.items() if isinstance(v, dict)}
    )
    return summary(result["infants"], skills, result.get("at", "far"))


def plot(files: list[Path], figure: Path, only: list[str] | None = None) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    results = [json.loads(f.read_text()) for f in files]
    for r in results:
        r["summary"] = resummarised(r)
    skills = [s for s in sorted({s for r in results for s in r["summary"]}) if s in (only or [s])]
    gated = [
        (f, r)
        for f, r in zip(files, results)
        if any(r["summary"][n].get("first_focus_curve_by_primitive") for n in r["summary"])
    ]
    means = [
        (f, r)
        for f, r in zip(files, results)
        if any(r["summary"][n].get("mean_curve_by_primitive") for n in r["summary"])
    ]
    # the focus curves (left out where every result has curves of the mean: a per-posture
    # focus's curve over all its runs is a point or two), each gated result's curves by
    # primitive, then the curves of the mean
    focus = len(means) < len(results)
    rows = focus + len(gated) + bool(means)
    fig, axes = plt.subplots(
        rows, len(skills), figsize=(4.6 * len(skills), 4.2 * rows + 1.2), squeeze=False
    )
    for ax, name in zip(axes[0] if focus else [], skills):
        for f, r in zip(files, results):
            curve = r["summary"].get(name, {}).get("first_focus_curve", [])
            if curve:
                s = r["summary"][name]
                label = f"{r.get('label') or f.stem} (competent {s['competent_0.8']}/{s['found']})"
                ax.plot(range(len(curve)), curve, marker="o", label=label)
        ax.set(
            title=f"{name}: first focus, all its runs",
            xlabel="update (0: the start)",
            ylabel="event share",
        )
        ax.set_ylim(0, None)  # event shares of a focus are small: scale to them
        # the legend below the axes, off the curves
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(0.0, -0.16))
    for row, (f, r) in enumerate(gated, start=int(focus)):
        for ax, name in zip(axes[row], skills):
            by = r["summary"].get(name, {}).get("first_focus_curve_by_primitive", {})
            for condition, curve in sorted(by.items()):  # the colours of the row below
                ax.plot(range(len(curve)), curve, marker=".", label=condition)
            ax.set(
                title=f"{name}, {r.get('label') or f.stem}: by primitive",
                xlabel="update (0: the start)",
                ylabel="event share of its runs",
            )
            ax.set_ylim(0, None)
            ax.legend(fontsize=7)
    styles = ["-", "--", ":", "-."]
    for ax, name in zip(axes[-1] if means else [], skills):
        for (f, r), style in zip(means, styles):
            by = r["summary"].get(name, {}).get("mean_curve_by_primitive", {})
            for k, (condition, curve) in enumerate(sorted(by.items())):
                label = f"{r.get('label') or f.stem}: {condition}"
                ax.plot(curve["trials"], curve["share"], style, color=f"C{k}", label=label)
        ax.set(
            title=f"{name}: the kept primitive's mean, on fresh runs",
            xlabel="trials its search had spent",
            ylabel="success share of its check",
        )
        ax.set_ylim(0, 1)
        ax.legend(fontsize=6)
    fig.tight_layout()
    figure.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(figure, dpi=120)
    print(f"wrote {figure}")
    print(table(files, results, skills))


def table(files: list[Path], results: list[dict], skills: list[str]) -> str:
    """A markdown table of the results side by side: per skill, infants competent (>= 0.8 from
    some far posture), firing its event from the measured condition (the far posture unless
    `--from` named another) in >= 0.7 of runs, leaving the blade behind the toy there in
    >= 0.7, skill then R >= 0.7 (where measured), trials."""
    rows = [
        "| setting | skill | competent >= 0.8 | from | event >= 0.7 | blade behind >= 0.7 "
        "| then R >= 0.7 | far primitives >= 0.8 | trials a skill |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for f, r in zip(files, results):
        n, at = len(r["seeds"]), r.get("at", "far")
        for name in skills:
            s = r["summary"].get(name)
            if s is None:
                continue

            def of(key):  # "-" where not measured (--runs 0, no R)
                return "-" if s.get(key) is None else f"{s[key]} of {n}"

            rows.append(
                f"| {r.get('label') or f.stem} | {name} | {s['competent_0.8']} of {n} | {at} "
                f"| {of(f'{at}_event_0.7')} | {of(f'{at}_blade_behind_0.7')} | {of('then_R_0.7')} "
                f"| {s.get('far_primitives_competent') or '-'} of 3 | {s['mean_trials']:.0f} |"
            )
    return "\n".join(rows)


def main() -> None:
    def extra(ap):
        ap.add_argument(
            "--skills", help="the skills to learn (default S,W) or, with --plot, to draw"
        )
        ap.add_argument("--runs", type=int, default=10)
        ap.add_argument("--label", default="")
        ap.add_argument(
            "--then-r", action="store_true", help="learn R too: each skill then R from far"
        )
        ap.add_argument(
            "--stored-r",
            action="store_true",
            help="each skill then the stored infant's R (the profile's defaults) from far",
        )
        ap.add_argument("--plot", nargs="*", type=Path)
        ap.add_argument(
            "--skills-from",
            type=Path,
            help="a probe result whose learned skills to reuse (their learning settings), "
            "e.g. to measure another R after them",
        )
        ap.add_argument("--figure", type=Path, default=Path("docs/figures/skill_probe.png"))
        ap.add_argument(
            "--from",
            dest="where",
            help="the condition to measure what the skills leave from (default: the lab's far)",
        )

    args, seeds = study_args(__doc__, extra)
    if args.plot:
        return plot(args.plot, args.figure, args.skills.split(",") if args.skills else None)
    cfg, skills = config(args), (args.skills or "S,W").split(",")
    where = args.where or cfg.lab_far_condition
    if where not in cfg.conditions:
        raise SystemExit(f"--from {where!r}: not a condition ({', '.join(cfg.conditions)})")
    at = ends_key(cfg, where)
    reused = json.loads(args.skills_from.read_text())["infants"] if args.skills_from else {}
    out = result_path(args, f"skill_probe_{args.profile}")
    t0 = time.perf_counter()
    infants = {}
    stored = stored_rs(args, seeds) if args.stored_r else {}
    with LocalExecutor(cfg, workers=args.workers) as ex:
        for seed in seeds:
            log, starts = exploration_log(cfg, seed, ex, args.store, args.then_r)
            r = stored.get(seed)
            if args.then_r:
                r, r_trials, _ = learn_r(cfg, seed, starts, ex)
            kept = reused.get(str(seed), {})
            infants[seed] = {
                name: learn_alone(cfg, seed, name, log, ex, args.runs, r, kept.get(name), where)
                for name in skills
            }
            if args.then_r:
                infants[seed]["R_trials"] = r_trials
            got = {
                n: (v.get("competence"), v.get(at, {}).get("blade_behind"))
                + ((v.get(at, {}).get("then_R"),) if r is not None else ())
                for n, v in infants[seed].items()
                if n in skills
            }
            what = f"competence, {at} blade behind" + (", then R" if r is not None else "")
            print(f"seed {seed}: ({what}) {got}", flush=True)
            for n in skills:
                rates = infants[seed][n].get("primitive_rates")
                if rates:  # each primitive's check rate, and its search's trials
                    spent = {
                        s["primitive"]: s.get("trials")
                        for s in infants[seed][n]["searches"]
                        if s.get("primitive")
                    }
                    print(
                        f"  {n}: "
                        + ", ".join(
                            f"{c} {v:.2f} ({spent.get(c)} trials)" for c, v in rates.items()
                        ),
                        flush=True,
                    )
    result = {
        "label": args.label,
        "seeds": seeds,
        "set": args.set,
        "from": where,
        "at": at,  # the key of what the skills leave from there
        "wall_s": round(time.perf_counter() - t0, 1),
        "summary": {},
        "infants": infants,
        "provenance": provenance(cfg),
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=1))  # the infants first: a summary's bug loses nothing
    result["summary"] = summary(infants, skills, at)
    out.write_text(json.dumps(result, indent=1))
    print(json.dumps(result["summary"], indent=1))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
