"""From lab results to what the paper reports: individual and group curves, suddenness with
bootstrap CIs, Pearson r against infant data, and the verdict on each claim (docs/model.md, The
study)."""

from __future__ import annotations

import numpy as np

from tooluse_cli.config import Config
from tooluse_cli.study.designs import Cell
from tooluse_cli.study.statistics import at_least, bootstrap_ci, mean_se, pearson_r, suddenness


def curves(cells: list[Cell], results: dict) -> dict[str, dict[int, dict[int, dict[str, float]]]]:
    """{design: {seed: {age: {condition: success}}}}"""
    out: dict = {}
    for c in cells:
        rate = results[(c.seed, c.job.key())]["success"]
        out.setdefault(c.design, {}).setdefault(c.seed, {}).setdefault(c.age, {})[c.condition] = (
            rate
        )
    return out


def first_skills(cells: list[Cell], results: dict, design: str, age: int, condition: str):
    """What a design's test sequences at one age and condition began with, over its infants:
    {first skill: [tests, retrieved]}, most tests first; None when a result predates the
    tests' record."""
    counts: dict[str, list[int]] = {}
    for c in cells:
        if (c.design, c.age, c.condition) != (design, age, condition):
            continue
        tests = results[(c.seed, c.job.key())].get("tests")
        if tests is None:
            return None
        for t in tests:
            n = counts.setdefault(t["skills"][0] if t["skills"] else "-", [0, 0])
            n[0], n[1] = n[0] + 1, n[1] + bool(t["retrieved"])
    return dict(sorted(counts.items(), key=lambda kv: (-kv[1][0], kv[0])))


def lowest_close(group: dict, ages) -> tuple[int, float]:
    """A design's group curve -> the age of its lowest mean `close` (the youngest of equals) and
    that mean."""
    age = min(ages, key=lambda a: (group[a]["close"]["mean"], a))
    return age, group[age]["close"]["mean"]


def group_means(
    by_seed: dict[int, dict[int, dict[str, float]]], ages, conditions=("close", "far")
) -> dict:
    """{age: {condition: {mean, se, n}}} over the infants of one design."""
    out = {}
    for age in ages:
        out[age] = {}
        for cond in conditions:
            vals = [v[age][cond] for v in by_seed.values() if age in v]
            m, se = mean_se(vals)
            out[age][cond] = {"mean": m, "se": se, "n": len(vals)}
    return out


def suddenness_by_infant(by_seed: dict, ages, min_rise: float) -> dict[int, float]:
    """Suddenness of each infant's far curve (NaN: it rose by less than `min_rise`)."""
    return {seed: suddenness([v[a]["far"] for a in ages], min_rise) for seed, v in by_seed.items()}


def suddenness_summary(values: dict[int, float], seed: int, n_boot: int) -> dict:
    vals = np.array(list(values.values()), float)
    rng = np.random.default_rng([seed, 0x5DD])
    mean, lo, hi = bootstrap_ci(vals, rng, n_boot)
    return {
        "mean": json_number(mean),
        "ci_low": json_number(lo),
        "ci_high": json_number(hi),
        "infants_rising": int(np.isfinite(vals).sum()),
        "infants": len(vals),
    }


def suddenness_by_design(cfg: Config, long_curves: dict, first_seed: int) -> tuple[dict, dict]:
    """Each design's infants' suddenness ({design: {seed: value}}) and its bootstrap summary
    ({design: suddenness_summary}), from the longitudinal curves ({design: {seed: curve}})."""
    ages, study = list(cfg.study.ages), cfg.study
    by = {d: suddenness_by_infant(v, ages, study.min_rise) for d, v in long_curves.items()}
    return by, {d: suddenness_summary(v, first_seed, study.bootstrap) for d, v in by.items()}


def pearson_against(group: dict, infant_curve: dict[int, float] | None) -> float | None:
    """r between a design's far group curve and the infant far curve over their common ages;
    None without infant numbers or with fewer than three common ages."""
    if not infant_curve:
        return None
    ages = [a for a in sorted(infant_curve) if a in group]
    if len(ages) < 3:
        return None
    return json_number(
        pearson_r([group[a]["far"]["mean"] for a in ages], [infant_curve[a] for a in ages])
    )


def json_number(x: float) -> float | None:
    """JSON has no NaN: undefined statistics are null."""
    return None if x is None or not np.isfinite(x) else round(float(x), 4)


# The designs the paper's claims are judged on (other designs are listed beside them).
PAPER_DESIGNS = ("h1-planning", "h2-planning")


