"""The study's analysis on synthetic results (no simulation): curves from cells, suddenness of
individual curves with its CI, the claims, Pearson r."""

import numpy as np
import pytest

from tooluse_cli.config import load_config
from tooluse_cli.study import analysis
from tooluse_cli.study.designs import Cell, LabJob
from tooluse_cli.study.statistics import pearson_r, suddenness

AGES = (14, 16, 18, 20, 22, 24)


def synthetic(far_by_design: dict[str, dict[int, list[float]]], close: float = 1.0):
    """Cells and results as the runner returns them: far[design][seed] is the infant's far curve
    over AGES; every close is `close`."""
    cells, results = [], {}
    for d, by_seed in far_by_design.items():
        for seed, curve in by_seed.items():
            for age, far in zip(AGES, curve):
                for condition, rate in (("close", close), ("far", far)):
                    job = LabJob(seed, ("P", "R"), d, age, condition)  # one job per point
                    cells.append(Cell(d, seed, age, condition, job))
                    results[(seed, job.key())] = {"success": rate}
    return cells, results


def step(at: int) -> list[float]:
    """0 before age index `at`, 1 from it: one sudden gain."""
    return [0.0] * at + [1.0] * (len(AGES) - at)


RAMP = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]


def study_numbers(far_by_design):
    cfg = load_config()
    cells, results = synthetic(far_by_design)
    curves = analysis.curves(cells, results)
    cross = {d: analysis.group_means(v, AGES) for d, v in curves.items()}
    by_infant = {
        d: analysis.suddenness_by_infant(v, AGES, cfg.study.min_rise) for d, v in curves.items()
    }
    sudden = {
        d: analysis.suddenness_summary(v, 0, cfg.study.bootstrap) for d, v in by_infant.items()
    }
    return cfg, curves, cross, by_infant, sudden


# H1's ramps and H2's steps, each infant a little different, so that the bootstrap's CI has
# a spread: ramps whose largest gain is 0.2-0.3 of their rise, steps of 0.8-1.0.
UNEVEN_RAMP = [0.0, 0.1, 0.3, 0.5, 0.8, 1.0]


def step_after(at: int, before: float) -> list[float]:
    """`before` from age index 1 until `at`, then 1: a step with a small gain ahead of it."""
    return [0.0] + [before] * (at - 1) + [1.0] * (len(AGES) - at)


def test_h2_steps_are_more_sudden_than_h1_ramps():
    h1 = {s: RAMP if s % 2 else UNEVEN_RAMP for s in range(10)}
    # steps at different ages, as the paper's, some with a small gain ahead of them
    h2 = {s: step(1 + s % 5) if s < 5 else step_after(2 + s % 4, 0.1 * (s % 3)) for s in range(10)}
    te = {s: [max(0.0, v - 0.1) for v in step(1 + s % 5)] for s in range(10)}
    cfg, curves, cross, by_infant, sudden = study_numbers(
        {"h1-planning": h1, "h2-planning": h2, "h2-trial-and-error": te}
    )
    assert curves["h1-planning"][3][18]["far"] == pytest.approx(0.4)
    h1_scores = sorted(by_infant["h1-planning"].values())
    assert h1_scores[0] == pytest.approx(0.2) and h1_scores[-1] == pytest.approx(0.3)
    h2_scores = sorted(by_infant["h2-planning"].values())
    assert h2_scores[0] == pytest.approx(0.8) and h2_scores[-1] == pytest.approx(1.0)
    for d, scores in (("h1-planning", h1_scores), ("h2-planning", h2_scores)):
        s = sudden[d]  # a CI with a spread, inside the infants' range, around their mean
        assert scores[0] <= s["ci_low"] < s["ci_high"] <= scores[-1], (d, s)
        assert s["ci_low"] <= np.mean(scores) <= s["ci_high"], (d, s)
    assert sudden["h2-planning"]["ci_low"] > sudden["h1-planning"]["ci_high"]
    verdicts = analysis.claims(cfg, cross, sudden)
    assert verdicts["h2_more_sudden_than_h1"]["verdict"] == "holds"
    assert verdicts["far_rises_with_age"]["verdict"] == "holds"  # 0 at 14, 1 at 24 on average
    assert verdicts["trial_and_error_below_planning"]["verdict"] == "holds"


