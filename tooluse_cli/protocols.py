"""The contracts a plugin or an executor must meet, written as `typing.Protocol`s.

The hooks (`tooluse_cli.hookspecs`) return lists of these; the core calls nothing else on them.
`tests/test_protocols.py` checks that the built-ins, the example plugin and every executor
satisfy them. Positions are metres in the world frame (x forward from the robot, y left, z
up); images are the abstraction: float arrays (2, rows, cols) in [0, 1] (toy channel, tool
channel; `perception.abstraction_shape`)."""

from __future__ import annotations

from typing import Callable, Iterable, Iterator, Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class EventDetector(Protocol):
    """An intrinsic-motivation event: whether an action's change of the scene is one.

    name: the event's (and its skill's) unique name, e.g. "N".
    description: one line for `tooluse explore` and the docs.
    detect(change): `tooluse_cli.perception.change.ChangeObservation` -> bool. The change holds
        the toy masks before and after (from the change camera, arm and rake out of view),
        their distance, the toy's centroid shift on the table (m) and the residual.
    score(change), optional: -> float, higher is better; the shaping PI^BB maximises while
        it learns the skill (without it, the change distance is used)."""

    name: str
    description: str

    def detect(self, change) -> bool: ...


@runtime_checkable
class LabStrategy(Protocol):
    """How an infant prepares for the lab's test sequences of one condition.

    name: what `tooluse test-lab --strategy` takes. description: one line.
    learn(lab, condition, sequences, q): fill the Q-values `q` (`mind.qlearning.LinearQ`)
        with `sequences` learning sequences, imagined (`lab.imagine`) or real
        (`lab.run_sequences`); return nothing. `lab` is a `phases.lab.Lab`."""

    name: str
    description: str

    def learn(self, lab, condition: str, sequences: int, q) -> None: ...


@runtime_checkable
class Hypothesis(Protocol):
    """How age shapes an infant (paper hypotheses 1 and 2).

    name: e.g. "h1". description: one line.
    at_age(age, infant_seed, events) -> `study.hypotheses.AgeSettings`: the IM-event detectors
        the infant has at `age` (months; a superset of those of every younger age) among
        `events` (the installed names, in a fixed order), and its lab sequences."""

    name: str
    description: str

    def at_age(self, age: int, infant_seed: int, events: list[str]): ...


@runtime_checkable
class TrialMap(Protocol):
    """What free play and the lab run their trials on: `map(fn, items)` returns [fn(item)] in
    the order of `items`, and the results must not depend on how many workers there are. `fn`
    and the items are picklable; `fn` finds its World with `executors.worker_world()`."""

    def map(self, fn: Callable, items: Iterable) -> list: ...


@runtime_checkable
class Executor(TrialMap, Protocol):
    """A pool the commands and the study open (`with ...:`): a TrialMap whose
    `imap_unordered(fn, items)` also yields results as they finish (the study's tasks)."""

    def imap_unordered(self, fn: Callable, items: Iterable) -> Iterator: ...

    def __enter__(self): ...

    def __exit__(self, *exc): ...


Image = np.ndarray  # the abstraction (2, rows, cols), floats in [0, 1]