def claims(cfg: Config, cross: dict, sudden: dict, firsts: dict | None = None) -> dict[str, dict]:
    """The paper's claims as tests on the results, with the thresholds of `cfg.claims`:
    {name: {verdict, holds, because}}. The verdict is "holds", "fails" or "cannot judge": a
    claim about how far curves rise, judged on curves that hardly rise, says nothing. Suddenness
    needs at least `claims.min_rising_share` of each design's infants rising by `study.min_rise`;
    trial and error against planning needs H2-planning's group far curve to rise by
    `study.min_rise`. `holds` is true only for "holds" (what `compare --check` asks).
    firsts: {design: first_skills at its lowest close (`lowest_close`)}: the close line then
    says what the tests that failed there began with."""
    c = cfg.claims
    t = {
        "close": c.close_min,
        "far_young": c.far_young_max,
        "far_old": c.far_old_min,
        "te_gap": c.te_gap_max,
    }
    ages = list(cfg.study.ages)
    young, old = ages[0], ages[-1]
    out = {}

    def far(design, age):
        return cross[design][age]["far"]["mean"]

    def verdict(holds: bool, because: str, judged_because: str | None = None) -> dict:
        if judged_because is not None:
            return {
                "verdict": "cannot judge",
                "holds": False,
                "because": f"{because}; cannot judge: {judged_because}",
            }
        return {"verdict": "holds" if holds else "fails", "holds": bool(holds), "because": because}

    hyps = [d for d in cross if d.endswith("-planning")]
    lows = {d: lowest_close(cross[d], ages) for d in hyps}  # (age, mean)
    # The paper's claims are about its hypotheses; a plugin's (h3) is listed beside them.
    paper = [d for d in hyps if d in PAPER_DESIGNS] or hyps
    beside = [d for d in sudden if d not in PAPER_DESIGNS and d.endswith("-planning")]

    def lowest(d):
        age, mean = lows[d]
        line = f"{d} lowest close {mean:.2f}"
        failed = {k: n - r for k, (n, r) in ((firsts or {}).get(d) or {}).items() if n > r}
        if failed:
            line += (
                f" (at {age}, the {sum(failed.values())} failed tests began with "
                + ", ".join(f"{k} {n}" for k, n in sorted(failed.items(), key=lambda kv: -kv[1]))
                + ")"
            )
        return line

    out["close_high_at_every_age"] = verdict(
        all(lows[d][1] >= t["close"] for d in paper),
        ", ".join(lowest(d) for d in lows) + f" (need >= {t['close']})",
    )
    out["far_rises_with_age"] = verdict(
        all(far(d, young) <= t["far_young"] and far(d, old) >= t["far_old"] for d in paper),
        ", ".join(
            f"{d} far {far(d, young):.2f} at {young} -> {far(d, old):.2f} at {old}" for d in hyps
        )
        + f" (need <= {t['far_young']} and >= {t['far_old']})",
    )
    s1, s2 = sudden.get("h1-planning", {}), sudden.get("h2-planning", {})
    apart = (
        s1.get("ci_high") is not None
        and s2.get("ci_low") is not None
        and s2["ci_low"] > s1["ci_high"]
    )
    few = [
        f"{d} {s.get('infants_rising', 0)} of {s.get('infants', 0)} infants rising"
        for d, s in (("h2", s2), ("h1", s1))
        if s.get("infants_rising", 0) < max(2, at_least(c.min_rising_share, s.get("infants", 0)))
    ]
    out["h2_more_sudden_than_h1"] = verdict(
        apart,
        f"h2 {_ci(s2)} vs h1 {_ci(s1)} (need the CIs apart, h2 above)"
        + "".join(f"; beside: {d} {_ci(sudden[d])}" for d in beside),
        (
            ", ".join(few)
            + f" by {cfg.study.min_rise} (need at least {c.min_rising_share:.0%} of the infants, "
            f"and two)"
        )
        if few
        else None,
    )
    if "h2-planning" in cross and "h2-trial-and-error" in cross:
        gaps = [far("h2-planning", a) - far("h2-trial-and-error", a) for a in ages]
        gap = float(np.mean(gaps))
        rise = far("h2-planning", old) - far("h2-planning", young)
        out["trial_and_error_below_planning"] = verdict(
            0.0 <= gap <= t["te_gap"],
            f"far, planning minus trial-and-error, mean over ages {gap:+.2f} (per age: "
            + ", ".join(f"{g:+.2f}" for g in gaps)
            + f"; need the mean in [0, {t['te_gap']}])",
            None
            if rise >= cfg.study.min_rise
            else f"h2-planning's far rises by {rise:.2f} over the ages (need {cfg.study.min_rise})",
        )
    return out


def _ci(s: dict) -> str:
    if s.get("mean") is None:
        return "undefined (no infant's far curve rose)"
    return f"{s['mean']:.2f} [{s['ci_low']:.2f}, {s['ci_high']:.2f}]"
