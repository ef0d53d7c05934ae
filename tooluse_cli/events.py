"""What long work reports while it runs: one small event type per thing that happened.

Free play (`phases/free_play.FreePlay`) and the study runner (`study/runner.run_study`) call a
`Progress` callable with these; the command line draws them (`progress.py`: rich bars on a
terminal, a line now and then elsewhere), tests and benchmarks may collect them. No work
depends on what a callback does with them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Union


# ---------------------------------------------------------------- free play --
@dataclass(frozen=True)
class Explored:
    """An exploratory action finished."""

    explored: int
    budget: int
    found: tuple[str, ...]  # the events whose skills are learned so far
    trials: int  # every trial of free play so far


@dataclass(frozen=True)
class Focus:
    """The infant focuses on a skill: a novel event's (found at exploratory trial `trial`), or R
    or P after exploration."""

    skill: str
    trial: int
    trials: int


@dataclass(frozen=True)
class SearchUpdate:
    """An update of a skill's search (its optimiser's ask and tell) starts."""

    skill: str
    update: int
    updates: int
    trials: int


@dataclass(frozen=True)
class Affordances:
    """The executions that train affordances and forward models are done."""

    trials: int


# -------------------------------------------------------------------- study --
@dataclass(frozen=True)
class StudyStarted:
    """What a study (or a batch of libraries) has left to do, weighed by expected trials."""

    units: int  # libraries to learn and lab jobs to run
    infants: int
    infants_done: int  # infants with nothing left to do
    weight: int  # their expected trials (runner.free_play_trials, lab_job_trials)


@dataclass(frozen=True)
class ShippedLibraries:
    """Infants a study takes from the shipped libraries (study/shipped.py), and those the
    shipped set holds under other settings (learned here instead)."""

    taken: tuple[int, ...]
    stale: tuple[int, ...]


@dataclass(frozen=True)
class TrialsRunning:
    """The trials the infants still learning have run so far (read from their workers' notes,
    runner.TrialNotes), besides the finished units."""

    trials: int
    infants: int  # infants learning now


@dataclass(frozen=True)
class LibraryLearned:
    seed: int
    wall_s: float
    weight: int  # the trials the study's total expected of it (runner.free_play_trials)
    trials: int | None = None  # the trials it took (None: as expected)


@dataclass(frozen=True)
class JobDone:
    seed: int
    job: str  # the lab setting (phases/lab.setting_key)
    wall_s: float
    infant_done: bool  # the infant's last job
    weight: int


@dataclass(frozen=True)
class PointDone:
    """A sweep's point is measured (or was kept from before: `resumed`)."""

    done: int
    points: int
    label: str
    resumed: bool


Event = Union[
    Explored,
    Focus,
    SearchUpdate,
    Affordances,
    StudyStarted,
    ShippedLibraries,
    TrialsRunning,
    LibraryLearned,
    JobDone,
    PointDone,
]
Progress = Callable[[Event], None]


def ignore(event: Event) -> None:
    """The Progress of work nobody watches."""
