"""The extrinsic skills, learned after exploration from rewards the experimenter gives: R,
retrieving the toy at the tool tip, and P, pulling the tool in; R's primitives gated by the start
(docs/model.md, Free play)."""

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
        return learn_retrieve(play, starts)
    far = [c for c in play.states if c != "close"]
    return learn(
        play, play.tasks[name], starts, far, L.extrinsic.updates, samples=L.extrinsic.samples
    )


def learn_retrieve(play: Practice, starts: list[np.ndarray]) -> GatedPrimitives:
    """R's parameters: one DMP practised from `close`, one from the hooked starts (each on its
    own stream, attempt 0 and 1), gated by the start's posture (motor/gated.py)."""
    task, L = play.tasks["R"], play.L
    kinds = {"close": ["close"], "hooked": list(play.cfg.hooked_starts)}
    practised = []
    for attempt, fixed in enumerate(kinds.values()):
        theta = learn(
            play, task, starts, fixed, L.extrinsic.updates, attempt, samples=L.extrinsic.samples
        )
        practised += [(play.practice_states[c].posture, theta) for c in fixed]
    return GatedPrimitives.of(practised)
