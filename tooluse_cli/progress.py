"""Drawing long work's progress (`events`): a rich bar on a terminal; elsewhere (a script, CI,
a log file) a short line now and then, so that a log shows the work moving."""

from __future__ import annotations

import threading
import time
from contextlib import contextmanager

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)

from tooluse_cli import events

# A paper infant's free play on a 2-core host, two side by side (the AMD host: the ten shipped
# infants, 12,390 trials an infant, in 1 h 42 min with a test run beside them for 25 min; a
# variant of 14,668 trials an infant in 1 h 42 min alone).
MIN_AN_INFANT = 9
LINE_EVERY_S = 30.0  # without a terminal: at most one line this often, besides milestones
HEARTBEAT_S = 60.0  # ... and at least one this often, while the work goes on between events


class _Lines:
    """Plain progress lines for a console that is not a terminal: every milestone, the rest at
    most every LINE_EVERY_S seconds, and the last status again when HEARTBEAT_S pass without a
    line (an infant's free play runs for minutes between events)."""

    def __init__(self, console: Console, label: str):
        self.console, self.label = console, label
        self.t0 = self.last = time.monotonic()
        self.status = "starting"
        self._lock = threading.Lock()
        self._done = threading.Event()
        self._beat = threading.Thread(target=self._heartbeat, daemon=True)
        self._beat.start()

    def say(self, text: str, milestone: bool = False) -> None:
        with self._lock:
            self.status = text
            now = time.monotonic()
            if milestone or now - self.last >= LINE_EVERY_S:
                self._print(now, text)

    def _print(self, now: float, text: str) -> None:
        self.last = now
        self.console.print(
            f"{self.label} [{_clock(now - self.t0)}] {text}", highlight=False, soft_wrap=True
        )

    def _heartbeat(self) -> None:
        while not self._done.wait(1.0):
            with self._lock:
                now = time.monotonic()
                if now - self.last >= HEARTBEAT_S:
                    self._print(now, f"working: {self.status}")

    def close(self) -> None:
        self._done.set()
        self._beat.join()


@contextmanager
def _lines_unless_terminal(console: Console, label: str):
    lines = None if console.is_terminal else _Lines(console, label)
    try:
        yield lines
    finally:
        if lines is not None:
            lines.close()


def _clock(seconds: float) -> str:
    m, s = divmod(int(seconds), 60)
    return f"{m // 60}:{m % 60:02d}:{s:02d}"


@contextmanager
def free_play_progress(console: Console, budget: int, label: str = "free play"):
    """Yields a Progress for FreePlay: the bar counts exploratory actions against the budget;
    the text says what the infant does now and how many trials it has used."""
    columns = (
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[status]}"),
        TimeElapsedColumn(),
    )
    with (
        _lines_unless_terminal(console, label) as lines,
        Progress(*columns, console=console, disable=not console.is_terminal) as bar,
    ):
        task = bar.add_task(label, total=budget, status="")

        def update(event: events.Event) -> None:
            match event:
                case events.Explored(explored=n, found=found, trials=trials):
                    status = f"found {','.join(found) or '-'} | {trials} trials"
                    bar.update(task, completed=n, status=status)
                    text = f"explored {n}/{budget}, {status}"
                case events.SearchUpdate(skill=skill, update=u, updates=us, trials=trials):
                    text = f"learning {skill} (update {u}/{us}) | {trials} trials"
                    bar.update(task, status=text)
                case events.Focus(skill=skill, trials=trials):
                    text = f"focus on {skill} | {trials} trials"
                    bar.update(task, status=text)
                case events.ShippedLibraries(taken=taken, stale=stale):
                    say(shipped_line(taken, stale), console, lines)
                    return
                case events.Affordances(trials=trials):
                    text = f"affordances and forward models | {trials} trials"
                    bar.update(task, completed=budget, status=text)
                case _:
                    return
            if lines is not None:
                lines.say(text, milestone=isinstance(event, (events.Focus, events.Affordances)))

        yield update


