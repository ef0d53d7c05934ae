"""The `tooluse` command line. Each command is thin: parse -> load config -> run -> render."""
from __future__ import annotations

import contextlib
import json
import sys
from pathlib import Path
from typing import Annotated, Optional

import typer
from rich.console import Console
from rich.table import Table

from tooluse_cli.config import load_config
from tooluse_cli.errors import UserError

app = typer.Typer(no_args_is_help=True, add_completion=False, pretty_exceptions_enable=False,
                  rich_markup_mode="markdown",   # docstrings: one paragraph per blank line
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
        hooks = f"[red]skipped: {info.problem}[/]" if info.problem else ", ".join(info.hooks)
        table.add_row(info.name, info.distribution, info.version, hooks)
    console.print(table)


# Seeds go into SQLite (64-bit) and numpy's seed sequences; 2**32 - 1 keeps first_seed + infants
# far inside both.
MAX_SEED = 2**32 - 1
StoreOpt = Annotated[Path, typer.Option("--store", help="Run store directory.",
                                         rich_help_panel="Execution")]
WorkersOpt = Annotated[Optional[int], typer.Option("--workers", min=1, max=256,
                                                   help="Worker processes (default: all cores).",
                                                   rich_help_panel="Execution")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print the summary as JSON on stdout.")]


MeshcatOpt = Annotated[bool, typer.Option(
    "--meshcat", help="Watch every trial live in the browser (Drake's Meshcat on localhost; the "
                      "trials then run one by one in this process, same numbers).",
    rich_help_panel="Execution")]


def _executor_factory(cfg, workers, meshcat: bool = False):
    if meshcat:
        def watching():
            from tooluse_cli.replay import Watching
            live = Watching(cfg)
            Console(stderr=True).print(f"watching live at {live.url}", soft_wrap=True)
            return live
        return watching
    from tooluse_cli.executors import LocalExecutor
    return lambda: LocalExecutor(cfg, workers)


class _OnePool:
    """A command's worker pool, started when first asked for and shared after: free play, then
    the lab or the reliability runs, on the same workers (one start-up instead of two: each
    worker imports Drake, builds its World and renders once)."""

    def __init__(self, cfg, workers):
        self._make, self._pool = _executor_factory(cfg, workers), None

    def __call__(self):
        if self._pool is None:
            self._pool = self._make()
        return contextlib.nullcontext(self._pool)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return self._pool.__exit__(*exc) if self._pool is not None else False


@app.command()
def explore(seed: Annotated[int, typer.Option("--seed", min=0, max=MAX_SEED, help="The infant's seed.")] = 0,
            detectors: Annotated[Optional[str], typer.Option(
                "--detectors", help="Comma-separated IM-event detectors (default: all installed).")] = None,
            out: Annotated[Optional[Path], typer.Option("--out", help="Directory for summary.json and figures.")] = None,
            reliability_runs: Annotated[int, typer.Option(
                "--reliability-runs", min=0, max=1000,
                help="Also run every skill this many times from every condition with motor noise "
                     "and report those success rates (0: only the library's own).")] = 0,
            json_out: JsonOpt = False, store: StoreOpt = Path("tooluse-runs"), workers: WorkersOpt = None,
            meshcat: MeshcatOpt = False,
            profile: ProfileOpt = None, config: ConfigOpt = None, set_: SetOpt = None) -> None:
    """Free play: explore with random DMPs, learn a skill for every novel IM event (PI^BB),
    learn R and P, then affordances and forward models. Reuses a stored library when there."""
    from tooluse_cli.phases.intrinsic import get_or_learn_library, resolve_detectors
    from tooluse_cli.progress import free_play_progress
    from tooluse_cli.report import affordance_figure, explore_summary, exploration_figure
    from tooluse_cli.store import RunStore

    cfg = _run_config(profile, config, set_)
    names = _detector_names(detectors)
    chosen = resolve_detectors(cfg, names)
    out_dir = _output_dir(out) if out is not None else None
    run_store = RunStore(store)
    err = Console(stderr=True)
    with _OnePool(cfg, workers) as pool:
        with free_play_progress(err, cfg.learning.explore_trials, f"infant {seed}") as progress:
            library, reused = get_or_learn_library(
                cfg, seed, chosen, run_store, _executor_factory(cfg, workers, True) if meshcat else pool,
                progress)
        summary = explore_summary(library)
        if reliability_runs:
            from tooluse_cli.phases.reliability import success_rates

            with pool() as ex:
                rates = success_rates(cfg, library, chosen, ex, reliability_runs)
            summary["reliability"] = {"runs": reliability_runs, "success": rates}
    if reused:
        err.print(f"infant {seed}: skill library reused from the store ({store})")
    if out_dir is not None:
        (out_dir / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
        exploration_figure(cfg, library.exploration_tips, out_dir / "fig5_exploration")
        affordance_figure(library, out_dir / "fig6_affordances")
    if json_out:
        print(json.dumps(summary, indent=2))
        return
    void = f", {library.diverged_trials} void (physics diverged)" if library.diverged_trials else ""
    table = Table(title=f"Infant {seed}: skills ({library.trials} trials{void}, {library.wall_s:.0f} s"
                        f"{', from the store' if reused else ''})")
    conds = list(cfg.conditions)
    for col in ("skill", "discovered at", "competence (focuses)", *conds):
        table.add_column(col)
    measured = summary.get("reliability", {}).get("success", {})
    for name, s in library.skills.items():
        fresh = measured.get(name)
        cells = [f"{s.success[c]:.2f}{f' ({fresh[c]:.2f})' if fresh else ''}{' *' if s.afforded[c] else ''}"
                 for c in conds]
        skill = summary["skills"][name]
        competence = "-" if s.competence is None else f"{s.competence:.2f} ({skill['focuses']})"
        table.add_row(name, "-" if s.discovered_at_trial is None else str(s.discovered_at_trial),
                      competence, *cells)
    console.print(table)
    console.print("competence: the kept skill's best rate on its check after a focus; "
                  "success under motor noise per condition"
                  f"{f' (in parentheses: on {reliability_runs} fresh runs)' if reliability_runs else ''}"
                  "; * = afforded there")
    if library.missing:
        console.print(f"[yellow]not found within the budget: {', '.join(library.missing)}")


def _run_config(profile, config, set_):
    """The config of a command that runs trials: also checked for conditions whose robot starts
    inside the toy or the table (`scene` renders them anyway, to look at)."""
    from tooluse_cli.sim.world import check_conditions

    cfg = load_config(profile, config, set_ or [])
    check_conditions(cfg)
    return cfg


def _write_json(path: Path, data) -> None:
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(data, indent=2) + "\n")
    tmp.replace(path)


def _comma_names(option: str, flag: str, hint: str) -> list[str]:
    """A comma-separated list of names given to `flag`, each named once and none empty."""
    names = [n.strip() for n in option.split(",")]
    if not all(names) or len(set(names)) != len(names):
        raise UserError(f"{flag} {option!r}: give comma-separated names, each once ({hint})")
    return names


def _detector_names(option: Optional[str]) -> Optional[list[str]]:
    """--detectors: None (all installed), "none" (an infant with R and P only) or a list."""
    if option is None:
        return None
    if option.strip().lower() == "none":
        return []
    return _comma_names(option, "--detectors", "IM-event detectors, or none")


def _skill_names(option: Optional[str], known, whose: str = "this infant has") -> list[str]:
    """--skills: the skills to use in the lab, among `known` (default: all of them)."""
    if option is None:
        return sorted(known)
    allowed = f"{whose} {', '.join(sorted(known))}"
    names = _comma_names(option, "--skills", allowed)
    unknown = [n for n in names if n not in known]
    if unknown:
        raise UserError(f"--skills {option!r}: unknown skill {unknown[0]!r} ({allowed})")
    return names


def _load_library(cfg, library: Optional[str], seed: Optional[int], store: Path, make_executor, err):
    """--library DIR|KEY, or --seed S (from the store, learned first when absent)."""
    from tooluse_cli.mind.library import SkillLibrary
    from tooluse_cli.phases.intrinsic import get_or_learn_library, resolve_detectors
    from tooluse_cli.progress import free_play_progress
    from tooluse_cli.store import RunStore

    if (library is None) == (seed is None):
        raise UserError("give exactly one of --library RUN or --seed S")
    if library is not None:
        if Path(library).exists():
            return SkillLibrary.load(Path(library))
        found = RunStore(store).get_library(library)     # a key: checked as the store reads it
        if found is None:
            raise UserError(f"no skill library at {library}, nor under that key in the run store {store}")
        return found
    with free_play_progress(err, cfg.learning.explore_trials, f"infant {seed} (free play)") as progress:
        lib, _ = get_or_learn_library(cfg, seed, resolve_detectors(cfg, None), RunStore(store),
                                      make_executor, progress)
    return lib


@app.command("test-lab")
def test_lab(
        library: Annotated[Optional[str], typer.Option("--library", help="A skill library: its directory or store key.")] = None,
        seed: Annotated[Optional[int], typer.Option("--seed", min=0, max=MAX_SEED, help="The infant's seed (library from the store).")] = None,
        condition: Annotated[str, typer.Option("--condition", help="close, far or both.")] = "both",
        strategy: Annotated[str, typer.Option("--strategy", help="planning, trial-and-error or a plugin's.")] = "planning",
        sequences: Annotated[int, typer.Option("--sequences", min=0, max=10_000, help="Planning or learning sequences.")] = 50,
        tests: Annotated[Optional[int], typer.Option("--tests", min=1, max=1000, help="Test sequences per condition.")] = None,
        skills: Annotated[Optional[str], typer.Option("--skills", help="Restrict the infant to these skills, e.g. P,R,T.")] = None,
        out: Annotated[Optional[Path], typer.Option("--out", help="Directory for summary.json.")] = None,
        json_out: JsonOpt = False, store: StoreOpt = Path("tooluse-runs"), workers: WorkersOpt = None,
        meshcat: MeshcatOpt = False,
        profile: ProfileOpt = None, config: ConfigOpt = None, set_: SetOpt = None) -> None:
    """The lab: bring the toy into the area with at most five skills, chosen by a softmax over
    the afforded ones; the strategy learns Q first (planning in imagination, or trial and error)."""
    from tooluse_cli.phases.lab import lab_condition, run_infant_lab
    from tooluse_cli.plugins import lab_strategies, pick
    from tooluse_cli.provenance import provenance

    cfg = _run_config(profile, config, set_)
    strategies = lab_strategies(cfg)
    pick(strategies, strategy, "lab strategy")
    labels = {"close": ["close"], "far": ["far"], "both": ["close", "far"]}.get(condition)
    if labels is None:
        raise UserError(f"unknown condition {condition!r} (choose close, far or both)")
    out_dir = _output_dir(out) if out is not None else None
    if skills is not None:     # checked before a library is learned for them
        from tooluse_cli.mind.tasks import EXTRINSIC
        from tooluse_cli.plugins import event_detectors
        _skill_names(skills, [*EXTRINSIC, *event_detectors(cfg)], "installed:")
    err = Console(stderr=True)
    results = {}
    with _OnePool(cfg, workers) as pool:
        lib = _load_library(cfg, library, seed, store, pool, err)
        chosen = _skill_names(skills, lib.skills)
        n_tests = tests or cfg.lab.tests
        conditions = {label: lab_condition(cfg, label) for label in labels}
        with (_executor_factory(cfg, workers, True) if meshcat else pool)() as ex:
            for label, c in conditions.items():
                with err.status(f"{strategy}: {c} ({sequences} sequences, {n_tests} tests)"):
                    results[label] = run_infant_lab(cfg, lib, chosen, strategies[strategy], c,
                                                    sequences, n_tests, ex)
    summary = {"seed": lib.seed, "strategy": strategy, "sequences": sequences, "tests": n_tests,
               "skills": chosen,
               "success": {label: r["success"] for label, r in results.items()},
               "mean_actions_to_success": {label: r["mean_actions_to_success"] for label, r in results.items()},
               "traces": {label: r["traces"] for label, r in results.items()},
               "conditions": conditions, "provenance": provenance(cfg)}
    if out_dir is not None:
        (out_dir / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    if json_out:
        print(json.dumps(summary, indent=2))
        return
    table = Table(title=f"Lab: infant {lib.seed}, {strategy}, {sequences} sequences, skills {','.join(chosen)}")
    for col in ("condition", "success", "mean actions to success"):
        table.add_column(col)
    for label, r in results.items():
        m = r["mean_actions_to_success"]
        table.add_row(f"{label} ({conditions[label]})", f"{r['success']:.2f}", "-" if m is None else f"{m:.1f}")
    console.print(table)
    for label, r in results.items():
        trace = Table(title=f"Example test sequence, {label}")
        for col in ("step", "afforded", "selection probabilities", "chosen", "reward"):
            trace.add_column(col)
        for k, step in enumerate(r["traces"][0], 1):
            probs = " ".join(f"{a}:{p:.2f}" for a, p in step["probabilities"].items())
            trace.add_row(str(k), ",".join(step["afforded"]), probs, step["chosen"], f"{step['reward']:g}")
        console.print(trace)


# The study commands (longitudinal, compare), then those that look at results (replay,
# verify, store): in this order in --help.
from tooluse_cli import cli_study  # noqa: E402,F401  (registers them on `app`)
from tooluse_cli import cli_inspect  # noqa: E402,F401



def _usage_line(exc: typer.TyperException) -> str:
    """A command-line usage error as one line: what is wrong, and where the allowed forms are."""
    message = " ".join(exc.format_message().split())
    ctx = getattr(exc, "ctx", None)
    where = f" (see '{ctx.command_path} --help')" if ctx is not None else ""
    return f"error: {message}{where}"


def _interrupted() -> None:
    print("error: interrupted; what was finished is in the store, rerun the same command to "
          "resume", file=sys.stderr)
    sys.exit(130)


def _empty_option(argv: list[str]) -> Optional[str]:
    """The first option given an empty value (`--store ""` would become the current folder)."""
    for i, arg in enumerate(argv):
        if arg.startswith("--") and arg.endswith("=") and len(arg) > 3:
            return arg[:-1]
        if arg == "" and i > 0 and argv[i - 1].startswith("--") and "=" not in argv[i - 1]:
            return argv[i - 1]
    return None


def main() -> None:
    """Bad input -> one line on stderr and exit 2; Ctrl-C -> exit 130 (Typer turns it into an
    Exit(130) that non-standalone mode returns rather than raises)."""
    empty = _empty_option(sys.argv[1:])
    if empty is not None:
        print(f"error: {empty} was given an empty value", file=sys.stderr)
        sys.exit(2)
    try:
        from tooluse_cli import kernels
        kernels.check()
        rv = app(standalone_mode=False)
    except UserError as exc:
        from tooluse_cli.plugins import debug
        if debug():     # TOOLUSE_DEBUG=1: the traceback, for whoever writes the plugin
            raise
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
    except typer.Exit as exc:
        if exc.exit_code == 130:
            _interrupted()
        sys.exit(exc.exit_code)
    except (typer.Abort, KeyboardInterrupt):
        _interrupted()
    except typer.TyperException as exc:   # Typer's (vendored click's) usage errors
        if type(exc).__name__ == "NoArgsIsHelpError":    # a bare group: its help is shown
            sys.exit(0)
        print(_usage_line(exc), file=sys.stderr)
        sys.exit(getattr(exc, "exit_code", 2))
    if rv == 130:
        _interrupted()
    if isinstance(rv, int) and rv:
        sys.exit(rv)