def test_curves_that_hardly_rise_are_left_out_and_too_few_cannot_be_judged():
    wavy = [0.0, 0.1, 0.0, 0.1, 0.15, 0.1]  # gains 0.1 + 0.1 + 0.05: it counts
    assert suddenness(wavy, 0.2) == pytest.approx(0.1 / 0.25)
    barely = [0.0, 0.05, 0.05, 0.1, 0.1, 0.15]  # 0.15 in all: undefined
    assert np.isnan(suddenness(barely, 0.2))
    h1 = {s: RAMP for s in range(10)}
    h2 = {s: (step(2) if s < 3 else barely) for s in range(10)}
    cfg, _, cross, by_infant, sudden = study_numbers({"h1-planning": h1, "h2-planning": h2})
    assert sum(np.isfinite(v) for v in by_infant["h2-planning"].values()) == 3
    assert sudden["h2-planning"]["infants_rising"] == 3 and sudden["h2-planning"][
        "mean"
    ] == pytest.approx(1.0)
    verdict = analysis.claims(cfg, cross, sudden)["h2_more_sudden_than_h1"]
    assert verdict["verdict"] == "cannot judge" and "3 of 10" in verdict["because"]


def test_pearson_r_is_numpys():
    rng = np.random.default_rng(3)
    for _ in range(20):
        x, y = rng.random(6), rng.random(6)
        assert pearson_r(x, y) == pytest.approx(np.corrcoef(x, y)[0, 1])
    group = {a: {"far": {"mean": m}} for a, m in zip(AGES, RAMP)}
    infants = {14: 0.0, 16: 0.1, 18: 0.5, 20: 0.8, 22: 0.9}
    r = analysis.pearson_against(group, infants)
    assert r == pytest.approx(np.corrcoef(RAMP[:5], list(infants.values()))[0, 1], abs=1e-4)
    assert np.isnan(pearson_r([0.5] * 4, [0.1, 0.2, 0.3, 0.4]))  # a constant curve


def test_the_close_line_says_what_the_failed_tests_began_with():
    """Each planning design's lowest close: what its failed test sequences began with, counted
    over its infants, from the tests' record (absent in a result from before it: no counts)."""
    cells, results = synthetic({"h1-planning": {s: RAMP for s in range(3)}}, close=0.5)
    for c in cells:
        if c.condition == "close" and c.age == 14:  # per infant: T fails twice, R wins once
            results[(c.seed, c.job.key())]["tests"] = [
                {"skills": ["T", "R"], "retrieved": False},
                {"skills": ["T"], "retrieved": False},
                {"skills": ["R"], "retrieved": True},
                {"skills": ["W", "R", "P"], "retrieved": False},
            ]
    firsts = analysis.first_skills(cells, results, "h1-planning", 14, "close")
    assert firsts == {"T": [6, 0], "R": [3, 3], "W": [3, 0]}
    assert analysis.first_skills(cells, results, "h1-planning", 16, "close") is None
    cfg = load_config()
    cross = {
        "h1-planning": analysis.group_means(analysis.curves(cells, results)["h1-planning"], AGES)
    }
    line = analysis.claims(cfg, cross, {}, {"h1-planning": firsts})
    because = line["close_high_at_every_age"]["because"]
    assert (
        "h1-planning lowest close 0.50 (at 14, the 9 failed tests began with T 6, W 3)" in because
    )
    assert (
        "failed tests" not in analysis.claims(cfg, cross, {})["close_high_at_every_age"]["because"]
    )
