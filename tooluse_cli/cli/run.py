"""The commands that make an infant and put it to work: `scene` (the set-up's pictures),
`plugins`, `explore` (free play) and `test-lab` (the lab)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Optional

import typer
from rich.console import Console
from rich.table import Table

from tooluse_cli.cli.common import (
    OnePool,
    console,
    detector_names,
    executor_factory,
    load_library,
    output_dir,
    run_config,
    skill_names,
)
from tooluse_cli.cli.options import (
    MAX_SEED,
    ConfigOpt,
    JsonOpt,
    LibraryOpt,
    LibrarySeedOpt,
    MeshcatOpt,
    ProfileOpt,
    RelearnOpt,
    SetOpt,
    StoreOpt,
    WorkersOpt,
)
from tooluse_cli.config import load_config
from tooluse_cli.errors import UserError


def scene(
    out: Annotated[Path, typer.Option("--out", help="Directory for the pictures.")] = Path("scene"),
    profile: ProfileOpt = None,
    config: ConfigOpt = None,
    set_: SetOpt = None,
) -> None:  # noqa: B008
    """Render the four initial conditions (camera and filtered views, paper Fig. 3), an overview
    of the set-up, and scene.json (toy and tool-tip positions, mask pixel counts)."""
    from tooluse_cli.plugins import check_plugin_names
    from tooluse_cli.scene_pictures import render_scene

    # Colliding conditions are rendered (to look at them), but a config that names a plugin
    # no one provides is malformed for every command.
    cfg = load_config(profile, config, set_ or [])
    check_plugin_names(cfg)

    summary = render_scene(cfg, output_dir(out))
    table = Table(title=f"Initial conditions ({out})")
    for col in ("condition", "toy (m)", "tool tip (m)", "toy px", "tip px", "area px"):
        table.add_column(col)
    for name, c in summary["conditions"].items():
        px = c["mask_pixels"]
        table.add_row(
            name,
            _fmt(c["toy_position"]),
            _fmt(c["tool_tip_position"]),
            str(px["toy"]),
            str(px["tip"]),
            str(px["area"]),
        )
    console.print(table)


def _fmt(v) -> str:
    return "(" + ", ".join(f"{x:.3f}" for x in v) + ")"


def plugins() -> None:
    """List the installed plugins, their versions and the hooks each implements."""
    from tooluse_cli.plugins import manager, plugin_infos

    table = Table(title="tooluse plugins")
    for col in ("plugin", "distribution", "version", "hooks"):
        table.add_column(col)
    for info in plugin_infos(manager()):
        hooks = f"[red]skipped: {info.problem}[/]" if info.problem else ", ".join(info.hooks)
        table.add_row(info.name, info.distribution, info.version, hooks)
    console.print(table)


def explore(
    seed: Annotated[
        int, typer.Option("--seed", min=0, max=MAX_SEED, help="The infant's seed.")
    ] = 0,
    detectors: Annotated[
        Optional[str],
        typer.Option(
            "--detectors", help="Comma-separated IM-event detectors (default: all installed)."
        ),
    ] = None,
    out: Annotated[
        Optional[Path], typer.Option("--out", help="Directory for summary.json and figures.")
    ] = None,
    reliability_runs: Annotated[
        int,
        typer.Option(
            "--reliability-runs",
            min=0,
            max=1000,
            help="Also run every skill this many times from every condition with motor noise "
            "and report those success rates (0: only the library's own).",
        ),
    ] = 0,
    json_out: JsonOpt = False,
    store: StoreOpt = Path("tooluse-runs"),
    workers: WorkersOpt = None,
    meshcat: MeshcatOpt = False,
    relearn: RelearnOpt = False,
    profile: ProfileOpt = None,
    config: ConfigOpt = None,
    set_: SetOpt = None,
) -> None:
    """Free play: explore with random DMPs, learn a skill for every novel IM event (PI^BB),
    learn R and P, then affordances and forward models. Reuses a stored library when there."""
    from tooluse_cli.plugins import resolve_detectors
    from tooluse_cli.progress import free_play_progress
    from tooluse_cli.report import (
        affordance_figure,
        exploration_figure,
        explore_summary,
        explore_tables,
    )
    from tooluse_cli.store import RunStore
    from tooluse_cli.study.runner import ensure_library

    cfg = run_config(profile, config, set_)
    chosen = resolve_detectors(cfg, detector_names(detectors))
    out_dir = output_dir(out) if out is not None else None
    run_store = RunStore(store)
    err = Console(stderr=True)
    with OnePool(cfg, workers) as pool:
        with free_play_progress(err, cfg.learning.explore.trials, f"infant {seed}") as progress:
            library, reused = ensure_library(
                cfg,
                seed,
                chosen,
                run_store,
                executor_factory(cfg, workers, True) if meshcat else pool,
                progress,
                shipped=not relearn,
            )
        summary = explore_summary(library)
        if reliability_runs:
            from tooluse_cli.phases.reliability import success_rates

            with pool() as ex:
                rates = success_rates(cfg, library, chosen, ex, reliability_runs)
            summary["reliability"] = {"runs": reliability_runs, "success": rates}
    if reused == "store":
        err.print(f"infant {seed}: skill library reused from the store ({store})")
    if out_dir is not None:
        (out_dir / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        exploration_figure(cfg, library.exploration_tips, out_dir / "fig5_exploration")
        affordance_figure(library, out_dir / "fig6_affordances")
    if json_out:
        print(json.dumps(summary, indent=2))
        return
    for shown in explore_tables(library, summary, list(cfg.conditions), reused, reliability_runs):
        console.print(shown)


def test_lab(
    library: LibraryOpt = None,
    seed: LibrarySeedOpt = None,
    condition: Annotated[str, typer.Option("--condition", help="close, far or both.")] = "both",
    strategy: Annotated[
        str, typer.Option("--strategy", help="planning, trial-and-error or a plugin's.")
    ] = "planning",
    sequences: Annotated[
        int, typer.Option("--sequences", min=0, max=10_000, help="Planning or learning sequences.")
    ] = 50,
    tests: Annotated[
        Optional[int],
        typer.Option("--tests", min=1, max=1000, help="Test sequences per condition."),
    ] = None,
    skills: Annotated[
        Optional[str],
        typer.Option("--skills", help="Restrict the infant to these skills, e.g. P,R,T."),
    ] = None,
    out: Annotated[
        Optional[Path], typer.Option("--out", help="Directory for summary.json.")
    ] = None,
    json_out: JsonOpt = False,
    store: StoreOpt = Path("tooluse-runs"),
    workers: WorkersOpt = None,
    meshcat: MeshcatOpt = False,
    profile: ProfileOpt = None,
    config: ConfigOpt = None,
    set_: SetOpt = None,
) -> None:
    """The lab: bring the toy into the area with at most five skills, chosen by a softmax over
    the afforded ones; the strategy learns Q first (planning in imagination, or trial and error)."""
    from tooluse_cli.phases.lab import lab_condition, run_infant_lab
    from tooluse_cli.plugins import lab_strategies, pick
    from tooluse_cli.provenance import provenance
    from tooluse_cli.report import lab_summary, lab_tables

    cfg = run_config(profile, config, set_)
    strategies = lab_strategies(cfg)
    pick(strategies, strategy, "lab strategy")
    labels = {"close": ["close"], "far": ["far"], "both": ["close", "far"]}.get(condition)
    if labels is None:
        raise UserError(f"unknown condition {condition!r} (choose close, far or both)")
    out_dir = output_dir(out) if out is not None else None
    if skills is not None:  # checked before a library is learned for them
        from tooluse_cli.mind.tasks import EXTRINSIC
        from tooluse_cli.plugins import event_detectors

        skill_names(skills, [*EXTRINSIC, *event_detectors(cfg)], "installed:")
    err = Console(stderr=True)
    results = {}
    with OnePool(cfg, workers) as pool:
        lib = load_library(cfg, library, seed, store, pool, err)
        chosen = skill_names(skills, lib.skills)
        n_tests = tests or cfg.lab.tests
        conditions = {label: lab_condition(cfg, label) for label in labels}
        with (executor_factory(cfg, workers, True) if meshcat else pool)() as ex:
            for label, c in conditions.items():
                with err.status(f"{strategy}: {c} ({sequences} sequences, {n_tests} tests)"):
                    results[label] = run_infant_lab(
                        cfg, lib, chosen, strategies[strategy], c, sequences, n_tests, ex
                    )
    summary = lab_summary(
        lib, strategy, sequences, n_tests, chosen, results, conditions, provenance(cfg)
    )
    if out_dir is not None:
        (out_dir / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    if json_out:
        print(json.dumps(summary, indent=2))
        return
    for shown in lab_tables(summary):
        console.print(shown)