@contextmanager
def study_progress(console: Console, label: str):
    """Yields a Progress for the study runner: one bar over the whole study's work (libraries,
    then lab jobs; what the store already holds is not counted), the infants finished, and the
    time left estimated from the work done, each unit weighed by the trials it is expected to
    take (`runner.free_play_trials`: an infant's free play is hundreds of lab jobs' worth)."""
    columns = (
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        TextColumn("{task.percentage:>3.0f}%"),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        TextColumn("{task.fields[status]}"),
    )
    with (
        _lines_unless_terminal(console, label) as lines,
        Progress(*columns, console=console, disable=not console.is_terminal) as bar,
    ):
        task = bar.add_task(label, total=None, status="")
        count = {
            "infants": 0,
            "of": 0,
            "libraries": 0,
            "jobs": 0,
            "weight": 0,
            "done": 0,
            "running": 0,
        }

        def update(event: events.Event) -> None:
            match event:
                case events.StudyStarted(infants=n, infants_done=done, weight=weight):
                    count.update(infants=done, of=n, weight=weight, done=0)
                    bar.update(task, total=weight, completed=0, status=f"infants done {done}/{n}")
                    text, milestone = (
                        f"to do: {weight} expected trials for {n - done} of {n} infants",
                        True,
                    )
                case events.ShippedLibraries(taken=taken, stale=stale):
                    say(shipped_line(taken, stale), console, lines)
                    return
                case events.TrialsRunning(trials=trials, infants=k):
                    count["running"] = trials
                    bar.update(task, completed=count["done"] + trials)
                    text, milestone = f"{k} infants in free play", False
                case events.LibraryLearned(seed=seed, wall_s=wall, weight=expected, trials=n):
                    # its real trials count, and the total follows: the time left in the lab
                    # is then its weight at the rate the work has really gone
                    w = expected if n is None else n
                    count["weight"] += w - expected
                    bar.update(task, total=count["weight"])
                    count["libraries"] += 1
                    count["done"] += w
                    status = (
                        f"infants done {count['infants']}/{count['of']} | "
                        f"infant {seed} learned in {wall:.0f} s"
                    )
                    bar.update(task, advance=w, status=status)
                    text, milestone = f"infant {seed} learned in {wall:.0f} s", True
                case events.JobDone(seed=seed, job=job, infant_done=finished, weight=w):
                    count["infants"] += finished
                    count["jobs"] += 1
                    count["done"] += w
                    bar.update(
                        task,
                        advance=w,
                        status=f"infants done {count['infants']}/{count['of']} | "
                        f"infant {seed}: {job}",
                    )
                    text, milestone = (
                        f"lab job {count['jobs']} done (infant {seed}: {job})",
                        finished,
                    )
                case events.PointDone(done=done, points=n, label=point, resumed=resumed):
                    bar.update(task, description=f"{label} (point {done}/{n} done)")
                    text = (
                        f"point {done}/{n} {'kept from before' if resumed else 'measured'}: {point}"
                    )
                    if lines is not None:
                        lines.say(text, milestone=True)
                    return
                case _:
                    return
            if lines is not None:
                done = count["done"] + count["running"]
                left = _time_left(lines, done, count["weight"])
                lines.say(
                    f"{text}; trials {done} of ~{count['weight']} expected, libraries learned "
                    f"{count['libraries']}, lab jobs done {count['jobs']}, "
                    f"infants done {count['infants']}/{count['of']}{left}",
                    milestone,
                )

        yield update


def shipped_line(taken: tuple[int, ...], stale: tuple[int, ...]) -> str:
    """One line on the infants a study takes from the shipped libraries (study/shipped.py)."""
    parts = []
    if taken:
        parts.append(
            f"{len(taken)} infant{'s' * (len(taken) > 1)} ({_seeds(taken)}) from the shipped "
            f"libraries; `--relearn` learns them afresh (about {MIN_AN_INFANT * len(taken)} "
            "min on 2 cores)"
        )
    if stale:
        parts.append(
            f"the shipped libraries of {_seeds(stale)} were learned under other settings: "
            "learning them here"
        )
    return "; ".join(parts)


def _seeds(seeds: tuple[int, ...]) -> str:
    """0-9, or 0, 2, 5."""
    if len(seeds) > 2 and list(seeds) == list(range(seeds[0], seeds[-1] + 1)):
        return f"seeds {seeds[0]}-{seeds[-1]}"
    return f"seed{'s' * (len(seeds) > 1)} {', '.join(map(str, seeds))}"


def say(text: str, console: Console, lines: "_Lines | None") -> None:
    """A line that must be seen on a terminal too (above the bar), and in a log."""
    if lines is not None:
        lines.say(text, milestone=True)
    else:
        console.print(text, highlight=False, soft_wrap=True)


def _time_left(lines: _Lines, done: int, weight: int) -> str:
    """', about H:MM:SS left' from the work done so far (by expected trials), once there is some."""
    elapsed = time.monotonic() - lines.t0
    if done <= 0 or weight <= done or elapsed < 1:
        return ""
    return f", about {_clock(elapsed * (weight - done) / done)} left"
