"""The `tooluse` command line. Each command is thin: parse -> load config -> run -> render."""
from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Optional

import typer
from rich.console import Console
from rich.table import Table

from tooluse_cli.config import load_config
from tooluse_cli.errors import UserError

app = typer.Typer(no_args_is_help=True, add_completion=False, pretty_exceptions_enable=False,
                  help="Intrinsic motivations and planning in tool-use development, simulated.")
console = Console()

ProfileOpt = Annotated[Optional[str], typer.Option("--profile", help="Named profile (quick, paper).",
                                                   rich_help_panel="Configuration")]
ConfigOpt = Annotated[Optional[Path], typer.Option("--config", help="TOML config file.",
                                                   rich_help_panel="Configuration")]
SetOpt = Annotated[Optional[list[str]], typer.Option(
    "--set", help="Override one setting, e.g. --set physics.time_step=0.002 (repeatable).",
    rich_help_panel="Configuration")]


def _output_dir(path: Path) -> Path:
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe = path / ".tooluse-write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise UserError(f"output directory {path} is not writable: {exc.strerror or exc}") from None
    return path


@app.command()
def scene(out: Annotated[Path, typer.Option("--out", help="Directory for the pictures.")] = Path("scene"),
          profile: ProfileOpt = None, config: ConfigOpt = None, set_: SetOpt = None) -> None:  # noqa: B008
    """Render the four initial conditions (camera and filtered views, paper Fig. 3), an overview
    of the set-up, and scene.json (toy and tool-tip positions, mask pixel counts)."""
    cfg = load_config(profile, config, set_ or [])
    from tooluse_cli.scene_pictures import render_scene

    summary = render_scene(cfg, _output_dir(out))
    table = Table(title=f"Initial conditions ({out})")
    for col in ("condition", "toy (m)", "tool tip (m)", "toy px", "tip px", "area px"):
        table.add_column(col)
    for name, c in summary["conditions"].items():
        px = c["mask_pixels"]
        table.add_row(name, _fmt(c["toy_position"]), _fmt(c["tool_tip_position"]),
                      str(px["toy"]), str(px["tip"]), str(px["area"]))
    console.print(table)


def _fmt(v) -> str:
    return "(" + ", ".join(f"{x:.3f}" for x in v) + ")"


@app.command()
def plugins() -> None:
    """List the installed plugins, their versions and the hooks each implements."""
    from tooluse_cli.plugins import manager, plugin_infos

    table = Table(title="tooluse plugins")
    for col in ("plugin", "distribution", "version", "hooks"):
        table.add_column(col)
    for info in plugin_infos(manager()):
        table.add_row(info.name, info.distribution, info.version, ", ".join(info.hooks))
    console.print(table)


def _not_yet(command: str, issue: int) -> None:
    raise UserError(f"`tooluse {command}` is not yet available (tracked in issue {issue})")


StoreOpt = Annotated[Path, typer.Option("--store", help="Run store directory.",
                                         rich_help_panel="Execution")]
WorkersOpt = Annotated[Optional[int], typer.Option("--workers", min=1,
                                                   help="Worker processes (default: all cores).",
                                                   rich_help_panel="Execution")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print the summary as JSON on stdout.")]


def _executor_factory(cfg, workers):
    from tooluse_cli.executors import LocalExecutor
    return lambda: LocalExecutor(cfg, workers)


@app.command()
def explore(seed: Annotated[int, typer.Option("--seed", min=0, help="The infant's seed.")] = 0,
            detectors: Annotated[Optional[str], typer.Option(
                "--detectors", help="Comma-separated IM-event detectors (default: all installed).")] = None,
            out: Annotated[Optional[Path], typer.Option("--out", help="Directory for summary.json and figures.")] = None,
            json_out: JsonOpt = False, store: StoreOpt = Path("tooluse-runs"), workers: WorkersOpt = None,
            profile: ProfileOpt = None, config: ConfigOpt = None, set_: SetOpt = None) -> None:
    """Free play: explore with random DMPs, learn a skill for every novel IM event (PI^BB),
    learn R and P, then affordances and forward models. Reuses a stored library when there."""
    import json

    from tooluse_cli.phases.intrinsic import get_or_learn_library, resolve_detectors
    from tooluse_cli.progress import free_play_progress
    from tooluse_cli.report import affordance_figure, explore_summary, exploration_figure
    from tooluse_cli.store import RunStore

    cfg = load_config(profile, config, set_ or [])
    names = [n.strip() for n in detectors.split(",") if n.strip()] if detectors is not None else None
    chosen = resolve_detectors(cfg, names)
    out_dir = _output_dir(out) if out is not None else None
    run_store = RunStore(store)
    err = Console(stderr=True)
    with free_play_progress(err, cfg.learning.explore_trials, f"infant {seed}") as progress:
        library, reused = get_or_learn_library(cfg, seed, chosen, run_store,
                                               _executor_factory(cfg, workers), progress)
    summary = explore_summary(library)
    summary["reused_from_store"] = reused
    if out_dir is not None:
        (out_dir / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        exploration_figure(cfg, library.exploration_tips, out_dir / "fig5_exploration")
        affordance_figure(library, out_dir / "fig6_affordances")
    if json_out:
        print(json.dumps(summary, indent=2))
        return
    table = Table(title=f"Infant {seed}: skills ({library.trials} trials, {library.wall_s:.0f} s"
                        f"{', from the store' if reused else ''})")
    conds = list(cfg.conditions)
    for col in ("skill", "discovered at", *conds):
        table.add_column(col)
    for name, s in library.skills.items():
        cells = [f"{s.success[c]:.2f}{' *' if s.afforded[c] else ''}" for c in conds]
        table.add_row(name, "-" if s.discovered_at_trial is None else str(s.discovered_at_trial), *cells)
    console.print(table)
    console.print("success under motor noise per condition; * = afforded there")
    if library.missing:
        console.print(f"[yellow]not found within the budget: {', '.join(library.missing)}")


@app.command("test-lab", context_settings={"allow_extra_args": True, "ignore_unknown_options": True})
def test_lab() -> None:
    """The lab: retrieve the toy by planning or trial and error (not yet available)."""
    _not_yet("test-lab", 4)


@app.command(context_settings={"allow_extra_args": True, "ignore_unknown_options": True})
def longitudinal() -> None:
    """One group of infants followed across ages (not yet available)."""
    _not_yet("longitudinal", 5)


@app.command(context_settings={"allow_extra_args": True, "ignore_unknown_options": True})
def compare() -> None:
    """Both hypotheses against the infant data (not yet available)."""
    _not_yet("compare", 5)


def main() -> None:
    try:
        app(standalone_mode=False)
    except UserError as exc:
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
    except typer.Exit as exc:
        sys.exit(exc.exit_code)
    except (typer.Abort, KeyboardInterrupt):
        print("error: interrupted", file=sys.stderr)
        sys.exit(130)
    except Exception as exc:  # click usage errors come through here in non-standalone mode
        import click

        if isinstance(exc, click.exceptions.ClickException):
            exc.show()
            sys.exit(exc.exit_code)
        raise
