"""The two study commands' work, apart from the command line: which cells they need, running
them (runner), and the summaries (analysis). `compare` is the longitudinal design of every
hypothesis plus the cross-section, against the infant data."""

from __future__ import annotations

from tooluse_cli.config import Config
from tooluse_cli.provenance import provenance
from tooluse_cli.study import analysis
from tooluse_cli.study.designs import cells, cross_section_seeds, longitudinal_seeds, parse_designs
from tooluse_cli.study.runner import run_study


def _plugins(cfg: Config):
    from tooluse_cli.plugins import hypotheses, lab_strategies, resolve_detectors

    return hypotheses(cfg), lab_strategies(cfg), resolve_detectors(cfg, None)


def longitudinal(
    cfg: Config,
    hypothesis: str,
    strategy: str,
    first_seed: int,
    store,
    make_executor,
    progress=None,
    shipped: bool = True,
) -> dict:
    hyps, strategies, detectors = _plugins(cfg)
    design = parse_designs([f"{hypothesis}:{strategy}"], hyps, strategies)[0]
    seeds = longitudinal_seeds(cfg, first_seed)
    need = cells(cfg, [design], hyps, list(detectors), {a: seeds for a in cfg.study.ages})
    results = run_study(cfg, need, store, make_executor, detectors, progress, shipped)
    by_seed = analysis.curves(need, results)[design.name]
    by, summary = analysis.suddenness_by_design(cfg, {design.name: by_seed}, first_seed)
    sudden = by[design.name]
    return {
        "design": design.name,
        "hypothesis": design.hypothesis,
        "strategy": design.strategy,
        "first_seed": first_seed,
        "ages": list(cfg.study.ages),
        "curves": {str(s): {str(a): v for a, v in c.items()} for s, c in by_seed.items()},
        "suddenness": {str(s): analysis.json_number(v) for s, v in sudden.items()},
        "suddenness_summary": summary[design.name],
        "group": _jsonable(analysis.group_means(by_seed, cfg.study.ages)),
        "provenance": provenance(cfg),
    }


def compare(
    cfg: Config,
    first_seed: int,
    infant_points,
    store,
    make_executor,
    progress=None,
    shipped: bool = True,
) -> dict:
    from tooluse_cli.study.infant_data import group_curve, reference

    hyps, strategies, detectors = _plugins(cfg)
    designs = parse_designs(cfg.study.designs, hyps, strategies)
    events = list(detectors)
    cross_seeds = cross_section_seeds(cfg, first_seed)
    long_seeds = longitudinal_seeds(cfg, first_seed)
    cross_cells = cells(cfg, designs, hyps, events, cross_seeds)
    long_cells = cells(cfg, designs, hyps, events, {a: long_seeds for a in cfg.study.ages})
    results = run_study(
        cfg, cross_cells + long_cells, store, make_executor, detectors, progress, shipped
    )

    ages = list(cfg.study.ages)
    cross = {
        d: analysis.group_means(v, ages) for d, v in analysis.curves(cross_cells, results).items()
    }
    long_curves = analysis.curves(long_cells, results)
    sudden_by, sudden = analysis.suddenness_by_design(cfg, long_curves, first_seed)
    infant_far = group_curve(infant_points, "far") if infant_points else None
    r = {d: analysis.pearson_against(g, infant_far) for d, g in cross.items()}
    firsts = {  # what each planning design's tests began with at its lowest close
        d: analysis.first_skills(
            cross_cells, results, d, analysis.lowest_close(g, ages)[0], "close"
        )
        for d, g in cross.items()
        if d.endswith("-planning")
    }
    verdicts = analysis.claims(cfg, cross, sudden, firsts)
    return {
        "first_seed": first_seed,
        "ages": ages,
        "designs": [d.name for d in designs],
        "infants_per_age": cfg.study.infants,
        "cross_section_seeds": cfg.study.cross_section_seeds,
        "cross_section": _jsonable(cross),
        "longitudinal": {
            d: {str(s): {str(a): v for a, v in c.items()} for s, c in by.items()}
            for d, by in long_curves.items()
        },
        "suddenness": sudden,
        "suddenness_by_infant": {
            d: {str(s): analysis.json_number(x) for s, x in v.items()} for d, v in sudden_by.items()
        },
        "pearson_r": r,
        "pearson_r_note": None
        if infant_far
        else "no infant numbers: the reference holds statements only; pass --infant-data FILE",
        "claims": {k: v["holds"] for k, v in verdicts.items()},
        "claims_detail": verdicts,
        "infant_reference": reference(),
        "infant_data": [p.__dict__ for p in infant_points] if infant_points else None,
        "provenance": provenance(cfg),
    }


def _jsonable(group: dict) -> dict:
    """Ages as strings, NaN as null."""

    def fix(x):
        if isinstance(x, dict):
            return {str(k): fix(v) for k, v in x.items()}
        return analysis.json_number(x) if isinstance(x, float) else x

    return fix(group)
