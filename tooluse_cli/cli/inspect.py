"""The commands that look at and check results rather than make them: `replay` (watch a skill
or a lab sequence), `verify` (a result against a reference) and `store` (check or forget
entries of the run store)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Optional

import typer
from rich.console import Console
from rich.table import Table

from tooluse_cli.cli.common import (
    console,
    executor_factory,
    load_library,
    output_dir,
    run_config,
    skill_names,
    write_json,
)
from tooluse_cli.cli.options import (
    MAX_SEED,
    ConfigOpt,
    LibraryOpt,
    LibrarySeedOpt,
    ProfileOpt,
    SetOpt,
    StoreOpt,
    WorkersOpt,
)
from tooluse_cli.errors import UserError


def replay(
    skill: Annotated[
        Optional[str], typer.Option("--skill", help="The skill to run, e.g. S or R.")
    ] = None,
    lab: Annotated[
        bool,
        typer.Option(
            "--lab", help="Replay the lab's first test sequence instead (as test-lab runs it)."
        ),
    ] = False,
    strategy: Annotated[
        str, typer.Option("--strategy", help="With --lab: planning, trial-and-error or a plugin's.")
    ] = "planning",
    sequences: Annotated[
        int,
        typer.Option(
            "--sequences", min=0, max=10_000, help="With --lab: planning or learning sequences."
        ),
    ] = 50,
    condition: Annotated[
        Optional[str],
        typer.Option(
            "--condition", help="A condition or hooked start (default: the lab's far one)."
        ),
    ] = None,
    library: LibraryOpt = None,
    seed: LibrarySeedOpt = None,
    noise_run: Annotated[
        Optional[int],
        typer.Option(
            "--noise-run",
            min=0,
            max=MAX_SEED,
            help="Add the infant's motor noise, from this stream (default: none).",
        ),
    ] = None,
    out: Annotated[
        Path, typer.Option("--out", help="Directory for replay.html, camera.gif and replay.json.")
    ] = Path("replay"),
    store: StoreOpt = Path("tooluse-runs"),
    workers: WorkersOpt = None,
    profile: ProfileOpt = None,
    config: ConfigOpt = None,
    set_: SetOpt = None,
) -> None:
    """Watch one execution of a skill, or the lab's first test sequence (--lab): the 3-D scene as
    a self-contained HTML animation (Drake's Meshcat; open it from disk) and the robot's camera
    view as an animated GIF with the outcome written on it."""
    from tooluse_cli.plugins import lab_strategies, pick, resolve_detectors
    from tooluse_cli.provenance import provenance
    from tooluse_cli.replay import record_lab, record_skill, write_gif, write_html

    cfg = run_config(profile, config, set_)
    if (skill is None) == (not lab):
        raise UserError("give exactly one of --skill K or --lab")
    chosen_strategy = pick(lab_strategies(cfg), strategy, "lab strategy") if lab else None
    condition = condition or cfg.lab_far_condition
    known = [*cfg.conditions] if lab else [*cfg.conditions, *cfg.hooked_starts, *cfg.moved_starts]
    if condition not in known:
        raise UserError(f"unknown condition {condition!r} (choose one of {', '.join(known)})")
    out_dir = output_dir(out)
    lib = load_library(
        cfg, library, seed, store, executor_factory(cfg, workers), Console(stderr=True)
    )
    steps = None
    with Console(stderr=True).status(f"running {skill or 'the lab'} from {condition}"):
        if lab:
            rec, steps = record_lab(
                cfg, lib, sorted(lib.skills), chosen_strategy, condition, sequences
            )
        else:
            skill_names(skill, lib.skills)
            rec = record_skill(
                cfg, lib, skill, condition, resolve_detectors(cfg, lib.detectors), noise_run
            )
        write_html(cfg, rec, out_dir / "replay.html")
        write_gif(rec, out_dir / "camera.gif", cfg.physics.record_period)
    write_json(
        out_dir / "replay.json",
        {
            "seed": lib.seed,
            "replayed": rec.label,
            "condition": condition,
            "noise_run": noise_run,
            "lab": {"strategy": strategy, "sequences": sequences, "steps": steps} if lab else None,
            "events": rec.events,
            "success": rec.success,
            "toy_start": rec.states[0].toy.xyz.tolist(),
            "toy_end": rec.states[-1].toy.xyz.tolist(),
            "frames": len(rec.states),
            "provenance": provenance(cfg),
        },
    )
    console.print(
        f"{rec.outcome}; {out_dir / 'replay.html'} (open in a browser), {out_dir / 'camera.gif'}",
        soft_wrap=True,
    )


def verify(
    run: Annotated[Path, typer.Argument(help="A summary.json, or the directory holding it.")],
    against: Annotated[
        Path, typer.Option("--against", help="The reference result (same command).")
    ],
    tolerance: Annotated[
        float,
        typer.Option(
            "--tolerance",
            min=0.0,
            max=1e6,
            help="Largest gap between two numbers that still counts as the same (0: bit for bit).",
        ),
    ] = 0.0,
) -> None:
    """Compare a result with a reference, number by number (wall times excluded), and show how
    the two were made where that differs. Exit 0 same, 1 different, 2 cannot compare."""
    from tooluse_cli.verify import differences, load_summary, provenance_differences

    a, kind = load_summary(run)
    b, ref_kind = load_summary(against)
    if kind != ref_kind:
        raise UserError(f"cannot compare a {kind} result with a {ref_kind} one")
    found = differences(a, b, tolerance)
    made = provenance_differences(a, b)
    if made:
        table = Table(title="How they were made (differences)")
        for col in ("what", "run", "reference"):
            table.add_column(col, overflow="fold")
        for d in made:
            table.add_row(d.path, _short(d.run), _short(d.reference))
        console.print(table)
    if found:
        table = Table(title=f"{len(found)} differences beyond {tolerance:g} ({kind})")
        for col in ("where", "run", "reference", "gap"):
            table.add_column(col, overflow="fold")
        for d in found[:200]:
            table.add_row(
                d.path, _short(d.run), _short(d.reference), "-" if d.gap is None else f"{d.gap:.4g}"
            )
        console.print(table)
        if len(found) > 200:
            console.print(f"... and {len(found) - 200} more")
        if any(d.path.startswith("kernels") for d in made) or "host" in _kernel_modes(a, b):
            console.print(
                "note: per-seed numbers agree across machines only when both were made under "
                "the portable kernels on CPUs with FMA3 (docs/model.md, Reproducibility); "
                "what carries over otherwise are the claims: `tooluse compare --check`",
                soft_wrap=True,
            )
        raise typer.Exit(1)
    console.print(f"same: {run} and {against} agree within {tolerance:g} ({kind})", soft_wrap=True)


def _kernel_modes(*results) -> set:
    return {
        ((r.get("provenance") or {}).get("kernels") or {}).get("mode", "host (not recorded)")
        for r in results
    }


def _short(x) -> str:
    text = json.dumps(x) if not isinstance(x, str) else x
    return text if len(text) <= 60 else text[:57] + "..."


store_app = typer.Typer(
    no_args_is_help=True,
    help="Check the run store, remove an entry from it, or re-make the shipped paper infants.",
)


def store_check(store: StoreOpt = Path("tooluse-runs")) -> None:
    """Check every library and lab result as a run would read it (loads, validates, content
    hashes, unindexed libraries); exit 1 when any is bad."""
    from tooluse_cli.store import RunStore

    if not store.is_dir():
        raise UserError(f"no run store at {store}")
    run_store = RunStore(store)
    problems = run_store.check()
    libraries = len(set(run_store.stored_dirs()))
    results = run_store.lab_result_count()
    for _, problem in problems:
        console.print(f"[red]bad[/]: {problem}", soft_wrap=True)
    console.print(
        f"run store {store}: {libraries} libraries, {results} lab results, {len(problems)} bad",
        soft_wrap=True,
    )
    if problems:
        raise typer.Exit(1)


def store_forget(
    key: Annotated[str, typer.Argument(help="A library key or a lab result key.")],
    store: StoreOpt = Path("tooluse-runs"),
) -> None:
    """Remove a library (with its lab results) or one lab result, so the next run recomputes it."""
    from tooluse_cli.store import RunStore

    if not store.is_dir():
        raise UserError(f"no run store at {store}")
    removed = RunStore(store).forget(key)
    if not removed:
        raise UserError(f"run store {store} has no entry {key!r}")
    console.print(f"removed from {store}: {', '.join(removed)}", soft_wrap=True)


def store_ship(
    store: StoreOpt = Path("tooluse-runs"),
    workers: WorkersOpt = None,
) -> None:
    """Re-make the shipped paper infants (the libraries a study takes instead of learning them)
    at the defaults: seeds 0-9, every detector, learned here or taken from
    the store (never from the shipped set itself), written into this checkout's package data.
    Run it when a change alters what free play learns (the test that the shipped keys match
    today's defaults fails until then), and commit the result."""
    from tooluse_cli.config import load_config
    from tooluse_cli.plugins import resolve_detectors
    from tooluse_cli.progress import study_progress
    from tooluse_cli.provenance import provenance
    from tooluse_cli.store import RunStore, library_key
    from tooluse_cli.study import shipped
    from tooluse_cli.study.runner import ensure_libraries

    cfg = load_config(shipped.PROFILE)
    detectors = resolve_detectors(cfg, None)
    names = sorted(detectors)
    seeds = list(shipped.SEEDS)
    with study_progress(Console(stderr=True), "ship") as progress:
        libraries = ensure_libraries(
            cfg, seeds, RunStore(store), executor_factory(cfg, workers), detectors, progress, False
        )
    shipped.ship(
        {seed: (library_key(cfg, seed, names), lib) for seed, lib in libraries.items()},
        provenance(cfg),
    )
    console.print(
        f"shipped {len(libraries)} paper infants (seeds {seeds[0]}-{seeds[-1]}) in "
        f"{shipped.ROOT}: commit them",
        soft_wrap=True,
    )
