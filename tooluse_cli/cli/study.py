"""The study commands: `longitudinal` (one hypothesis and strategy, the same infants at every
age) and `compare` (every design against the infant data, the claims); the work itself is
`tooluse_cli.study.pipeline`."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Optional

import typer
from rich.console import Console

from tooluse_cli.cli.common import (
    check_study_config,
    console,
    output_dir,
    study_config,
    study_executor,
    write_json,
)
from tooluse_cli.cli.options import (
    ConfigOpt,
    ExecutorOpt,
    FirstSeedOpt,
    InfantsOpt,
    JsonOpt,
    ProfileOpt,
    RelearnOpt,
    SchedulerOpt,
    SetOpt,
    StoreOpt,
    WorkersOpt,
)


def longitudinal(
    hypothesis: Annotated[str, typer.Option("--hypothesis", help="h1, h2 or a plugin's.")] = "h2",
    strategy: Annotated[
        str, typer.Option("--strategy", help="planning, trial-and-error or a plugin's.")
    ] = "planning",
    infants: InfantsOpt = None,
    first_seed: FirstSeedOpt = 0,
    out: Annotated[
        Path, typer.Option("--out", help="Directory for summary.json and the figure.")
    ] = Path("longitudinal"),
    json_out: JsonOpt = False,
    store: StoreOpt = Path("tooluse-runs"),
    workers: WorkersOpt = None,
    executor: ExecutorOpt = "local",
    scheduler: SchedulerOpt = None,
    relearn: RelearnOpt = False,
    profile: ProfileOpt = None,
    config: ConfigOpt = None,
    set_: SetOpt = None,
) -> None:
    """The same infants at every age under one hypothesis and strategy: individual far curves
    (paper Fig. 11) and how sudden each is. Resumes from the store."""

    from tooluse_cli.progress import study_progress
    from tooluse_cli.report import longitudinal_table
    from tooluse_cli.store import RunStore
    from tooluse_cli.study.figures import longitudinal_figure
    from tooluse_cli.study.pipeline import longitudinal as run_longitudinal

    cfg = study_config(profile, config, set_, infants)
    out_dir = output_dir(out)
    make = study_executor(cfg, executor, scheduler, workers)
    with study_progress(Console(stderr=True), f"{hypothesis}-{strategy}") as progress:
        summary = run_longitudinal(
            cfg, hypothesis, strategy, first_seed, RunStore(store), make, progress, not relearn
        )
    write_json(out_dir / "summary.json", summary)
    longitudinal_figure(summary, out_dir)
    if json_out:
        print(json.dumps(summary, indent=2))
        return
    for shown in longitudinal_table(summary, out_dir):
        console.print(shown)


def compare(
    infant_data: Annotated[
        Optional[Path],
        typer.Option("--infant-data", help="Digitised infant data (CSV, docs/model.md)."),
    ] = None,
    infants: InfantsOpt = None,
    first_seed: FirstSeedOpt = 0,
    out: Annotated[
        Path, typer.Option("--out", help="Directory for summary.json, report.md and figures.")
    ] = Path("compare"),
    json_out: JsonOpt = False,
    store: StoreOpt = Path("tooluse-runs"),
    workers: WorkersOpt = None,
    executor: ExecutorOpt = "local",
    scheduler: SchedulerOpt = None,
    check: Annotated[
        bool,
        typer.Option(
            "--check",
            help="Exit 1 unless every claim holds (for CI); the thresholds are the claims.* "
            "settings.",
        ),
    ] = False,
    relearn: RelearnOpt = False,
    profile: ProfileOpt = None,
    config: ConfigOpt = None,
    set_: SetOpt = None,
) -> None:
    """Both hypotheses against the infant data: cross-section and longitudinal designs, figures
    (paper Figs. 7/10, 8a, 8b, 9, 11a-c, 12), report.md, and the verdict on each claim. Resumes
    from the store."""

    from tooluse_cli.progress import study_progress
    from tooluse_cli.report import compare_tables
    from tooluse_cli.store import RunStore
    from tooluse_cli.study.figures import compare_figures, report_markdown
    from tooluse_cli.study.infant_data import load_csv
    from tooluse_cli.study.pipeline import compare as run_compare

    cfg = study_config(profile, config, set_, infants)
    points = load_csv(infant_data) if infant_data is not None else None
    out_dir = output_dir(out)
    make = study_executor(cfg, executor, scheduler, workers)
    with study_progress(Console(stderr=True), "compare") as progress:
        summary = run_compare(cfg, first_seed, points, RunStore(store), make, progress, not relearn)
    write_json(out_dir / "summary.json", summary)
    compare_figures(summary, out_dir)
    (out_dir / "report.md").write_text(report_markdown(summary))
    failed = [name for name, holds in summary["claims"].items() if not holds]
    if json_out:
        print(json.dumps(summary, indent=2))
    else:
        for shown in compare_tables(summary, out_dir):
            console.print(shown, soft_wrap=True)
    if check and failed:
        print(
            f"check: {len(failed)} of {len(summary['claims'])} claims do not hold or cannot be "
            "judged: "
            f"{', '.join(failed)}",
            file=sys.stderr,
        )
        raise typer.Exit(1)


def sweep(
    measure: Annotated[
        str,
        typer.Argument(
            help="routes (the two-step structure per infant), lab (the lab's targets) or study "
            "(the claims of compare)."
        ),
    ],
    vary: Annotated[
        Optional[list[str]],
        typer.Option(
            "--vary",
            help="KEY=V1,V2,... : the values of one setting (repeatable; every combination is a "
            "point).",
        ),
    ] = None,
    first_seed: Annotated[
        Optional[str],
        typer.Option(
            "--first-seed",
            help="Comma-separated first seeds: each a group of infants (default: 0).",
        ),
    ] = None,
    infants: InfantsOpt = None,
    runs: Annotated[
        int, typer.Option("--runs", min=1, max=1000, help="routes: noisy runs per skill and pair.")
    ] = 20,
    out: Annotated[
        Path,
        typer.Option(
            "--out", help="Directory for sweep.json, sweep.md, the figures and the finished points."
        ),
    ] = Path("sweep"),
    json_out: JsonOpt = False,
    store: StoreOpt = Path("tooluse-runs"),
    workers: WorkersOpt = None,
    executor: ExecutorOpt = "local",
    scheduler: SchedulerOpt = None,
    profile: ProfileOpt = None,
    config: ConfigOpt = None,
    set_: SetOpt = None,
) -> None:
    """How far the conclusions hold: one measure at every combination of the varied settings
    (and seed groups), each judged by the claims' thresholds; which claims flip across the grid.
    Points share what the run store holds; an interrupted sweep resumes."""
    from tooluse_cli.progress import study_progress
    from tooluse_cli.report import sweep_table
    from tooluse_cli.store import RunStore
    from tooluse_cli.study import sweep as sw

    extra = [f"study.infants={infants}"] if infants is not None else []
    plan = sw.plan(measure, vary or [], first_seed, profile, config, [*(set_ or []), *extra])
    for cfg in plan.configs.values():
        check_study_config(cfg)
    out_dir = output_dir(out)
    make = study_executor(plan.base, executor, scheduler, workers)
    with study_progress(Console(stderr=True), f"sweep {measure}") as progress:
        summary = sw.run_sweep(
            measure,
            plan.configs,
            plan.base.study.infants,
            runs,
            RunStore(store),
            make,
            out_dir,
            progress,
        )
    write_json(out_dir / "sweep.json", summary)
    (out_dir / "sweep.md").write_text(sw.markdown(summary))
    sw.figures(summary, out_dir)
    if json_out:
        print(json.dumps(summary, indent=2))
        return
    for shown in sweep_table(summary, out_dir):
        console.print(shown, soft_wrap=True)
