"""The extrinsic skills, learned after exploration from rewards the experimenter gives: R,
retrieving the toy at the tool tip, and P, pulling the tool in; R's primitives gated by the start
and by the skill that left it (docs/model.md, Free play)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from tooluse_cli import events
from tooluse_cli.motor import GatedPrimitives
from tooluse_cli.phases.free_play.learn import learn
from tooluse_cli.phases.rollouts import name_code

if TYPE_CHECKING:
    from tooluse_cli.phases.free_play.practice import Practice


def learn_extrinsic(play: Practice, explored, name: str):
    """R's or P's parameters, after exploration (`explored`: its `extrinsic_start` and
    `explored`). R is rewarded with the toy at the tool tip: from `close` and from where other
    skills leave the tool (the hooked starts: R retrieves what is at the tool); P, pulling the
    tool in, when the tool is away from the toy (the far conditions), as the paper's young
    infants do. Each starts from the most robust of the best
    random actions of exploration (not from event skills, so that R and P are the same whichever
    IM events an infant has)."""
    starts = [theta for *_, theta in explored.extrinsic_start[name]]
    if not starts:
        starts = [play.random_action(play.stream(0xE57, name_code(name)))[0]]
    play.progress(events.Focus(name, explored.explored, play.trials))
    L = play.L
    if name == "R":
        return learn_retrieve(play, starts, explored.ends)
    far = [c for c in play.states if c != "close"]
    return learn(
        play, play.tasks[name], starts, far, L.extrinsic.updates, samples=L.extrinsic.samples
    )


AFTER = 2  # R after a skill: the attempt its streams are keyed by, beside the skill's name


def learn_retrieve(
    play: Practice, starts: list[np.ndarray], ends: dict[str, dict[str, list]] | None = None
) -> GatedPrimitives:
    """R's parameters: its base, one DMP practised from `close` and one from the hooked starts
    (each on its own stream, attempt 0 and 1), gated by the start's posture (motor/gated.py);
    then R after each event skill X with `ends` (X's kept primitives' check ends with the toy at
    the tool tip, by condition), a primitive for each condition's, learned from them
    (`learn_after`)."""
    task, L = play.tasks["R"], play.L
    kinds = {"close": ["close"], "hooked": list(play.cfg.hooked_starts)}
    practised, hooked = [], None
    for attempt, fixed in enumerate(kinds.values()):
        hooked = learn(
            play, task, starts, fixed, L.extrinsic.updates, attempt, samples=L.extrinsic.samples
        )
        practised += [(play.practice_states[c].posture, hooked) for c in fixed]
    after = {}
    for x, by_condition in sorted((ends or {}).items()):
        after[x] = [
            row
            for c in play.states
            if by_condition.get(c) and L.extrinsic.after_updates
            for row in learn_after(play, hooked, x, c, by_condition[c])
        ]
    return GatedPrimitives.of(practised, after)


def learn_after(play: Practice, start: np.ndarray, x: str, c: str, states: list) -> list:
    """R after skill X from condition c: learned as an event primitive is (learn.learn with
    `primitive`: the incumbent, samples moving the blade, its mean checked on fresh runs) from
    `start` (R's hooked primitive), practised from X's ends from c (`states`),
    `learning.extrinsic.after_runs` of them drawn for every sample of an update, on streams keyed
    by X's and c's names (never by an index: an infant with fewer skills learns the same R
    after X). One DMP serves distant starts badly (motor/gated.py), so each condition's ends
    have their own. -> [(an end's posture, the primitive)] for each end: rows of R's gate after
    X, so that R after X runs the primitive whose practice end is nearest the arm's posture."""
    place = f"after {x} from {c}"
    play.add_pool(place, states)
    X = play.L.extrinsic
    runs = [place] * X.after_runs
    theta = learn(play, play.tasks["R"], [start], runs, X.after_updates, AFTER, primitive=place)
    return [(st.posture, theta) for st in states]
