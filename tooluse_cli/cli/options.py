"""The option types the commands share (one definition each, so a flag reads and is bounded
the same everywhere)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

ProfileOpt = Annotated[
    Optional[str],
    typer.Option(
        "--profile", help="Named profile (quick, paper).", rich_help_panel="Configuration"
    ),
]
ConfigOpt = Annotated[
    Optional[Path],
    typer.Option("--config", help="TOML config file.", rich_help_panel="Configuration"),
]
SetOpt = Annotated[
    Optional[list[str]],
    typer.Option(
        "--set",
        help="Override one setting, e.g. --set physics.time_step=0.002 (repeatable).",
        rich_help_panel="Configuration",
    ),
]
# Seeds go into SQLite (64-bit) and numpy's seed sequences; 2**32 - 1 keeps first_seed + infants
# far inside both.
MAX_SEED = 2**32 - 1
StoreOpt = Annotated[
    Path, typer.Option("--store", help="Run store directory.", rich_help_panel="Execution")
]
WorkersOpt = Annotated[
    Optional[int],
    typer.Option(
        "--workers",
        min=1,
        max=256,
        help="Worker processes (default: all cores).",
        rich_help_panel="Execution",
    ),
]
# A skill library to read: one of these two (cli/common.py resolves them).
LibraryOpt = Annotated[
    Optional[str],
    typer.Option("--library", help="A skill library: its directory or store key."),
]
LibrarySeedOpt = Annotated[
    Optional[int],
    typer.Option("--seed", min=0, max=MAX_SEED, help="The infant's seed (library from the store)."),
]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print the summary as JSON on stdout.")]


MeshcatOpt = Annotated[
    bool,
    typer.Option(
        "--meshcat",
        help="Watch every trial live in the browser (Drake's Meshcat on localhost; the "
        "trials then run one by one in this process, same numbers).",
        rich_help_panel="Execution",
    ),
]


ExecutorOpt = Annotated[
    str,
    typer.Option(
        "--executor", help="local (worker processes) or dask.", rich_help_panel="Execution"
    ),
]
SchedulerOpt = Annotated[
    Optional[str],
    typer.Option(
        "--scheduler",
        help="Dask scheduler address (with --executor dask).",
        rich_help_panel="Execution",
    ),
]
FirstSeedOpt = Annotated[
    int,
    typer.Option(
        "--first-seed",
        min=0,
        max=MAX_SEED - 1000,
        help="Shift every infant's seed (infants nobody tuned on).",
    ),
]
InfantsOpt = Annotated[
    Optional[int],
    typer.Option("--infants", min=1, max=1000, help="Infants per age (default: study.infants)."),
]
RelearnOpt = Annotated[
    bool,
    typer.Option(
        "--relearn",
        help="Learn the infants the store lacks instead of taking them from the shipped paper "
        "infants (used only under their exact key: docs/model.md, The study).",
    ),
]
