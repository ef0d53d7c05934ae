"""Live progress for long work (rich), fed by the phases' progress callbacks."""
from __future__ import annotations

from contextlib import contextmanager

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn


@contextmanager
def free_play_progress(console: Console, budget: int, label: str = "free play"):
    """Yields a callback for FreePlay: the bar counts exploratory actions against the budget;
    the text says what the infant does now and how many trials it has used."""
    columns = (TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
               TextColumn("{task.fields[status]}"), TimeElapsedColumn())
    with Progress(*columns, console=console, disable=not console.is_terminal) as bar:
        task = bar.add_task(label, total=budget, status="")
        found: list[str] = []

        def update(kind: str, **info):
            trials = info.get("trials", 0)
            if kind == "explore":
                found[:] = info["found"]
                bar.update(task, completed=info["explored"],
                           status=f"found {','.join(found) or '-'} | {trials} trials")
            elif kind == "learning":
                bar.update(task, status=f"learning {info['skill']} "
                                        f"(update {info['update']}/{info['updates']}) | {trials} trials")
            elif kind == "event":
                bar.update(task, status=f"focus on {info['skill']} | {trials} trials")
            elif kind == "affordances":
                bar.update(task, completed=budget, status=f"affordances and forward models | {trials} trials")

        yield update
