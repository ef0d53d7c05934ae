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


@contextmanager
def study_progress(console: Console, label: str):
    """Yields a callback for the study runner: one bar over the whole study's work (libraries,
    then lab jobs; what the store already holds is not counted), the infants finished, and the
    time left estimated from the work done, each unit weighed by the trials it is expected to
    take (`runner.free_play_trials`: an infant's free play is hundreds of lab jobs' worth)."""
    from rich.progress import TimeRemainingColumn

    columns = (TextColumn("[bold]{task.description}"), BarColumn(), TextColumn("{task.percentage:>3.0f}%"),
               TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn(),
               TextColumn("{task.fields[status]}"))
    with Progress(*columns, console=console, disable=not console.is_terminal) as bar:
        task = bar.add_task(label, total=None, status="")
        count = {"done": 0, "all": 0}

        def update(kind: str, **info):
            if kind == "start":
                count.update(done=info["infants_done"], all=info["infants"])
                bar.update(task, total=info.get("weight", info["total"]), completed=0,
                           status=f"infants done {count['done']}/{count['all']}")
            elif kind == "library":
                bar.update(task, advance=info.get("weight", 1),
                           status=f"infants done {count['done']}/{count['all']} | "
                                  f"infant {info['seed']} learned in {info['wall_s']:.0f} s")
            elif kind == "job":
                count["done"] += bool(info["infant_done"])
                bar.update(task, advance=info.get("weight", 1),
                           status=f"infants done {count['done']}/{count['all']} | "
                                  f"infant {info['seed']}: {info['job']}")

        yield update
