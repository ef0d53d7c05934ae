"""The `tooluse` command line. Each command is thin: parse -> load config -> run -> render.

The app and its error handling live here; the commands, in one module per group (`run`,
`study`, `inspect`), import only the shared options (`options`) and helpers (`common`), and are
registered below in the order --help lists them."""

from __future__ import annotations

import sys
from typing import Optional

import typer

from tooluse_cli.cli import inspect, run, study
from tooluse_cli.cli.common import OnePool
from tooluse_cli.errors import UserError

__all__ = ["OnePool", "app", "main"]

app = typer.Typer(
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode="markdown",  # docstrings: one paragraph per blank line
    help="Intrinsic motivations and planning in tool-use development, simulated.",
)
for command in (run.scene, run.plugins, run.explore):
    app.command()(command)
app.command("test-lab")(run.test_lab)
for command in (study.longitudinal, study.compare, study.sweep, inspect.replay, inspect.verify):
    app.command()(command)
inspect.store_app.command("check")(inspect.store_check)
inspect.store_app.command("forget")(inspect.store_forget)
inspect.store_app.command("ship")(inspect.store_ship)
app.add_typer(inspect.store_app, name="store")


def _usage_line(exc: typer.TyperException) -> str:
    """A command-line usage error as one line: what is wrong, and where the allowed forms are."""
    message = " ".join(exc.format_message().split())
    ctx = getattr(exc, "ctx", None)
    where = f" (see '{ctx.command_path} --help')" if ctx is not None else ""
    return f"error: {message}{where}"


def _interrupted() -> None:
    print(
        "error: interrupted; what was finished is in the store, rerun the same command to resume",
        file=sys.stderr,
    )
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

        if debug():  # TOOLUSE_DEBUG=1: the traceback, for whoever writes the plugin
            raise
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
    except typer.Exit as exc:
        if exc.exit_code == 130:
            _interrupted()
        sys.exit(exc.exit_code)
    except (typer.Abort, KeyboardInterrupt):
        _interrupted()
    except typer.TyperException as exc:  # Typer's (vendored click's) usage errors
        if type(exc).__name__ == "NoArgsIsHelpError":  # a bare group: its help is shown
            sys.exit(0)
        print(_usage_line(exc), file=sys.stderr)
        sys.exit(getattr(exc, "exit_code", 2))
    if rv == 130:
        _interrupted()
    if isinstance(rv, int) and rv:
        sys.exit(rv)
