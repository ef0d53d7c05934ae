"""The study commands: `longitudinal` (one hypothesis and strategy, the same infants at every
age) and `compare` (every design against the infant data, the claims). They register on
`cli.app`; the work itself is `tooluse_cli.study.pipeline`."""
from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Optional

import typer
from rich.console import Console
from rich.table import Table

from tooluse_cli.cli import (MAX_SEED, ConfigOpt, JsonOpt, ProfileOpt, SetOpt, StoreOpt, WorkersOpt,
                             _executor_factory, _output_dir, _run_config, _write_json, app, console)
from tooluse_cli.errors import UserError


ExecutorOpt = Annotated[str, typer.Option("--executor", help="local (worker processes) or dask.",
                                           rich_help_panel="Execution")]
SchedulerOpt = Annotated[Optional[str], typer.Option("--scheduler", help="Dask scheduler address (with --executor dask).",
                                                     rich_help_panel="Execution")]
FirstSeedOpt = Annotated[int, typer.Option("--first-seed", min=0, max=MAX_SEED - 1000,
                                           help="Shift every infant's seed (infants nobody tuned on).")]
InfantsOpt = Annotated[Optional[int], typer.Option("--infants", min=1, max=1000, help="Infants per age (default: study.infants).")]


def _study_executor(cfg, executor: str, scheduler: Optional[str], workers):
    if executor == "local":
        return _executor_factory(cfg, workers)
    if executor == "dask":
        if not scheduler:
            raise UserError("--executor dask needs --scheduler ADDR (e.g. tcp://127.0.0.1:8786)")
        from tooluse_cli.executors import DaskExecutor
        return lambda: DaskExecutor(cfg, scheduler)
    raise UserError(f"unknown executor {executor!r} (choose local or dask)")


def _study_config(profile, config, set_, infants):
    extra = [f"study.infants={infants}"] if infants is not None else []
    return _run_config(profile, config, [*(set_ or []), *extra])


@app.command()
def longitudinal(
        hypothesis: Annotated[str, typer.Option("--hypothesis", help="h1, h2 or a plugin's.")] = "h2",
        strategy: Annotated[str, typer.Option("--strategy", help="planning, trial-and-error or a plugin's.")] = "planning",
        infants: InfantsOpt = None, first_seed: FirstSeedOpt = 0,
        out: Annotated[Path, typer.Option("--out", help="Directory for summary.json and the figure.")] = Path("longitudinal"),
        json_out: JsonOpt = False, store: StoreOpt = Path("tooluse-runs"), workers: WorkersOpt = None,
        executor: ExecutorOpt = "local", scheduler: SchedulerOpt = None,
        profile: ProfileOpt = None, config: ConfigOpt = None, set_: SetOpt = None) -> None:
    """The same infants at every age under one hypothesis and strategy: individual far curves
    (paper Fig. 11) and how sudden each is. Resumes from the store."""

    from tooluse_cli.progress import study_progress
    from tooluse_cli.store import RunStore
    from tooluse_cli.study.figures import longitudinal_figure
    from tooluse_cli.study.pipeline import longitudinal as run_longitudinal

    cfg = _study_config(profile, config, set_, infants)
    out_dir = _output_dir(out)
    make = _study_executor(cfg, executor, scheduler, workers)
    with study_progress(Console(stderr=True), f"{hypothesis}-{strategy}") as progress:
        summary = run_longitudinal(cfg, hypothesis, strategy, first_seed, RunStore(store), make, progress)
    _write_json(out_dir / "summary.json", summary)
    longitudinal_figure(summary, out_dir)
    if json_out:
        print(json.dumps(summary, indent=2))
        return
    ages = summary["ages"]
    table = Table(title=f"Longitudinal {summary['design']}: far success per infant ({out_dir})")
    for col in ("infant", *map(str, ages), "suddenness"):
        table.add_column(col)
    for seed, curve in summary["curves"].items():
        table.add_row(seed, *(f"{curve[str(a)]['far']:.1f}" for a in ages),
                      _num(summary["suddenness"][seed]))
    console.print(table)
    s = summary["suddenness_summary"]
    console.print(f"suddenness: mean {_num(s['mean'])}, 95% CI [{_num(s['ci_low'])}, {_num(s['ci_high'])}], "
                  f"{s['infants_rising']} of {s['infants']} infants rising")


def _num(x) -> str:
    return "-" if x is None else f"{x:.2f}"


@app.command()
def compare(
        infant_data: Annotated[Optional[Path], typer.Option("--infant-data", help="Digitised infant data (CSV, docs/model.md).")] = None,
        infants: InfantsOpt = None, first_seed: FirstSeedOpt = 0,
        out: Annotated[Path, typer.Option("--out", help="Directory for summary.json, report.md and figures.")] = Path("compare"),
        json_out: JsonOpt = False, store: StoreOpt = Path("tooluse-runs"), workers: WorkersOpt = None,
        executor: ExecutorOpt = "local", scheduler: SchedulerOpt = None,
        check: Annotated[bool, typer.Option("--check", help="Exit 1 unless every claim holds (for CI); the thresholds are the claims.* settings.")] = False,
        profile: ProfileOpt = None, config: ConfigOpt = None, set_: SetOpt = None) -> None:
    """Both hypotheses against the infant data: cross-section and longitudinal designs, figures
    (paper Figs. 7/10, 8a, 8b, 9, 11a-c, 12), report.md, and the verdict on each claim. Resumes
    from the store."""

    from tooluse_cli.progress import study_progress
    from tooluse_cli.store import RunStore
    from tooluse_cli.study.figures import compare_figures, report_markdown
    from tooluse_cli.study.infant_data import load_csv
    from tooluse_cli.study.pipeline import compare as run_compare

    cfg = _study_config(profile, config, set_, infants)
    points = load_csv(infant_data) if infant_data is not None else None
    out_dir = _output_dir(out)
    make = _study_executor(cfg, executor, scheduler, workers)
    with study_progress(Console(stderr=True), "compare") as progress:
        summary = run_compare(cfg, first_seed, points, RunStore(store), make, progress)
    _write_json(out_dir / "summary.json", summary)
    compare_figures(summary, out_dir)
    (out_dir / "report.md").write_text(report_markdown(summary))
    failed = [name for name, holds in summary["claims"].items() if not holds]
    if json_out:
        print(json.dumps(summary, indent=2))
    else:
        _compare_tables(summary, out_dir)
    if check and failed:
        print(f"check: {len(failed)} of {len(summary['claims'])} claims do not hold: {', '.join(failed)}",
              file=sys.stderr)
        raise typer.Exit(1)


def _compare_tables(summary: dict, out_dir: Path) -> None:
    table = Table(title=f"Cross-section, far success (mean) by age ({out_dir})")
    ages = summary["ages"]
    for col in ("design", *map(str, ages), "suddenness [CI]", "r"):
        table.add_column(col)
    for d, g in summary["cross_section"].items():
        s = summary["suddenness"][d]
        table.add_row(d, *(_num(g[str(a)]["far"]["mean"]) for a in ages),
                      f"{_num(s['mean'])} [{_num(s['ci_low'])}, {_num(s['ci_high'])}]",
                      _num(summary["pearson_r"][d]))
    console.print(table)
    for name, c in summary["claims_detail"].items():
        mark = "[green]holds" if c["holds"] else "[red]does not hold"
        console.print(f"{mark}[/]: {name}: {c['because']}")
    console.print(f"report: {out_dir / 'report.md'}")
