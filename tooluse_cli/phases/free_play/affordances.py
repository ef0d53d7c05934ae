"""The affordance and forward-model data: noisy executions of every skill from every condition,
and from the states the event skills lead to (two-step data: the lab chains skills), each run on
a motor-noise stream of its own (docs/model.md, Affordances and forward models)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from tooluse_cli import events
from tooluse_cli.mind.tasks import EXTRINSIC
from tooluse_cli.phases.rollouts import name_code, skill_job

if TYPE_CHECKING:
    from tooluse_cli.phases.free_play.practice import Practice


def affordance_data(play: Practice, thetas: dict[str, np.ndarray]):
    """Every skill from every condition `learning.affordance.repeats` times, then every skill
    from where each event skill's first run left the scene.
    -> (data by skill: [(source skill or "", rollout)], successes by skill and condition,
    each condition's image)"""
    conds = list(play.states)
    first = [
        (name, c, k) for name in thetas for c in conds for k in range(play.L.affordance.repeats)
    ]
    rs = run_skills(play, [(n, "", play.states[c], c, k) for n, c, k in first], thetas)
    data = {name: [] for name in thetas}
    successes = {name: {c: [] for c in conds} for name in thetas}
    images, second = {}, []
    for (name, c, k), r in zip(first, rs):
        data[name].append(("", r))
        successes[name][c].append(play.tasks[name].success(r))
        images.setdefault(c, r.image_before)
        if name not in EXTRINSIC and k == 0:
            second += [(n, name, r.end, c, 0) for n in thetas]
    play.progress(events.Affordances(play.trials))
    for (name, source, *_), r in zip(second, run_skills(play, second, thetas)):
        data[name].append((source, r))
    return data, successes, images


def run_skills(play: Practice, items, thetas) -> list:
    """Run (skill, source, start, condition, repeat) items, each with its own motor-noise
    stream; P and R return the arm to the condition's posture, as in the lab, and R after a
    source skill runs its primitive after it."""
    conds = list(play.states)
    jobs = []
    for name, source, start, c, k in items:
        rng = play.stream(0xAFF, name_code(name), name_code(source), conds.index(c), k)
        home = play.states[c].posture
        jobs.append(skill_job(name, thetas[name], start, home, rng, play.L, after=source or None))
    return play.map(jobs, "affordances")
